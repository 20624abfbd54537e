#include "ins_experiment.hpp"

#include "filtersynth/models/earth.hpp"

#include <algorithm>
#include <cmath>

namespace filtersynth::examples {

using models::kDeg;
using models::kDegPerHour;

std::vector<Scenario> paper_scenarios(double g) {
  using S = models::SensorFault::Sensor;
  const double mg = 1e-3 * g;
  return {
      {"gyro_z", {{S::kGyro, 2, 1.0 * kDegPerHour, 150.0, 300.0}}},
      {"accel_x", {{S::kAccel, 0, 3.0 * mg, 150.0, 300.0}}},
      {"accel_y", {{S::kAccel, 1, 10.0 * mg, 150.0, 300.0}}},
      {"accel_z", {{S::kAccel, 2, 5.0 * mg, 150.0, 300.0}}},
      {"fault_free", {}},
  };
}

synthesis::DesignOptions paper_design_options() {
  synthesis::DesignOptions o;  // alpha 20, lambda 0.013211, hinf preset by default
  o.units.state = Eigen::VectorXd(9);
  const double ua = 1.0, ug = 0.05 * kDegPerHour, uacc = 4.9e-4;  // 50 ug
  o.units.state << ua, ua, ua, ug, ug, ug, uacc, uacc, 1.0 * kDegPerHour;
  o.units.output = Eigen::Vector3d(uacc, uacc, ug);
  o.settle_states = {0, 1, 2};
  o.objective = synthesis::Objective::kCost;
  return o;
}

Eigen::MatrixXd paper_gain() {
  Eigen::MatrixXd L(9, 3);
  L << -0.036805, 0.043127, 0.999999,  //
      -0.026919, 0.013858, 0.000000,   //
      0.054935, -0.067048, 0.000000,   //
      -0.000001, -0.000001, 0.000000,  //
      -0.000005, 0.000002, 0.000000,   //
      -0.000001, -0.000000, 0.000000,  //
      -0.001230, -0.000861, 0.000000,  //
      -0.001230, -0.000861, 0.000000,  //
      0.141475, -0.173774, 0.056144;
  return L;
}

namespace {

// The UKF's 8-state model [phi; eps (3); nabla (2)]: (14) with the Taylor terms (16)-(17).
filters::UkfModel ukf_dynamics(const models::InsModelConfig& cfg) {
  models::InsModelConfig c = cfg;
  c.fault_channels.clear();
  const synthesis::Plant p = models::ins_plant(c);
  filters::UkfModel m;
  m.f = [p](const Eigen::VectorXd& x) {
    Eigen::VectorXd dx(8);
    const Eigen::Vector3d phi = x.head<3>();
    dx.head<3>() = p.A * phi + p.G * models::ins_g(phi) + p.B * x.tail<5>();
    dx.tail<5>() = p.W * x.tail<5>();
    return dx;
  };
  m.h = [p](const Eigen::VectorXd& x) {
    const Eigen::Vector3d phi = x.head<3>();
    return Eigen::VectorXd(p.C * phi + p.H * models::ins_h(phi) + p.D * x.tail<5>());
  };
  return m;
}

}  // namespace

filters::UkfModel paper_ukf_model(const models::InsModelConfig& cfg) {
  filters::UkfModel m = ukf_dynamics(cfg);
  const double ug = 1e-6 * cfg.gravity;
  Eigen::VectorXd p0(8), q(8);
  p0 << std::pow(1 * kDeg, 2), std::pow(1 * kDeg, 2), std::pow(10 * kDeg, 2),
      std::pow(0.2 * kDegPerHour, 2), std::pow(0.2 * kDegPerHour, 2),
      std::pow(0.2 * kDegPerHour, 2), std::pow(200 * ug, 2), std::pow(200 * ug, 2);
  q << std::pow(0.1 * kDegPerHour, 2), std::pow(0.1 * kDegPerHour, 2),
      std::pow(0.1 * kDegPerHour, 2), 0, 0, 0, 0, 0;
  m.P0 = p0.asDiagonal();
  m.Q = q.asDiagonal();
  m.R = Eigen::Vector3d(std::pow(50 * ug, 2), std::pow(50 * ug, 2), std::pow(0.05 * kDegPerHour, 2))
            .asDiagonal();
  return m;
}

SimulatorNoise simulator_noise(const models::InsSimConfig& sim) {
  const double g = sim.gravity > 0 ? sim.gravity : models::normal_gravity(sim.latitude_deg * kDeg);
  // The simulator's defaults (models/ins_simulator.hpp): 0 means the default, a negative white
  // sigma means none; no sensor errors at all when sensor_errors is false.
  auto pick = [](double v, double dflt) { return v > 0 ? v : dflt; };
  auto white = [](double v, double dflt) { return v < 0 ? 0.0 : (v > 0 ? v : dflt); };
  SimulatorNoise n;
  const bool on = sim.sensor_errors;
  n.gyro_markov = on ? pick(sim.gyro_markov_sigma, 0.05 * kDegPerHour) : 0.0;
  n.accel_markov = on ? pick(sim.accel_markov_sigma, 50e-6 * g) : 0.0;
  n.gyro_tau = sim.gyro_tau, n.accel_tau = sim.accel_tau;
  n.gyro_white = white(sim.gyro_white_sigma, 0.05 * kDegPerHour);
  n.accel_white = white(sim.accel_white_sigma, 50e-6 * g);
  n.dt = 1.0 / sim.rate;
  return n;
}

filters::UkfModel tuned_ukf_model(const models::InsModelConfig& cfg,
                                  const models::InsSimConfig& sim) {
  filters::UkfModel m = ukf_dynamics(cfg);
  const SimulatorNoise n = simulator_noise(sim);
  // P0 and R must stay positive definite (the UKF checks): floors far below every physical figure.
  const double tiny = 1e-30;
  const Eigen::Vector3d phi0 = sim.initial_misalignment_deg * kDeg;
  const double sg2 = n.gyro_markov * n.gyro_markov, sa2 = n.accel_markov * n.accel_markov;
  Eigen::VectorXd p0(8), q(8);
  p0 << phi0.cwiseProduct(phi0), sg2, sg2, sg2, sa2, sa2;
  const double qa = n.gyro_white * n.gyro_white * n.dt;
  q << qa, qa, qa, 2 * sg2 / n.gyro_tau, 2 * sg2 / n.gyro_tau, 2 * sg2 / n.gyro_tau,
      2 * sa2 / n.accel_tau, 2 * sa2 / n.accel_tau;
  m.P0 = (p0.array() + tiny).matrix().asDiagonal();
  m.Q = q.asDiagonal();
  const double ra = n.accel_white * n.accel_white, rg = n.gyro_white * n.gyro_white;
  m.R = (Eigen::Vector3d(ra, ra, rg).array() + tiny).matrix().asDiagonal();
  return m;
}

LevelFaultLimit level_fault_limit(const Scenario& sc, double gravity, double t_from,
                                  double duration) {
  LevelFaultLimit lim;
  for (const auto& f : sc.faults) {
    if (f.sensor != models::SensorFault::Sensor::kAccel || f.axis > 1) continue;
    // Body x, y = north, east at the simulator's level attitude with heading 0 (docs/ins.md):
    // the x accelerometer feeds f_N and so phi_E (axis 1), the y accelerometer phi_N (axis 0).
    lim.axis = f.axis == 0 ? 1 : 0;
    const double on = std::max(0.0, std::min(f.end, duration) - std::max(f.start, t_from));
    const double p = on / (duration - t_from), e = std::abs(f.magnitude) / gravity;
    lim.std = e * std::sqrt(p * (1 - p)), lim.rms = e * std::sqrt(p);
  }
  return lim;
}

ErrorStats run_filter(filters::Estimator& f, const models::InsRecord& rec, double t_from, int every,
                      Curve* curve) {
  f.reset(Eigen::VectorXd::Zero(f.num_states()));
  Eigen::Vector3d s1 = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();
  long n = 0;
  for (size_t k = 0; k < rec.t.size(); ++k) {
    f.step(rec.y[k], rec.dt);
    const Eigen::Vector3d e = rec.phi[k] - f.state().head<3>();
    if (rec.t[k] > t_from) s1 += e, s2 += e.cwiseProduct(e), ++n;
    if (curve && every > 0 && k % size_t(every) == 0)
      curve->t.push_back(rec.t[k]), curve->error.push_back(e);
  }
  ErrorStats st;
  for (int i = 0; i < 3; ++i) {
    const double m = n ? s1[i] / double(n) : 0.0, ms = n ? s2[i] / double(n) : 0.0;
    st.mean[size_t(i)] = m;
    st.rms[size_t(i)] = std::sqrt(ms);
    st.std[size_t(i)] = std::sqrt(std::max(0.0, ms - m * m));
  }
  return st;
}

}  // namespace filtersynth::examples

#include "filtersynth/analysis/slicot.hpp"
#include "filtersynth/theorem1/plant.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <stdexcept>

namespace filtersynth::examples {
namespace {

// The stand-in's sampled model: Phi = expm(Abar dt), per-sample process noise Qd (diagonal) and
// measurement covariance R, and the states that carry covariance ("kept": the angles and the
// fault states with process noise).
struct StandinModel {
  Eigen::MatrixXd Phi, Qd, R, C;
  std::vector<int> kept;
  int nx = 0, nw = 0;
};

StandinModel standin_model(const synthesis::Plant& plant, double dt, double angle_density,
                           double fault_density) {
  const synthesis::AugmentedSystem s = synthesis::augment(plant);
  const auto N = s.Abar.rows(), p = s.Cbar.rows();
  const int nx = s.nx, nw = s.nw, nf = s.nf;
  StandinModel m;
  m.nx = nx, m.nw = nw;
  m.Phi = (s.Abar * dt).exp();
  m.C = s.Cbar;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(N);
  for (int i = 0; i < nx; ++i) q[i] = angle_density;
  // The Gauss-Markov sensor errors get no process noise in the design: at a stationary base the
  // level biases cannot be told from tilt, nor the east drift from azimuth (notes, section 4), so
  // a gain that estimates them only moves error between states (measured: with their densities
  // 2 sigma^2 / tau, 40 % of a tilt ends up in nabla_N after 1500 s).
  for (int i = 0; i < nf; ++i) q[nx + nw + i] = fault_density;
  m.Qd = Eigen::MatrixXd(q.asDiagonal()) * dt;
  m.R = Eigen::Vector3d(std::pow(50e-6 * 9.8, 2), std::pow(50e-6 * 9.8, 2),
                        std::pow(0.05 * kDegPerHour, 2))
            .head(p)
            .asDiagonal();
  for (int i = 0; i < N; ++i)
    if (i < nx || q[i] > 0) m.kept.push_back(i);
  // The other states have no process noise and start with zero variance; they stay exactly known
  // (so their gain rows are exactly 0) as long as no kept state drives them.
  for (int i = 0; i < N; ++i)
    if (std::find(m.kept.begin(), m.kept.end(), i) == m.kept.end())
      for (int j : m.kept)
        if (s.Abar(i, j) != 0.0)
          throw std::invalid_argument(
              "kalman_standin_gain: a noise-free state is driven by state " + std::to_string(j));
  return m;
}

Eigen::MatrixXd rows_cols(const Eigen::MatrixXd& M, const std::vector<int>& r,
                          const std::vector<int>& c) {
  Eigen::MatrixXd out(r.size(), c.size());
  for (size_t i = 0; i < r.size(); ++i)
    for (size_t j = 0; j < c.size(); ++j) out(Eigen::Index(i), Eigen::Index(j)) = M(r[i], c[j]);
  return out;
}

}  // namespace

Eigen::MatrixXd kalman_standin_gain(const synthesis::Plant& plant, double dt, double angle_density,
                                    double fault_density, int* iterations) {
  const StandinModel m = standin_model(plant, dt, angle_density, fault_density);
  std::vector<int> all_out(size_t(m.C.rows()));
  for (size_t i = 0; i < all_out.size(); ++i) all_out[i] = int(i);
  const Eigen::MatrixXd Phi = rows_cols(m.Phi, m.kept, m.kept),
                        Qd = rows_cols(m.Qd, m.kept, m.kept);
  const Eigen::MatrixXd C = rows_cols(m.C, all_out, m.kept);
  // A-priori steady-state covariance: the filtering DARE, solved by SLICOT SB02OD.
  const Eigen::MatrixXd Pm = synthesis::slicot::dare(Phi.transpose(), C.transpose(), Qd, m.R);
  const Eigen::MatrixXd Kk = Pm * C.transpose() * (C * Pm * C.transpose() + m.R).inverse();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m.Phi.rows(), m.C.rows());
  for (size_t i = 0; i < m.kept.size(); ++i) K.row(m.kept[i]) = Kk.row(Eigen::Index(i));
  if (iterations) *iterations = 0;
  return K / dt;
}

Eigen::MatrixXd kalman_standin_gain_iterated(const synthesis::Plant& plant, double dt,
                                             double angle_density, double fault_density,
                                             int* iterations) {
  const StandinModel m = standin_model(plant, dt, angle_density, fault_density);
  const auto N = m.Phi.rows(), p = m.C.rows();
  // Sensor-error states start with zero variance: without process noise they stay exactly
  // known, so K1 = 0 exactly (an iteration-count-independent gain).
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(N, N) * 1e-6, K = Eigen::MatrixXd::Zero(N, p);
  P.block(m.nx, m.nx, m.nw, m.nw).setZero();
  // Converged when K moved by less than 1e-10 (relative) over a window of 1000 steps: a
  // per-step test stopped 6e-4 short of the limit on the INS model, where the fault state
  // converges slowly (found by the cross-check against SLICOT in tests/ins_test.cpp).
  Eigen::MatrixXd K_window = K;
  int it = 0;
  for (; it < 400000; ++it) {
    const Eigen::MatrixXd Pm = m.Phi * P * m.Phi.transpose() + m.Qd;
    K = Pm * m.C.transpose() * (m.C * Pm * m.C.transpose() + m.R).inverse();
    P = (Eigen::MatrixXd::Identity(N, N) - K * m.C) * Pm;
    P = 0.5 * (P + P.transpose()).eval();
    if ((it + 1) % 1000 != 0) continue;
    if ((K - K_window).norm() < 1e-10 * K.norm()) break;
    K_window = K;
  }
  if (iterations) *iterations = it;
  return K / dt;
}

}  // namespace filtersynth::examples
