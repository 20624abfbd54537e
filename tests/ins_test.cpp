// Physics checks of the INS simulator and of the filters on it (issue #4). Expected values come
// from closed forms: the Earth-rate rotation of a misalignment, the static alignment limits
// (tilt = bias / g, azimuth = east drift / (Omega cos lat)).

#include "fault_limit.hpp"
#include "ins_experiment.hpp"

#include "filtersynth/models/earth.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace filtersynth;

namespace {

models::InsSimConfig perfect(double duration) {
  models::InsSimConfig c;
  c.sensor_errors = false;
  c.gyro_white_sigma = c.accel_white_sigma = -1;
  c.duration = duration;
  return c;
}

}  // namespace

// With perfect sensors the computed frame keeps its misalignment relative to a frame that the
// navigation computer rotates with Earth rate: phi(t) = exp(-[w_ie x] t) phi0 to first order, so
// |phi| is constant and phi follows the closed form (the model phi' = A phi, eq. (5)).
TEST(InsSimulator, PerfectSensorsKeepTheMisalignmentUpToEarthRotation) {
  auto c = perfect(300.0);
  c.initial_misalignment_deg = {0.05, 0.05, 0.05};  // small: first-order closed form applies
  const auto rec = models::simulate_ins(c);
  const double lat = c.latitude_deg * models::kDeg;
  const auto er = models::earth_rate_ned(lat);
  const Eigen::Vector3d w(er.north, 0, er.down);
  const Eigen::Vector3d expected = models::rotation_exp(-w * 300.0) * rec.phi0;
  EXPECT_LT((rec.phi.back() - expected).norm(), 1e-3 * rec.phi0.norm());
  EXPECT_NEAR(rec.phi.back().norm(), rec.phi0.norm(), 1e-3 * rec.phi0.norm());
  EXPECT_GT((rec.phi.back() - rec.phi0).norm(), 1e-3 * rec.phi0.norm());  // it does rotate
}

TEST(InsSimulator, MeasurementsMatchTheErrorModelToFirstOrder) {
  auto c = perfect(1.0);
  c.initial_misalignment_deg = {0.02, -0.03, 0.04};
  const auto rec = models::simulate_ins(c);
  models::InsModelConfig m;
  m.gravity = rec.gravity;
  const auto p = models::ins_plant(m);
  const Eigen::Vector3d y = p.C * rec.phi0;  // no sensor errors: y = C phi
  EXPECT_LT((rec.y.front() - y).norm(), 1e-3 * y.norm());
}

TEST(InsSimulator, BadConfigurationIsRejected) {
  models::InsSimConfig c;
  c.rate = 0;
  EXPECT_THROW(models::simulate_ins(c), std::invalid_argument);
  c = models::InsSimConfig{};
  c.faults.push_back({models::SensorFault::Sensor::kGyro, 3, 1e-6, 0, 1});
  EXPECT_THROW(models::simulate_ins(c), std::invalid_argument);
}

// A converged filter on a constant-bias run respects the static alignment limits: the tilt error
// equals -bias/g (the bias is not separable from tilt), the azimuth error east drift / (W cos lat).
TEST(InsFilters, ConvergedErrorsMatchTheStaticAlignmentLimits) {
  auto c = perfect(1500.0);
  c.initial_misalignment_deg = {0.5, 0.5, 5.0};
  const double g = models::normal_gravity(c.latitude_deg * models::kDeg);
  const double bias = 100e-6 * g, drift = 0.05 * models::kDegPerHour;
  c.faults = {{models::SensorFault::Sensor::kAccel, 0, bias, 0, 1e9},
              {models::SensorFault::Sensor::kGyro, 1, drift, 0, 1e9}};
  const auto rec = models::simulate_ins(c);
  models::InsModelConfig m;
  m.fault_channels.clear();  // the classical alignment filter: no fault state
  const auto plant = models::ins_plant(m);
  filters::AdftFilter adft(
      plant,
      examples::kalman_standin_gain(plant, rec.dt, examples::kStandinAngleDensity, 0.0, nullptr),
      [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_g(x.head<3>())); },
      [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_h(x.head<3>())); });
  examples::Curve curve;
  examples::run_filter(adft, rec, 0.0, 1, &curve);
  const Eigen::Vector3d e = curve.error.back();
  const double wn = models::kEarthRate * std::cos(c.latitude_deg * models::kDeg);
  // x-accelerometer (north, level attitude) bias: f_N = g phi_E + b, so phi_E^ = phi_E + b/g.
  EXPECT_NEAR(e[1], -bias / g, 0.2 * bias / g);
  // east gyro drift d: y3 = -(w_E + d); the filter explains it by azimuth: phi_D^ - phi_D = -d /
  // wn.
  EXPECT_NEAR(e[2], drift / wn, 0.2 * drift / wn);
  EXPECT_LT(std::abs(e[0]), 0.2 * bias / g);
}

// Each fault of Table 1 moves the estimates the way physics says. With eps = -(gyro error in n)
// (ins_error_model.hpp), a +1 deg/h z-gyro fault (z = down at level attitude) must drive the
// fault estimate wf^ towards -1 deg/h; an x-accelerometer fault b (north) shifts the tilt
// estimate phi_E^ by b/g (f_N = g phi_E + b), i.e. the error phi_E - phi_E^ towards -b/g.
TEST(InsFilters, FaultsMoveTheEstimatesInThePhysicalDirection) {
  const double g = models::normal_gravity(39.9 * models::kDeg);
  models::InsModelConfig m;
  const auto plant = models::ins_plant(m);
  const auto gain =
      examples::kalman_standin_gain(plant, 0.01, examples::kStandinAngleDensity,
                                    std::pow(1.0 * models::kDegPerHour, 2) / 30.0, nullptr);
  auto gfun = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_g(x.head<3>())); };
  auto hfun = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_h(x.head<3>())); };
  for (const auto& sc : examples::paper_scenarios(g)) {
    if (sc.name != "gyro_z" && sc.name != "accel_x") continue;
    auto c = perfect(300.0);
    c.faults = sc.faults;
    const auto rec = models::simulate_ins(c);
    auto c0 = perfect(300.0);
    const auto rec0 = models::simulate_ins(c0);
    filters::AdftFilter f(plant, gain, gfun, hfun), f0(plant, gain, gfun, hfun);
    examples::Curve cu, cu0;
    examples::run_filter(f, rec, 0.0, 1, &cu);
    examples::run_filter(f0, rec0, 0.0, 1, &cu0);
    const size_t k = size_t(299.0 / rec.dt);  // just before the fault ends
    if (sc.name == "gyro_z") {
      // The fault estimate is the last state; compare with the fault-free run.
      filters::AdftFilter fa(plant, gain, gfun, hfun);
      fa.reset(Eigen::VectorXd::Zero(9));
      for (size_t i = 0; i <= k; ++i) fa.step(rec.y[i], rec.dt);
      EXPECT_LT(fa.state()[8], -0.5 * models::kDegPerHour) << "wf^ after 149 s of a +1 deg/h fault";
    } else {
      const double b = sc.faults[0].magnitude;
      EXPECT_NEAR(cu.error[k][1] - cu0.error[k][1], -b / g, 0.1 * b / g);
    }
  }
}

// The Kalman stand-in by two codes: SLICOT SB02OD (the DARE, used by ins_alignment) and the
// project's own Riccati recursion, for the configuration ins_alignment ships (100 Hz, gyro-D fault
// channel) and the classical one without fault state. Agreement to 1e-8 (relative, ||.||_F;
// measured 6e-10 with the fault state): the recursion's floor, which stops when K moves by less
// than 1e-10 over 1000 steps. The sensor-error rows are exactly 0 in both.
TEST(InsFilters, KalmanStandinDareAgreesWithTheRiccatiRecursion) {
  for (bool fault : {true, false}) {
    models::InsModelConfig m;
    if (fault)
      m.fault_channels = {int(models::SensorChannel::kGyroD)};
    else
      m.fault_channels.clear();
    const auto plant = models::ins_plant(m);
    const double fd = fault ? std::pow(1.0 * models::kDegPerHour, 2) / 30.0 : 0.0;
    int steps = -1, none = -1;
    const Eigen::MatrixXd own = examples::kalman_standin_gain_iterated(
        plant, 0.01, examples::kStandinAngleDensity, fd, &steps);
    const Eigen::MatrixXd ref =
        examples::kalman_standin_gain(plant, 0.01, examples::kStandinAngleDensity, fd, &none);
    const double diff = (ref - own).norm() / own.norm();
    std::printf(
        "stand-in (fault state %d): SB02OD vs %d-step recursion: relative difference %.2e\n",
        int(fault), steps, diff);
    EXPECT_EQ(none, 0);
    EXPECT_LT(diff, 1e-8);
    const int nx = int(plant.nx()), nw = int(plant.nw());
    EXPECT_EQ(ref.middleRows(nx, nw).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(own.middleRows(nx, nw).cwiseAbs().maxCoeff(), 0.0);
  }
}

// The tuned UKF (issue 12 item 5) carries the simulator's own noise, checked against the
// figures written out by hand: P0 = the initial misalignment (0.5, 0.5, 5 deg) squared and the
// Gauss-Markov variances (0.05 deg/h, 50 ug); Q = 2 sigma^2 / tau on the Markov states (so that
// the stationary variance Q tau / 2 of b' = -b / tau + w is sigma^2) and (0.05 deg/h)^2 dt on
// the angles; R = the white noise per sample. The paper-tuned UKF keeps its own figures.
TEST(InsFilters, TunedUkfCarriesTheSimulatorNoise) {
  models::InsSimConfig sim;  // defaults: 100 Hz, 39.9 deg N
  models::InsModelConfig m;
  const filters::UkfModel u = examples::tuned_ukf_model(m, sim);
  const double deg = M_PI / 180.0, dph = deg / 3600.0;
  const double g = models::normal_gravity(39.9 * deg);
  const double sg = 0.05 * dph, sa = 50e-6 * g, dt = 0.01;
  const double p0[8] = {std::pow(0.5 * deg, 2),
                        std::pow(0.5 * deg, 2),
                        std::pow(5 * deg, 2),
                        sg * sg,
                        sg * sg,
                        sg * sg,
                        sa * sa,
                        sa * sa};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(u.P0(i, i), p0[i], 1e-9 * p0[i]) << i;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(u.Q(i, i), sg * sg * dt, 1e-9 * sg * sg * dt) << i;
    EXPECT_NEAR(u.Q(3 + i, 3 + i) * 3600.0 / 2.0, sg * sg, 1e-9 * sg * sg) << i;
  }
  for (int i = 6; i < 8; ++i) EXPECT_NEAR(u.Q(i, i) * 1800.0 / 2.0, sa * sa, 1e-9 * sa * sa);
  EXPECT_NEAR(u.R(0, 0), sa * sa, 1e-9 * sa * sa);
  EXPECT_NEAR(u.R(2, 2), sg * sg, 1e-9 * sg * sg);
  EXPECT_EQ((u.P0 - Eigen::MatrixXd(u.P0.diagonal().asDiagonal())).norm(), 0.0);
  // A simulator with other noise moves the tuned UKF with it, the paper's UKF not.
  sim.gyro_markov_sigma = 0.2 * dph, sim.rate = 200;
  const filters::UkfModel u2 = examples::tuned_ukf_model(m, sim);
  EXPECT_NEAR(u2.Q(4, 4), 2 * std::pow(0.2 * dph, 2) / 3600.0, 1e-9 * u2.Q(4, 4));
  EXPECT_NEAR(u2.Q(0, 0), sg * sg * 0.005, 1e-9 * u2.Q(0, 0));
  EXPECT_NEAR(examples::paper_ukf_model(m).Q(0, 0), std::pow(0.1 * dph, 2), 1e-20);
}

// The tuned UKF is a consistent filter on the simulator: on a fault-free run it reaches the
// static azimuth limit eps_E / (Omega cos L) of the run's own east drift (docs/ins.md), within
// the drift's own change over the run and the filter's noise.
TEST(InsFilters, TunedUkfReachesTheStaticAzimuthLimit) {
  models::InsSimConfig sim;
  sim.seed = 1000;
  const auto rec = models::simulate_ins(sim);
  filters::Ukf ukf(examples::tuned_ukf_model(models::InsModelConfig{}, sim));
  examples::Curve curve;
  examples::run_filter(ukf, rec, 0.0, 1, &curve);
  ASSERT_TRUE(ukf.healthy());
  const double wn = models::kEarthRate * std::cos(39.9 * models::kDeg);
  // As in ConvergedErrorsMatchTheStaticAlignmentLimits: an east gyro error d leaves the azimuth
  // error phi_D - phi_D^ = d / wn. Both are averaged over the last 60 s (the recorded gyro error
  // includes the per-sample white noise, as large as the drift itself).
  double d = 0.0, e = 0.0;
  long n = 0;
  for (size_t k = 0; k < rec.t.size(); ++k)
    if (rec.t[k] > 240.0) d += rec.gyro_error[k][1], e += curve.error[k][2], ++n;
  d /= double(n), e /= double(n);
  EXPECT_NEAR(e, d / wn, 0.25 * std::abs(d / wn) + 20e-5);
}

// The static limit of a level-accelerometer fault: the tilt-equivalent step b/g while the fault
// is on. Table 1's 3 mg x fault over 150-300 s in the window (30, 300]: p = 150 / 270.
TEST(InsFilters, LevelFaultLimitIsTheTiltEquivalentStep) {
  const double g = 9.80163;
  const auto sc = examples::paper_scenarios(g);
  const double p = 150.0 / 270.0;
  for (const auto& s : sc) {
    const auto lim = examples::level_fault_limit(s, g, 30.0, 300.0);
    if (s.name == "accel_x") {
      EXPECT_EQ(lim.axis, 1);  // f_N = g phi_E + b: the level y channel
      EXPECT_NEAR(lim.std, 3e-3 * std::sqrt(p * (1 - p)), 1e-12);
      EXPECT_NEAR(lim.rms, 3e-3 * std::sqrt(p), 1e-12);
    } else if (s.name == "accel_y") {
      EXPECT_EQ(lim.axis, 0);
      EXPECT_NEAR(lim.std, 10e-3 * std::sqrt(p * (1 - p)), 1e-12);
    } else {
      EXPECT_EQ(lim.axis, -1) << s.name;  // gyro and vertical-accelerometer faults: no such limit
    }
  }
}

// The gyro_z fault estimate of issue 12 item 4 (within 10 % of the injected 1 deg/h over
// 250-300 s) is out of every estimator's reach. The fault F is the growth rate of phi_D, which the
// measurements see only as W_N phi_D in y3 = W_D phi_N + W_N phi_D + eps_E, beside the east gyro
// drift eps_E; its Gauss-Markov increments (density q = 2 sigma^2 / tau) look the same as W_N F t.
// Closed form (differentiate y3: W_N F plus white noise of density q, averaged over the T s since
// the onset): Var F(T) = q / (W_N^2 T), so sigma_F = sigma sqrt(2 / tau) / (W_N sqrt(T)); the
// mean of those estimates over T1..T2 has Var = q / W_N^2 * 2 ((T2 - T1) - T1 ln(T2 / T1)) /
// (T2 - T1)^2. The closed form leaves out the gyro white noise, the Ornstein-Uhlenbeck pull
// towards 0 and the pre-onset data, which move the figures by 1-3 % (measured below). Golden
// values: docs/experiments/fault_bound.py, an independent numpy code (its own Riccati recursion,
// checked against the covariance of the joint truth/filter system to 4e-9).
TEST(InsFilters, FaultEstimateLimitIsTheEastDriftWander) {
  models::InsSimConfig sim;  // the simulator's defaults: 0.05 deg/h, 3600 s, 100 Hz, 300 s
  const double g = models::normal_gravity(sim.latitude_deg * models::kDeg);
  const examples::Scenario gyro = examples::paper_scenarios(g).at(0);
  ASSERT_EQ(gyro.name, "gyro_z");
  const auto lim = examples::fault_estimate_limit(sim, gyro.faults.at(0), 250.0, 300.0);
  const double dph = models::kDegPerHour, wn = models::kEarthRate * std::cos(39.9 * models::kDeg);
  const double q = 2 * std::pow(0.05 * dph, 2) / 3600.0;
  const auto closed = [&](double T) { return std::sqrt(q / (wn * wn * T)); };
  const double T1 = 100.0, T2 = 150.0;
  const double closed_window =
      std::sqrt(q / (wn * wn) * 2 * ((T2 - T1) - T1 * std::log(T2 / T1))) / (T2 - T1);
  EXPECT_NEAR(lim.std_from / closed(T1), 1.0, 0.04);            // 2.162 against 2.107 deg/h
  EXPECT_NEAR(lim.std_to / closed(T2), 1.0, 0.03);              // 1.740 against 1.720
  EXPECT_NEAR(lim.std_window_mean / closed_window, 1.0, 0.03);  // 1.862 against 1.832
  // docs/experiments/fault_bound.py (sigma_F 100 deg/h, zero-mean prior of the misalignment).
  EXPECT_NEAR(lim.std_from / dph, 2.1622652, 2e-5);
  EXPECT_NEAR(lim.std_to / dph, 1.7400736, 2e-5);
  EXPECT_NEAR(lim.std_window_mean / dph, 1.8615095, 2e-5);
  // Out of reach per seed and for the mean of ins_alignment's 20 seeds: the tolerance 0.1 deg/h is
  // below a quarter of the optimal estimator's standard error.
  EXPECT_GT(lim.std_window_mean / std::sqrt(20.0), 4 * 0.1 * dph);
  // Without the east drift's increments the wander is gone and the bound drops to the gyro white
  // noise's (about 0.2-0.3 deg/h): the east drift is what limits the fault estimate.
  models::InsSimConfig steady = sim;
  steady.gyro_tau = 1e12;  // the drift keeps its N(0, sigma^2) start and stays constant
  const auto white = examples::fault_estimate_limit(steady, gyro.faults.at(0), 250.0, 300.0);
  EXPECT_LT(white.std_from, 0.2 * lim.std_from);
  EXPECT_GT(white.std_from, 0.1 * dph);
  // With the second-order y3 term phi_N eps_D (the fault steps y3 by phi_N F at its onset, at
  // the simulator's fixed 0.5 deg tilt) the bound drops to 0.38 deg/h, still above 0.1 deg/h per
  // seed. Golden values: docs/experiments/fault_bound.py (its second-order model).
  const auto sec = examples::fault_estimate_limit(sim, gyro.faults.at(0), 250.0, 300.0, true);
  EXPECT_NEAR(sec.std_from / dph, 0.3786876, 2e-5);
  EXPECT_NEAR(sec.std_to / dph, 0.3746355, 2e-5);
  EXPECT_NEAR(sec.std_window_mean / dph, 0.3759814, 2e-5);
  EXPECT_GT(sec.std_window_mean, 3 * 0.1 * dph);
  EXPECT_THROW(examples::fault_estimate_limit(sim, gyro.faults.at(0), 100.0, 300.0),
               std::invalid_argument);  // the window starts before the onset
}
