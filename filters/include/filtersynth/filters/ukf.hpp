#pragma once
// Unscented Kalman filter for a continuous-time model x' = f(x) + process noise, sampled
// y = h(x) + v. Discretisation: each sigma point is propagated by one RK4 step of f over dt;
// the process noise covariance Q is a spectral density (units of x^2 per second), so the
// discrete covariance is Q dt; R is the per-sample measurement covariance.
// Sigma points: the scaled unscented transform (Julier 2002) with parameters alpha, beta, kappa.
// A Cholesky failure of P is handled: P is symmetrised and a diagonal jitter (1e-12 relative)
// added; if that fails too, the update is skipped and healthy() turns false.

#include "filtersynth/filters/estimator.hpp"

#include <functional>

namespace filtersynth::filters {

/// The model a UKF runs on.
struct UkfModel {
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> f;  ///< x' = f(x)
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> h;  ///< y = h(x)
  Eigen::MatrixXd Q;                            ///< Process noise spectral density, n x n.
  Eigen::MatrixXd R;                            ///< Measurement noise covariance, p x p.
  Eigen::MatrixXd P0;                           ///< Initial covariance, n x n.
  double alpha = 1.0, beta = 2.0, kappa = 0.0;  ///< Scaled sigma-point parameters.
};

class Ukf final : public Estimator {
 public:
  /// @throws std::invalid_argument on inconsistent sizes, a missing function or a P0/R that is
  /// not symmetric positive definite.
  explicit Ukf(UkfModel model);
  std::string name() const override { return "ukf"; }
  void reset(const Eigen::VectorXd& x0) override;
  void step(const Eigen::VectorXd& y, double dt) override;
  const Eigen::VectorXd& state() const override { return x_; }
  int num_states() const override { return int(x_.size()); }
  int num_outputs() const override { return int(m_.R.rows()); }
  bool healthy() const override { return healthy_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  /// Number of steps in which P needed the jitter.
  int cholesky_repairs() const { return repairs_; }

 private:
  bool sqrt_cov(const Eigen::MatrixXd& P, Eigen::MatrixXd* S);
  UkfModel m_;
  Eigen::VectorXd x_, wm_, wc_;
  Eigen::MatrixXd P_;
  double lambda_ = 0.0;
  bool healthy_ = true;
  int repairs_ = 0;
};

}  // namespace filtersynth::filters
