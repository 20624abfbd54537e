#pragma once
// The system of SLICOT's AB13DD documentation example (three lightly damped modes), shared by the
// tests of both H-infinity codes. The documentation reports the peak gain 5.000000001e+05 at
// 1.414213562 rad/s; closed form for the dominant mode x5' = x6 + u, x6' = -2 x5 - c x6:
// G(jw) = (jw + c)/(2 - w^2 + j c w), at w = sqrt(2): |G| = sqrt(2 + c^2)/(c sqrt 2), c = 2e-6.

#include <Eigen/Dense>

namespace filtersynth::testing {

/// (A, B, C) of the AB13DD example, D = 0 (1 x 1).
struct Ab13ddExample {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  Eigen::MatrixXd B = Eigen::MatrixXd(6, 1);
  Eigen::MatrixXd C = Eigen::MatrixXd(1, 6);
  Ab13ddExample() {
    A(0, 1) = 1, A(1, 0) = -0.5, A(1, 1) = -0.0002;
    A(2, 3) = 1, A(3, 2) = -1, A(3, 3) = -0.00002;
    A(4, 5) = 1, A(5, 4) = -2, A(5, 5) = -0.000002;
    B << 1, 0, 1, 0, 1, 0;
    C << 1, 0, 1, 0, 1, 0;
  }
};

}  // namespace filtersynth::testing
