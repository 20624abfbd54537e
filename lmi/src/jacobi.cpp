#include "filtersynth/lmi/jacobi.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace filtersynth::synthesis {

Eigen::VectorXd jacobi_scaling(const Eigen::VectorXd& diagonal) {
  Eigen::VectorXd d(diagonal.size());
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    const double a = std::abs(diagonal[i]);
    d[i] = (a > 0 && std::isfinite(a)) ? 1.0 / std::sqrt(a) : 1.0;
  }
  return d;
}

double JacobiScaledSpectrum::condition() const {
  return std::abs(min_eigenvalue) /
         std::max(std::abs(max_eigenvalue), std::numeric_limits<double>::min());
}

JacobiScaledSpectrum jacobi_scaled_spectrum(const Eigen::MatrixXd& M) {
  const Eigen::VectorXd d = jacobi_scaling(M.diagonal());
  const Eigen::MatrixXd Ms = d.asDiagonal() * (0.5 * (M + M.transpose())) * d.asDiagonal();
  const Eigen::VectorXd ev =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
  return {ev.maxCoeff(), ev.minCoeff(), Ms.norm()};
}

bool strictly_negative(double max_eigenvalue, double rounding, double scaled_max_eigenvalue,
                       double scaled_rounding) {
  return max_eigenvalue < -rounding || scaled_max_eigenvalue < -scaled_rounding;
}

bool strictly_negative(const JacobiScaledSpectrum& s) {
  const double rounding =
      kRoundingFactor * std::numeric_limits<double>::epsilon() * s.frobenius_norm;
  return s.max_eigenvalue < -rounding;
}

}  // namespace filtersynth::synthesis
