#include "filtersynth/models/ins_error_model.hpp"

#include "filtersynth/models/earth.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

namespace filtersynth::models {

using synthesis::Matrix;

synthesis::Plant ins_plant(const InsModelConfig& cfg) {
  const double lat = cfg.latitude_deg * kDeg, g = cfg.gravity;
  const double wn = kEarthRate * std::cos(lat),
               wd = kEarthRate * std::sin(lat);  // paper's Omega_N, Omega_D
  synthesis::Plant p;
  p.A = Matrix{{0, -wd, 0}, {wd, 0, wn}, {0, -wn, 0}};
  p.C = Matrix{{0, g, 0}, {-g, 0, 0}, {wd, 0, wn}};
  p.B = Matrix::Zero(3, 5);
  p.B.leftCols(3).setIdentity();
  p.D = Matrix{{0, 0, 0, 1, 0}, {0, 0, 0, 0, 1}, {0, 1, 0, 0, 0}};
  p.G = wn * Eigen::Vector3d(1, 1, -1).asDiagonal().toDenseMatrix();
  p.H = wn * Eigen::Vector3d(0, 0, 1).asDiagonal().toDenseMatrix();
  p.W = Eigen::Matrix<double, 5, 1>(-1 / cfg.tau_gyro, -1 / cfg.tau_gyro, -1 / cfg.tau_gyro,
                                    -1 / cfg.tau_accel, -1 / cfg.tau_accel)
            .asDiagonal()
            .toDenseMatrix();
  p.E = Eigen::Matrix<double, 5, 1>(1e-4 * kArcsec, 1e-4 * kArcsec, 1e-4 * kArcsec, 1e-7 * g,
                                    1e-7 * g)
            .asDiagonal()
            .toDenseMatrix();
  p.B1 = Matrix{{0.01 * kArcsec}, {0.01 * kArcsec}, {0.1 * kArcsec}};
  p.D1 = Matrix{{1e-5 * g}, {1e-5 * g}, {0.1 * kArcsec}};
  const double a = kPi / 18, b = kPi * kPi / 648;
  p.U1 = Matrix{{0, 0, a}, {0, 0, b}, {a, b, (18 * kPi + kPi * kPi) / 324}};
  p.U2 = Matrix{{0, 0, 0}, {0, 0, 0}, {0, 0, b}};
  std::set<int> seen;
  p.Bf = Matrix::Zero(3, Eigen::Index(cfg.fault_channels.size()));
  p.Df = Matrix::Zero(3, Eigen::Index(cfg.fault_channels.size()));
  for (size_t j = 0; j < cfg.fault_channels.size(); ++j) {
    const int k = cfg.fault_channels[j];
    if (k < 0 || k > 4 || !seen.insert(k).second)
      throw std::invalid_argument(
          "INS model: fault channels must be distinct indices in 0..4 (eps_N, eps_E, eps_D, "
          "nabla_N, nabla_E), found " +
          std::to_string(k));
    p.Bf.col(Eigen::Index(j)) = p.B.col(k);
    p.Df.col(Eigen::Index(j)) = p.D.col(k);
  }
  // Section 4's weights, printed with 8 entries (no fault state): padded by augment().
  p.Cd = Matrix{{0.1, 0.1, 0.01, 0, 0, 0, 0, 0}};
  p.C2 = Matrix{{1e-6 * g, 1e-6 * g, 1e-5 * g, 0.01 * kDeg, 0.01 * kDeg, 0.01 * kDeg, 0.1 * kDeg,
                 0.1 * kDeg}};
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(8);
  x0.head(3) = cfg.initial_misalignment_deg * kDeg;
  p.X0 = x0;
  return p;
}

Eigen::Vector3d ins_g(const Eigen::Vector3d& x) {
  const double d = x[2], d2 = d * d, d3 = d2 * d, d4 = d3 * d, d5 = d4 * d;
  const double phibar_e = x[0] * (d - d3 / 6 + d5 / 120) + x[1] * (-d2 / 2 + d4 / 24);
  return {d2 / 2 - d4 / 24, -d3 / 6 + d5 / 120, phibar_e};
}

Eigen::Vector3d ins_h(const Eigen::Vector3d& x) {
  const double d = x[2], d3 = d * d * d;
  return {0.0, 0.0, -d3 / 6 + d3 * d * d / 120};
}

}  // namespace filtersynth::models
