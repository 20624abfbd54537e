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
