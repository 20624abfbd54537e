#include "filtersynth/models/ins_simulator.hpp"

#include "filtersynth/models/earth.hpp"
#include "filtersynth/models/ins_error_model.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace filtersynth::models {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

void positive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0))
    throw std::invalid_argument(std::string("INS simulator: ") + name + " must be finite and > 0");
}

}  // namespace

Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& v) {
  const double th = v.norm();
  const Eigen::Matrix3d K = skew(v);
  if (th < 1e-8) return Eigen::Matrix3d::Identity() + K + 0.5 * K * K;
  return Eigen::Matrix3d::Identity() + std::sin(th) / th * K +
         (1 - std::cos(th)) / (th * th) * K * K;
}

Eigen::Vector3d misalignment_from_dcm(const Eigen::Matrix3d& C) {
  return {C(1, 2), -C(0, 2), std::atan2(C(0, 1), C(0, 0))};
}

Eigen::Matrix3d dcm_from_euler(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void InsSimConfig::validate() const {
  if (!(std::abs(latitude_deg) < 89.0))
    throw std::invalid_argument("INS simulator: latitude_deg must be in (-89, 89)");
  positive(duration, "duration");
  positive(rate, "rate");
  positive(gyro_tau, "gyro_tau");
  positive(accel_tau, "accel_tau");
  if (!attitude_deg.allFinite() || !initial_misalignment_deg.allFinite())
    throw std::invalid_argument("INS simulator: attitude and initial misalignment must be finite");
  for (const auto& f : faults) {
    if (f.axis < 0 || f.axis > 2)
      throw std::invalid_argument("INS simulator: fault axis must be 0, 1 or 2, found " +
                                  std::to_string(f.axis));
    if (!std::isfinite(f.magnitude) || !(f.end >= f.start))
      throw std::invalid_argument(
          "INS simulator: fault magnitude finite and end >= start expected");
  }
}

InsRecord simulate_ins(const InsSimConfig& cfg) {
  cfg.validate();
  const double lat = cfg.latitude_deg * kDeg;
  const double g = cfg.gravity > 0 ? cfg.gravity : normal_gravity(lat);
  const double dt = 1.0 / cfg.rate;
  const auto er = earth_rate_ned(lat);
  const Eigen::Vector3d w_ie(er.north, 0.0, er.down), f_n(0.0, 0.0, -g);
  const Eigen::Matrix3d C_bn = dcm_from_euler(cfg.attitude_deg * kDeg), C_nb = C_bn.transpose();
  const Eigen::Matrix3d C_np0 = rotation_exp(-cfg.initial_misalignment_deg * kDeg);
  Eigen::Matrix3d C_bp = C_np0 * C_bn;
  const Eigen::Matrix3d earth_step = rotation_exp(-w_ie * dt);

  const double sg = cfg.gyro_markov_sigma > 0 ? cfg.gyro_markov_sigma : 0.05 * kDegPerHour;
  const double sa = cfg.accel_markov_sigma > 0 ? cfg.accel_markov_sigma : 50e-6 * g;
  const double wg = cfg.gyro_white_sigma < 0
                        ? 0.0
                        : (cfg.gyro_white_sigma > 0 ? cfg.gyro_white_sigma : 0.05 * kDegPerHour);
  const double wa = cfg.accel_white_sigma < 0
                        ? 0.0
                        : (cfg.accel_white_sigma > 0 ? cfg.accel_white_sigma : 50e-6 * g);
  const double pg = std::exp(-dt / cfg.gyro_tau), pa = std::exp(-dt / cfg.accel_tau);
  const double qg = sg * std::sqrt(1 - pg * pg), qa = sa * std::sqrt(1 - pa * pa);

  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto randn3 = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  Eigen::Vector3d drift = Eigen::Vector3d::Zero(), bias = Eigen::Vector3d::Zero();
  if (cfg.sensor_errors) drift = sg * randn3(), bias = sa * randn3();

  InsRecord rec;
  rec.gravity = g, rec.dt = dt;
  rec.phi0 = misalignment_from_dcm(C_np0);
  const long K = std::lround(cfg.duration * cfg.rate);
  rec.t.reserve(size_t(K));
  for (long k = 1; k <= K; ++k) {
    const double t_mid =
        (double(k) - 0.5) * dt;  // faults switch on the sample whose interval starts at start
    Eigen::Vector3d eg = Eigen::Vector3d::Zero(), ea = Eigen::Vector3d::Zero();
    if (cfg.sensor_errors) {
      drift = pg * drift + qg * randn3();
      bias = pa * bias + qa * randn3();
      eg = drift + wg * randn3();
      ea = bias + wa * randn3();
    }
    for (const auto& f : cfg.faults) {
      if (t_mid >= f.start && t_mid < f.end)
        (f.sensor == SensorFault::Sensor::kGyro ? eg : ea)[f.axis] += f.magnitude;
    }
    const Eigen::Vector3d w_meas = C_nb * w_ie + eg, f_meas = C_nb * f_n + ea;
    // Measurements use the attitude the computer holds at the start of the step.
    const Eigen::Vector3d fp = C_bp * f_meas, wp = C_bp * w_meas;
    C_bp = earth_step * C_bp * rotation_exp(w_meas * dt);
    rec.t.push_back(double(k) * dt);
    rec.y.emplace_back(fp.x(), fp.y(), -wp.y());
    rec.phi.push_back(misalignment_from_dcm(C_bp * C_nb));
    rec.gyro_error.push_back(eg);
    rec.accel_error.push_back(ea);
  }
  return rec;
}

}  // namespace filtersynth::models
