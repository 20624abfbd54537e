#pragma once
// The anti-disturbance fault-tolerant filter (21) of the paper for a plant (14)-(15):
//   x^'  = A x^ + G g(x^) + L (y - y^) + B w^ + Bf wf^        (u_c1 = B w^ + Bf wf^)
//   y^   = C x^ + H h(x^) + D w^ + Df wf^                      (u_c2 = D w^ + Df wf^)
//   w^'  = W w^ + K1 (y - y^)
//   wf^' = K2 (y - y^)
// with [L; K1; K2] = Lbar = P2^{-1} R1 from Theorem 1. The fault enters through its own channels
// Bf, Df (plant.hpp).
//
// Discretisation (docs/codegen.md, "Integration rule"): with s = [x^; w^; wf^] the filter is
//   s' = M s + Gc u,   M = Abar - Lbar Cbar,   Gc = [Lbar, Gbar, -Lbar H],   u = [y; g(x^); h(x^)].
// Over a step of dt the measurement y (sampled, zero-order hold) and the nonlinear terms g(x^_k),
// h(x^_k) are held, and the linear part is integrated exactly:
//   s_{k+1} = Phi s_k + Gamma u_k,   [Phi Gamma; 0 I] = exp([M Gc; 0 0] dt)   (Van Loan).
// This is the exponential Euler method: exact for linear plants, first order in the (small,
// Lipschitz) nonlinearity, and stable for every dt because M is Hurwitz; Theorem 1 gains have
// poles far faster than the IMU rate (the INS design: about -800 1/s at 100 Hz), which an
// explicit Runge-Kutta step would have to sub-step. The generated filters (codegen.hpp) use the
// same rule with the same Phi, Gamma.

#include "filtersynth/filters/estimator.hpp"
#include "filtersynth/theorem1/plant.hpp"

#include <functional>

namespace filtersynth::filters {

/// A vector function of the plant state x (the nonlinearities g, h of (14)).
using StateFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

/// The continuous filter (21) in the form s' = M s + Gc [y; g(x^); h(x^)].
struct AdftContinuous {
  Eigen::MatrixXd M;   ///< Abar - Lbar Cbar, (nx+nw+nf) square (1/s)
  Eigen::MatrixXd Gc;  ///< [Lbar, Gbar, -Lbar H], (nx+nw+nf) x (p + ng + nh)
};

/// The zero-order-hold discretisation of AdftContinuous for one step length.
struct AdftDiscretisation {
  double dt = 0.0;        ///< s
  Eigen::MatrixXd Phi;    ///< exp(M dt)
  Eigen::MatrixXd Gamma;  ///< (int_0^dt exp(M t) dt) Gc
};

/// M and Gc of the filter (21). @throws std::invalid_argument on a size mismatch or a non-finite
/// Lbar.
AdftContinuous adft_continuous(const synthesis::Plant& plant, const Eigen::MatrixXd& Lbar);

/// Phi and Gamma for a step of dt seconds, from the exponential of the Van Loan block matrix
/// (Eigen's scaling-and-squaring Pade approximant) after an exact power-of-two balancing of M.
/// @throws std::invalid_argument unless dt > 0.
AdftDiscretisation discretise(const AdftContinuous& c, double dt);

/// The filter (21). State [x^ (nx); w^ (nw); wf^ (nf)].
class AdftFilter final : public Estimator {
 public:
  /// @param plant validated plant (its A, G, B, C, H, D, W, Bf, Df are used)
  /// @param Lbar  (nx + nw + nf) x p gain
  /// @param g, h  the nonlinearities (may be empty when G, H have no columns)
  /// @throws std::invalid_argument on a size mismatch or missing nonlinearity.
  AdftFilter(const synthesis::Plant& plant, const Eigen::MatrixXd& Lbar, StateFunction g,
             StateFunction h);

  std::string name() const override { return "adft"; }
  void reset(const Eigen::VectorXd& x0) override;
  /// One exponential-Euler step (see the file comment); Phi and Gamma are recomputed only when dt
  /// changes. @throws std::invalid_argument unless dt > 0 and y has num_outputs() entries.
  void step(const Eigen::VectorXd& y, double dt) override;
  const Eigen::VectorXd& state() const override { return x_; }
  int num_states() const override { return int(x_.size()); }
  int num_outputs() const override { return int(p_.C.rows()); }
  /// The time derivative of the filter state (21) for measurement y (exposed for tests).
  Eigen::VectorXd derivative(const Eigen::VectorXd& s, const Eigen::VectorXd& y) const;
  /// y^ at filter state s.
  Eigen::VectorXd predicted_output(const Eigen::VectorXd& s) const;
  /// M and Gc of the continuous filter.
  const AdftContinuous& continuous() const { return cont_; }
  /// The discretisation used by the last step (dt = 0 before the first step).
  const AdftDiscretisation& discretisation() const { return disc_; }

 private:
  /// u = [y; g(x^); h(x^)] at filter state s.
  Eigen::VectorXd inputs(const Eigen::VectorXd& s, const Eigen::VectorXd& y) const;

  synthesis::Plant p_;
  StateFunction g_, h_;
  AdftContinuous cont_;
  AdftDiscretisation disc_;
  Eigen::VectorXd x_;
};

}  // namespace filtersynth::filters
