// Physics checks of the INS simulator and of the filters on it (issue #4). Expected values come
// from closed forms: the Earth-rate rotation of a misalignment, the static alignment limits
// (tilt = bias / g, azimuth = east drift / (Omega cos lat)).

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
  c.faults = {{models::SensorFault::Sensor::kAccel, 0, bias, 0, 1e9}, {models::SensorFault::Sensor::kGyro, 1, drift, 0, 1e9}};
  const auto rec = models::simulate_ins(c);
  models::InsModelConfig m;
  const auto plant = models::ins_plant(m);
  filters::AdftFilter adft(plant, examples::kalman_standin_gain(plant, rec.dt, 1e-20, nullptr),
                           [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_g(x.head<3>())); },
                           [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_h(x.head<3>())); });
  examples::Curve curve;
  examples::run_filter(adft, rec, 0.0, 1, &curve);
  const Eigen::Vector3d e = curve.error.back();
  const double wn = models::kEarthRate * std::cos(c.latitude_deg * models::kDeg);
  // x-accelerometer (north, level attitude) bias: f_N = g phi_E + b, so phi_E^ = phi_E + b/g.
  EXPECT_NEAR(e[1], -bias / g, 0.2 * bias / g);
  // east gyro drift d: y3 = -(w_E + d); the filter explains it by azimuth: phi_D^ - phi_D = -d / wn.
  EXPECT_NEAR(e[2], drift / wn, 0.2 * drift / wn);
  EXPECT_LT(std::abs(e[0]), 0.2 * bias / g);
}
