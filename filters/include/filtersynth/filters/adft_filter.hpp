#pragma once
// The anti-disturbance fault-tolerant filter (21) of the paper for a plant (14)-(15):
//   x^'  = A x^ + G g(x^) + L (y - y^) + B w^ + Bf wf^        (u_c1 = B w^ + Bf wf^)
//   y^   = C x^ + H h(x^) + D w^ + Df wf^                      (u_c2 = D w^ + Df wf^)
//   w^'  = W w^ + K1 (y - y^)
//   wf^' = K2 (y - y^)
// with [L; K1; K2] = Lbar = P2^{-1} R1 from Theorem 1. The fault enters through its own channels
// Bf, Df (plant.hpp). Discretisation: classical RK4 with y held constant over the step
// (zero-order hold of the sampled measurement), in n equal sub-steps per step, with
// n = max(1, ceil(rho dt / 1.5)) and rho the spectral radius of the linear error dynamics
// Abar - Lbar Cbar: RK4 is stable for real |lambda h| <= 2.78, and Theorem 1 gains can have
// poles far faster than the IMU rate (the INS design: about -800 1/s at 100 Hz).

#include "filtersynth/filters/estimator.hpp"
#include "filtersynth/synthesis/plant.hpp"

#include <functional>

namespace filtersynth::filters {

/// A vector function of the plant state x (the nonlinearities g, h of (14)).
using StateFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

/// The filter (21). State [x^ (nx); w^ (nw); wf^ (nf)].
class AdftFilter final : public Estimator {
 public:
  /// @param plant validated plant (its A, G, B, C, H, D, W, Bf, Df are used)
  /// @param Lbar  (nx + nw + nf) x p gain
  /// @param g, h  the nonlinearities (may be empty when G, H have no columns)
  /// @throws std::invalid_argument on a size mismatch or missing nonlinearity.
  AdftFilter(const synthesis::Plant& plant, const Eigen::MatrixXd& Lbar, StateFunction g, StateFunction h);

  std::string name() const override { return "adft"; }
  void reset(const Eigen::VectorXd& x0) override;
  void step(const Eigen::VectorXd& y, double dt) override;
  const Eigen::VectorXd& state() const override { return x_; }
  int num_states() const override { return int(x_.size()); }
  int num_outputs() const override { return int(p_.C.rows()); }
  /// The time derivative of the filter state (21) for measurement y (exposed for tests).
  Eigen::VectorXd derivative(const Eigen::VectorXd& s, const Eigen::VectorXd& y) const;
  /// RK4 sub-steps used for a step of dt seconds.
  int substeps(double dt) const;
  /// Spectral radius of Abar - Lbar Cbar (1/s).
  double spectral_radius() const { return rho_; }
  /// y^ at filter state s.
  Eigen::VectorXd predicted_output(const Eigen::VectorXd& s) const;

 private:
  synthesis::Plant p_;
  Eigen::MatrixXd L_;
  StateFunction g_, h_;
  Eigen::VectorXd x_;
  double rho_ = 0.0;
};

}  // namespace filtersynth::filters
