#include "fault_limit.hpp"

#include "filtersynth/models/earth.hpp"
#include "filtersynth/models/ins_error_model.hpp"
#include "ins_experiment.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <stdexcept>

namespace filtersynth::examples {
namespace {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat93 = Eigen::Matrix<double, 9, 3>;
using Mat39 = Eigen::Matrix<double, 3, 9>;
using Mat3 = Eigen::Matrix3d;
constexpr int kF = 8;  // the fault amplitude's index in the state

// The simulator's sampled linear model (models/src/ins_simulator.cpp), state before row k
// x_k = [phi_{k-1} (3), gyro drift_k (3, in the model's sign eps = -dw^n), accelerometer bias_k
// (N, E), F]: row k measures y_k = C x_k + r_k with the attitude held at the start of the step,
// then phi moves over the step with the same gyro sample: x_{k+1} = Phi_k x_k + w_k, where Phi_k
// carries F into the faulty axis from the fault's first sample on. E w r' = S: the white gyro
// sample of the east axis is in y3 and in that step of phi.
struct SampledModel {
  Mat9 Phi_off, Phi_on, Q, P0;
  Mat3 Ad;               // phi_k = Ad phi_{k-1} with perfect sensors
  Eigen::Vector3d phi0;  // the simulator's fixed initial misalignment, rad
  Mat39 C;
  Mat3 R;
  Mat93 S;
  double dt = 0.0;
};

SampledModel sampled_model(const models::InsSimConfig& sim, int axis) {
  const SimulatorNoise n = simulator_noise(sim);
  const double lat = sim.latitude_deg * models::kDeg;
  const double g = sim.gravity > 0 ? sim.gravity : models::normal_gravity(lat);
  const models::EarthRateNed er = models::earth_rate_ned(lat);
  const double wn = er.north, wd = -er.down;  // Omega_N, Omega_D (the paper's, both > 0 north)
  SampledModel m;
  m.dt = n.dt;
  Mat3 A;
  A << 0, -wd, 0, wd, 0, wn, 0, -wn, 0;  // phi' = -w_ie x phi + eps (docs/ins.md)
  Eigen::Matrix<double, 6, 6> Z = Eigen::Matrix<double, 6, 6>::Zero();
  Z.topLeftCorner<3, 3>() = A * n.dt, Z.topRightCorner<3, 3>() = Mat3::Identity() * n.dt;
  const Eigen::Matrix<double, 6, 6> E = Z.exp();  // eps held over the step: exact
  const Mat3 Ad = E.topLeftCorner<3, 3>(), Gd = E.topRightCorner<3, 3>();
  const double pg = std::exp(-n.dt / n.gyro_tau), pa = std::exp(-n.dt / n.accel_tau);
  m.Phi_off.setZero();
  m.Phi_off.block<3, 3>(0, 0) = Ad, m.Phi_off.block<3, 3>(0, 3) = Gd;
  m.Phi_off.block<3, 3>(3, 3) = pg * Mat3::Identity();
  m.Phi_off.block<2, 2>(6, 6) = pa * Eigen::Matrix2d::Identity();
  m.Phi_off(kF, kF) = 1.0;
  m.Phi_on = m.Phi_off;
  m.Phi_on.block<3, 1>(0, kF) = Gd.col(axis);
  const double sg2 = n.gyro_markov * n.gyro_markov, sa2 = n.accel_markov * n.accel_markov;
  const double wg2 = n.gyro_white * n.gyro_white, wa2 = n.accel_white * n.accel_white;
  m.Q.setZero();
  m.Q.block<3, 3>(0, 0) = wg2 * Gd * Gd.transpose();
  m.Q.block<3, 3>(3, 3) = sg2 * (1 - pg * pg) * Mat3::Identity();
  m.Q.block<2, 2>(6, 6) = sa2 * (1 - pa * pa) * Eigen::Matrix2d::Identity();
  m.C.setZero();
  m.C(0, 1) = g, m.C(0, 6) = 1.0;                 // f_N = g phi_E + b_N
  m.C(1, 0) = -g, m.C(1, 7) = 1.0;                // f_E = -g phi_N + b_E
  m.C(2, 0) = wd, m.C(2, 2) = wn, m.C(2, 4) = 1;  // y3 = W_D phi_N + W_N phi_D + eps_E
  m.R = Eigen::Vector3d(wa2, wa2, wg2).asDiagonal();
  m.S.setZero();
  m.S.block<3, 1>(0, 2) = wg2 * Gd.col(1);
  const Eigen::Vector3d phi0 = sim.initial_misalignment_deg * models::kDeg;
  m.Ad = Ad, m.phi0 = phi0;
  Eigen::Matrix<double, 9, 1> p0;
  p0 << phi0.cwiseProduct(phi0), sg2, sg2, sg2, sa2, sa2, kFaultPriorStd * kFaultPriorStd;
  m.P0 = p0.asDiagonal();
  return m;
}

// The measurement matrix of row k: C, and with `second_order` the y3 terms (phi x eps)_E =
// phi_N eps_D - phi_D eps_N (eps with the fault `on` its axis) at the misalignment `phi`.
Mat39 row_c(const SampledModel& m, bool second_order, const Eigen::Vector3d& phi, bool on,
            int axis) {
  Mat39 C = m.C;
  if (!second_order) return C;
  C(2, 5) += phi[0], C(2, 3) -= phi[2];
  if (on) C(2, kF) = axis == 2 ? phi[0] : (axis == 0 ? -phi[2] : 0.0);
  return C;
}

}  // namespace

FaultEstimateLimit fault_estimate_limit(const models::InsSimConfig& sim,
                                        const models::SensorFault& fault, double t_from,
                                        double t_to, bool second_order) {
  sim.validate();
  if (fault.sensor != models::SensorFault::Sensor::kGyro || fault.axis < 0 || fault.axis > 2)
    throw std::invalid_argument("fault_estimate_limit: a gyro fault on axis 0, 1 or 2 expected");
  if (!sim.attitude_deg.isZero())
    throw std::invalid_argument("fault_estimate_limit: level attitude with heading 0 expected");
  if (!(fault.start < t_from && t_from <= t_to && t_to <= sim.duration))
    throw std::invalid_argument("fault_estimate_limit: fault.start < t_from <= t_to <= duration");
  const SampledModel m = sampled_model(sim, fault.axis);
  const long K = std::lround(sim.duration * sim.rate);
  // One-step predictor with correlated noise: K_k = (Phi P C' + S)(C P C' + R)^-1,
  // P <- Phi P Phi' + Q - K_k (C P C' + R) K_k'. After row k, P is the covariance of the error
  // e_k of the estimate given y_1..y_k; e_k = (Phi_k - K_k C) e_{k-1} + w_k - K_k r_k with the
  // new noise independent of e_{k-1}, so H_k = (Phi_k - K_k C) H_{k-1} + P_k sums the
  // covariances of e_k with every earlier e_j of the window, and Var(sum of the window's e_k) =
  // sum_k (2 H_k - P_k) (entry F, F).
  Mat9 P = m.P0, H = Mat9::Zero();
  FaultEstimateLimit lim;
  double window_var = 0.0;
  long in_window = 0;
  bool started = false;
  Eigen::Vector3d phi = m.phi0;  // phi_{k-1} on the perfect-sensor path (second order only)
  for (long k = 1; k <= K; ++k) {
    const double t_mid = (double(k) - 0.5) * m.dt, t = double(k) * m.dt;  // as the simulator
    const bool on = t_mid >= fault.start && t_mid < fault.end;
    const Mat9& Phi = on ? m.Phi_on : m.Phi_off;
    const Mat39 C = row_c(m, second_order, phi, on, fault.axis);
    phi = m.Ad * phi;
    const Mat3 Sg = C * P * C.transpose() + m.R;
    const Mat93 Kk =
        (Sg.transpose().ldlt().solve((Phi * P * C.transpose() + m.S).transpose())).transpose();
    P = Phi * P * Phi.transpose() + m.Q - Kk * Sg * Kk.transpose();
    P = (0.5 * (P + P.transpose())).eval();
    if (t < t_from || t > t_to) continue;
    if (!started) lim.std_from = std::sqrt(P(kF, kF)), started = true;
    H = ((Phi - Kk * C) * H).eval() + P;
    window_var += 2 * H(kF, kF) - P(kF, kF), ++in_window;
    lim.std_to = std::sqrt(P(kF, kF));
  }
  lim.std_window_mean = in_window ? std::sqrt(window_var) / double(in_window) : 0.0;
  return lim;
}

}  // namespace filtersynth::examples
