#pragma once
// The best any linear estimator can do for a gyro fault of the INS simulator (issue 12 item 4,
// "fault estimate"): a time-varying Kalman filter on the simulator's own sampled linear model,
// with the true initial covariance, process and measurement noise (and their correlation: the
// east-gyro white sample is both in y3 and in that step's phi_E), and the fault as a constant
// state that enters at its known onset. docs/ins.md ("Fault estimate") has the numbers and the
// closed form; docs/experiments/fault_bound.py is an independent numpy implementation.

#include "filtersynth/models/ins_simulator.hpp"

namespace filtersynth::examples {

/// The optimal estimator's fault-estimate error over a statistics window [t_from, t_to] (s).
/// The covariance does not depend on the data, so the figures hold for every seed; the standard
/// error of a mean over N independent seeds is std_window_mean / sqrt(N).
struct FaultEstimateLimit {
  double std_from = 0.0;         ///< rad/s: STD of the optimal estimate's error at t_from
  double std_to = 0.0;           ///< rad/s: STD at t_to
  double std_window_mean = 0.0;  ///< rad/s: STD of the mean of the optimal estimates over the
                                 ///< window (one seed), the figure ins_alignment reads
};

/// The prior STD of the fault amplitude in the bound, rad/s: 100 deg/h, wide enough that the
/// bound is the Cramer-Rao bound of the amplitude given the onset (a 1 deg/h fault is estimated
/// to about 2 deg/h, so the prior moves the figures by 0.02 %).
inline constexpr double kFaultPriorStd = 100.0 * 3.14159265358979323846 / 180.0 / 3600.0;

/// The bound of `fault` (a gyro fault) in the simulator run `sim` (its noise, latitude, rate,
/// initial misalignment as a zero-mean prior of that size; sim.faults is ignored). First order
/// (second_order false): the model class of the paper's (14)-(15), so the bound of filter (21)
/// with any gain. second_order: y3 = -(C_b^p w~)_E also carries (phi x eps)_E = phi_N eps_D -
/// phi_D eps_N, linearised about the misalignment's perfect-sensor path from the simulator's
/// fixed initial misalignment (what a tilt-aware estimator could use: the fault then steps y3
/// by phi_N F at its onset).
/// @throws std::invalid_argument unless the fault is a gyro fault, the attitude is level with
///   heading 0 (body axes = NED, the model's assumption) and fault.start < t_from <= t_to <=
///   sim.duration.
FaultEstimateLimit fault_estimate_limit(const models::InsSimConfig& sim,
                                        const models::SensorFault& fault, double t_from,
                                        double t_to, bool second_order = false);

}  // namespace filtersynth::examples
