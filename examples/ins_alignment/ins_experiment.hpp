#pragma once
// The INS alignment experiment of Section 4: scenarios (Table 1), the two filters on the same
// simulated data, and the error statistics of Tables 2-5. Shared by the ins_alignment executable
// and the tests (tests/ins_experiment_test.cpp).

#include "filtersynth/filters/adft_filter.hpp"
#include "filtersynth/filters/ukf.hpp"
#include "filtersynth/models/ins_error_model.hpp"
#include "filtersynth/models/ins_simulator.hpp"
#include "filtersynth/theorem1/design.hpp"

#include <array>
#include <string>
#include <vector>

namespace filtersynth::examples {

/// One of the five scenarios: "gyro_z", "accel_x", "accel_y", "accel_z", "fault_free".
struct Scenario {
  std::string name;
  std::vector<models::SensorFault> faults;
};

/// Table 1's faults (150-300 s): gyro z 1 deg/h; accelerometer x 3 mg, y 10 mg, z 5 mg; no fault.
std::vector<Scenario> paper_scenarios(double gravity);

/// Theorem 1 options for the paper's problem as ins_alignment synthesises it: Section 4's alpha,
/// lambdas and H-infinity preset; objective min X(0)'P1 X(0) (28) (min gamma pushes every point
/// to the boundary of (29), notes section 4); units rad, 0.05 deg/h, 50 ug, 1 deg/h (fault) and
/// outputs 50 ug, 50 ug, 0.05 deg/h; settling measured on the three angles.
synthesis::DesignOptions paper_design_options();

/// The gain printed in Section 4 (9 x 3; rows [L; K1; K2]).
Eigen::MatrixXd paper_gain();

/// The UKF of Section 4 on the 8-state model [phi; eps (3); nabla (2)] (notes, section 5).
filters::UkfModel paper_ukf_model(const models::InsModelConfig& cfg);

/// The sensor-noise figures the simulator really injects, with its defaults resolved (the
/// simulator reads 0 as "the default" and a negative white sigma as "none"). Units: rad/s for the
/// gyros, m/s^2 for the accelerometers, s for the correlation times; white sigmas per sample.
struct SimulatorNoise {
  double gyro_markov = 0, gyro_tau = 0, accel_markov = 0, accel_tau = 0;
  double gyro_white = 0, accel_white = 0, dt = 0;
};

/// The noise of `sim` as simulate_ins resolves it (gravity: sim.gravity or WGS-84 normal gravity).
SimulatorNoise simulator_noise(const models::InsSimConfig& sim);

/// The UKF on the same 8-state model tuned to the simulator (issue 12 item 5), beside the
/// paper-tuned one so that the comparison does not rest on a weak baseline:
/// - P0 = diag(initial misalignment^2 (the simulator's phi0; the filter starts at 0), gyro Markov
///   sigma^2 (3), accelerometer Markov sigma^2 (2)): the stationary variances b(0) is drawn from;
/// - Q (a density): 2 sigma^2 / tau on every Gauss-Markov state (their driving noise, so that the
///   stationary variance Q tau / 2 equals sigma^2), and the gyro white noise sigma_w^2 dt on the
///   angles (one sample of rate noise moves the angle by sigma_w dt);
/// - R: the white noise per sample (accelerometer, accelerometer, gyro), as the simulator adds it.
/// The model has no fault state: faults stay unmodelled, as for the paper-tuned UKF.
filters::UkfModel tuned_ukf_model(const models::InsModelConfig& cfg,
                                  const models::InsSimConfig& sim);

/// What a level-accelerometer fault forces on the tilt channel it feeds (issue 12 item 4): at a
/// stationary base a bias b on the north (east) accelerometer cannot be told from a tilt b/g of
/// phi_E (phi_N) (f_N = g phi_E + b, f_E = -g phi_N + b), so an estimator that follows the
/// measured tilt has the error -b/g (resp. +b/g) while the fault is on, and no estimator driven
/// by these measurements does better without knowing the fault in advance. Over the statistics
/// window (t_from, duration] that error has STD (b/g) sqrt(p (1 - p)) and RMS (b/g) sqrt(p), with
/// p the fraction of the window in which the fault is on. axis: 0 = level x (phi_N), 1 = level y
/// (phi_E); -1 (and zeros) when the scenario has no level-accelerometer fault.
struct LevelFaultLimit {
  int axis = -1;
  double std = 0.0, rms = 0.0;  ///< rad
};

/// The static limit of `sc` (see LevelFaultLimit); gravity in m/s^2, times in s.
LevelFaultLimit level_fault_limit(const Scenario& sc, double gravity, double t_from,
                                  double duration);

/// Estimation-error statistics of the three angles over t > t_from (rad): [level x, level y,
/// azimuth] = [phi_N, phi_E, phi_D].
struct ErrorStats {
  std::array<double, 3> std{}, mean{}, rms{};
};

/// Error curves of one filter on one run, decimated.
struct Curve {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> error;
};

/// Runs `filter` (ADFT or UKF; angle estimate = first three states) on the record.
/// @param t_from statistics window start (30 s in the paper); curve_every decimation of the curve.
ErrorStats run_filter(filters::Estimator& filter, const models::InsRecord& rec, double t_from,
                      int curve_every, Curve* curve);

}  // namespace filtersynth::examples

namespace filtersynth::examples {

/// A stand-in gain for the filter (21) when no Theorem 1 design is available: the steady-state
/// Kalman gain of the linear augmented model (23) sampled at dt (Phi = expm(Abar dt), process
/// noise angle_density ((rad/s)^2 s) on the angles, fault_density on the fault states and none on
/// the Gauss-Markov sensor errors (see the .cpp), measurement covariance R per sample), then
/// Lbar = K / dt (the continuous gain whose exponential-Euler step matches K to O(dt)). The
/// filtering DARE is solved by SLICOT SB02OD on the states that carry covariance (the others stay
/// exactly known: their rows of K are exactly 0); *iterations (if given) is set to 0, SB02OD
/// being a direct (Schur) method. It is a classical design, not Theorem 1: ins_alignment labels
/// it as such. @throws synthesis::slicot::SlicotError if SB02OD finds no stabilising solution.
Eigen::MatrixXd kalman_standin_gain(const synthesis::Plant& plant, double dt, double angle_density,
                                    double fault_density, int* iterations);

/// The same gain by the project's own code: the Kalman filter's Riccati recursion from
/// P0 = 1e-6 I (zero on the sensor errors), iterated until K changes by less than 1e-10
/// (relative) over 1000 steps; *iterations receives the steps taken. Kept as the independent
/// cross-check of kalman_standin_gain (tests/ins_test.cpp).
Eigen::MatrixXd kalman_standin_gain_iterated(const synthesis::Plant& plant, double dt,
                                             double angle_density, double fault_density,
                                             int* iterations);

}  // namespace filtersynth::examples

namespace filtersynth::examples {
/// Angle process-noise density of the stand-in design, (rad/s)^2 s: (1 deg/h)^2, ten times the
/// UKF's angle noise in amplitude, chosen so that the angle error settles within the 150 s
/// before the faults (measured by ins_alignment's settling report).
inline constexpr double kStandinAngleDensity =
    (1.0 * models::kDegPerHour) * (1.0 * models::kDegPerHour);
}  // namespace filtersynth::examples
