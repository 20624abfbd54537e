#pragma once
// A stationary-base strapdown INS simulator that is not the filters' model: the computed frame p
// is propagated with exact rotation math from simulated gyro outputs, and the measurements are
// formed from simulated accelerometer and gyro outputs resolved in p (docs/ins.md).
//
//   true body attitude C_b^n constant (stationary); gyro  w~ = C_n^b w_ie^n + drift + noise +
//   fault, accelerometer f~ = C_n^b [0 0 -g]' + bias + noise + fault, both in the body frame;
//   C_b^p(k+1) = exp(-[w_ie^n x] dt) C_b^p(k) exp([w~ x] dt)   (rates held over each step);
//   y = [ (C_b^p f~)_N, (C_b^p f~)_E, -(C_b^p w~)_E ]          (ins_error_model.hpp conventions);
//   true misalignment from C_n^p = C_b^p C_n^b by eq. (2): phi_D = atan2(C12, C11),
//   phi_E = -C13, phi_N = C23.
// Drifts and biases are first-order Gauss-Markov processes, discretised exactly
// (b(k+1) = exp(-dt/tau) b(k) + sigma sqrt(1 - exp(-2 dt/tau)) n(k), b(0) ~ N(0, sigma^2)).

#include <Eigen/Dense>

#include <cstdint>
#include <string>
#include <vector>

namespace filtersynth::models {

/// A bias fault on one sensor axis over [start, end) seconds (Table 1).
struct SensorFault {
  enum class Sensor { kGyro, kAccel } sensor = Sensor::kGyro;
  int axis = 2;            ///< Body axis 0 = x (front), 1 = y (right), 2 = z (down).
  double magnitude = 0.0;  ///< rad/s for a gyro, m/s^2 for an accelerometer.
  double start = 150.0, end = 300.0;
};

/// Simulator settings (defaults: Section 4 of the paper and notes section 5).
struct InsSimConfig {
  double latitude_deg = 39.9;
  double gravity = 0.0;  ///< m/s^2; 0 means WGS-84 normal gravity at the latitude.
  Eigen::Vector3d attitude_deg{0.0, 0.0, 0.0};  ///< True roll, pitch, yaw (deg), Z-Y-X order.
  Eigen::Vector3d initial_misalignment_deg{0.5, 0.5, 5.0};  ///< phi_N, phi_E, phi_D.
  double duration = 300.0;                                  ///< s
  double rate = 100.0;                                      ///< IMU rate, Hz
  double gyro_markov_sigma = 0.0;   ///< rad/s; 0 means 0.05 deg/h (Section 4).
  double gyro_tau = 3600.0;         ///< s
  double accel_markov_sigma = 0.0;  ///< m/s^2; 0 means 50 micro-g.
  double accel_tau = 1800.0;        ///< s
  double gyro_white_sigma = 0.0;    ///< rad/s per sample; < 0 means none, 0 means 0.05 deg/h.
  double accel_white_sigma = 0.0;   ///< m/s^2 per sample; < 0 means none, 0 means 50 micro-g.
  bool sensor_errors = true;        ///< false: perfect sensors (physics checks).
  std::vector<SensorFault> faults;
  std::uint64_t seed = 1;

  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// The recorded run, one row per IMU sample k (time t_k = k / rate, k = 1..K).
struct InsRecord {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> y;    ///< [f_N, f_E, w_E] as in ins_error_model.hpp.
  std::vector<Eigen::Vector3d> phi;  ///< True misalignment after the step.
  std::vector<Eigen::Vector3d> gyro_error,
      accel_error;       ///< Body-frame sensor errors (incl. faults).
  Eigen::Vector3d phi0;  ///< True misalignment at t = 0.
  double gravity = 0.0;
  double dt = 0.0;
};

/// Runs the simulation. @throws std::invalid_argument from InsSimConfig::validate.
InsRecord simulate_ins(const InsSimConfig& config);

/// Rotation matrix exp([v x]) (Rodrigues).
Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& v);
/// Misalignment angles of C_n^p by eq. (2).
Eigen::Vector3d misalignment_from_dcm(const Eigen::Matrix3d& C_np);
/// C_b^n from roll, pitch, yaw (rad), Z-Y-X convention.
Eigen::Matrix3d dcm_from_euler(const Eigen::Vector3d& rpy);

}  // namespace filtersynth::models
