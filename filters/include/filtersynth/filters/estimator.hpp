#pragma once
// The common interface of the runtime estimators (ADFT filter, UKF), run at the IMU rate.

#include <Eigen/Dense>

#include <string>

namespace filtersynth::filters {

/// An estimator driven by measurements y at a fixed step. Implementations document their
/// discretisation; step() never throws on numerical trouble, it reports it through healthy().
class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Short identifier ("adft", "ukf").
  virtual std::string name() const = 0;
  /// Resets the state estimate to x0 (size num_states()).
  virtual void reset(const Eigen::VectorXd& x0) = 0;
  /// Advances by dt seconds (> 0) using the measurement y (size num_outputs()).
  virtual void step(const Eigen::VectorXd& y, double dt) = 0;
  /// Current estimate (size num_states()).
  virtual const Eigen::VectorXd& state() const = 0;
  virtual int num_states() const = 0;
  virtual int num_outputs() const = 0;
  /// False after a numerical failure the estimator could not recover from.
  virtual bool healthy() const { return true; }
};

}  // namespace filtersynth::filters
