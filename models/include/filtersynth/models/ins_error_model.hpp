#pragma once
// The stationary-base INS error model of the paper, eqs. (11), (14)-(17) and Section 4, shared by
// the ADFT filter and the UKF (it is the filters' model, not the simulator).
//
// Conventions (docs/ins.md derives them from the strapdown equations):
//   x = [phi_N, phi_E, phi_D] (rad), with C_n^p = I - [phi x] to first order, eq. (2);
//   w = [eps_N, eps_E, eps_D, nabla_N, nabla_E]: eps = -(gyro error resolved in n) (rad/s),
//       nabla = accelerometer error resolved in n (m/s^2);
//   y = [f_N, f_E, w_E]: the level specific-force components and the NEGATED east angular rate,
//       all resolved in the computed frame p (m/s^2, m/s^2, rad/s).
// With these, phi' = A phi + G g(phi) + B w (+ faults) and y = C phi + H h(phi) + D w hold with
// the paper's A, C, G, H and D whose east-gyro row measures eps_E (notes, section 2).

#include "filtersynth/theorem1/plant.hpp"

#include <Eigen/Dense>

#include <string>

namespace filtersynth::models {

/// Sensor-error channels of w, and the fault channels a design may carry.
enum class SensorChannel { kGyroN = 0, kGyroE = 1, kGyroD = 2, kAccelN = 3, kAccelE = 4 };

/// Parameters of the model (defaults: Section 4 of the paper).
struct InsModelConfig {
  double latitude_deg = 39.9;
  double gravity = 9.801609;  ///< m/s^2, the paper's value (WGS-84 gives 9.80163 at 39.9 deg).
  double tau_gyro = 3600.0;   ///< s, Gauss-Markov correlation time of the gyro drifts.
  double tau_accel = 1800.0;  ///< s, of the accelerometer biases.
  /// Fault channels: indices into w (0..4); each adds one fault state with Bf = B e_k, Df = D e_k.
  std::vector<int> fault_channels{int(SensorChannel::kGyroD)};
  /// Initial error X(0) for the guaranteed cost: the paper's initial misalignment, deg.
  Eigen::Vector3d initial_misalignment_deg{0.5, 0.5, 5.0};
};

/// The plant (14)-(15) with Section 4's numbers (B1, D1, E, Cd, C2, U1, U2 of eq. (20)).
/// @throws std::invalid_argument on a fault channel outside 0..4 or a repeated one.
synthesis::Plant ins_plant(const InsModelConfig& config);

/// g(x) of eq. (16): the fifth-order Taylor remainder of the Earth-rate coupling.
Eigen::Vector3d ins_g(const Eigen::Vector3d& x);
/// h(x) of eq. (17).
Eigen::Vector3d ins_h(const Eigen::Vector3d& x);

/// Conversion constants.
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;           ///< rad per degree
inline constexpr double kArcsec = kPi / 648000.0;     ///< rad per arc second
inline constexpr double kDegPerHour = kDeg / 3600.0;  ///< rad/s per deg/h

}  // namespace filtersynth::models
