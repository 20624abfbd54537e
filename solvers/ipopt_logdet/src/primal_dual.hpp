#pragma once
// Nesterov-Todd primal-dual iteration (internal; derivation in docs/solver.md, "Primal-dual main
// iteration" and "Primal-dual endgame"). It runs in two roles: from SDPT3's cold start with an
// infeasible slack (the back-end's main iteration), and from a certified centre of the barrier
// path (its endgame), where the primal barrier stalls near the optimum of LMIs whose solution
// makes the slack singular (Theorem 1 is one): NT scaling, W S W = Y, stays as well conditioned as
// the pair itself where the barrier Hessian sum_j tr(F_i Z F_k Z), Z = S^-1, does not.
//
//   problem   min c'x  s.t.  S_j = -F_j(x) > 0;   dual  max sum_j tr(F_j0 Y_j)  s.t.  A*(Y) = -c,
//             Y > 0
//   Newton    M dx = r_D - A*(R_c) - A*(W rP W),  M_ik = sum_j tr(F_ji W_j F_jk W_j),
//             r_D = -c - A*(Y),  rP = S + F(x) (0 once feasible)
//             dS = -A(dx) - rP,  dY = R_c - W dS W
//   predictor R_c = -Y;  corrector R_c = G H G' with H_ab = R_ab / (v_a + v_b),
//             R = 2 sigma mu I - 2 V^2 - (dY^ dS^ + dS^ dY^)_predictor  (scaled by G, G'SG =
//             G^-1 Y G^-T = V)
//
// From its first strictly feasible iterate on, S = -F(x) > 0 exactly (S is recomputed from x), so
// each iterate is a strictly feasible primal point and each Y a PSD dual point whose bound is
// certified as in LogDetBarrier::dual_gap: c'x - gap with gap = sum_j tr(Y_j S_j) + x'r + R ||r||,
// r = c + A*(Y); infeasible iterates certify nothing. M is formed entry-wise in the first
// iterations of a cold start (LogDetBarrier::scaled_hessian, while it stays accurate), then as a
// Gram matrix (LogDetBarrier::scaled_gram), Jacobi-scaled, regularised (1e-14 I) and refined; what
// the regularisation leaves in the dual equation is projected out with the Gram matrix [tr(F_i
// F_k)], so r stays at rounding level.

#include "barrier.hpp"

#include <Eigen/Dense>

#include <functional>
#include <string>
#include <vector>

namespace filtersynth::synthesis::internal {

/// Iterations past EndgameOptions::gap_target towards its sharper_target, at most.
inline constexpr int kSharpenIterations = 5;

/// Stopping rule and limits of the endgame (all in the solver's scaled units).
struct EndgameOptions {
  /// Stop once a certified gap is at most gap_target(c'x) (a relative tolerance depends on c'x).
  std::function<double(double)> gap_target = [](double) { return 0.0; };
  /// Optional: once gap_target is met, up to kSharpenIterations more iterations while the gap
  /// is above sharper_target(c'x) and above the rounding floor and still halves per iteration.
  /// The absolute part of a target can be met long before its relative part when the objective
  /// is small in solver units (the INS H2 design: 2e-8, stopped at 2.4e-5 relative where two more
  /// iterations give 1.7e-6).
  std::function<double(double)> sharper_target;
  /// Optional: the certified gap of the point the caller would return if the run stopped at x
  /// with what it has so far (its pull into the interior costs objective); once gap_target is met
  /// the finish also goes on (kSharpenIterations at most) while that gap breaks gap_target.
  std::function<double(const Eigen::VectorXd& x, const struct EndgameResult& so_far)> returned_gap;
  /// The bound is on min c'x over ||x|| <= R, R = max(min_radius, 10 ||x||): the rule of the
  /// barrier's ball, which follows the iterates (docs/solver.md, "Bounded iterates").
  double min_radius = 0.0;
  /// The ball ||x|| <= ball_radius as a constraint of the endgame (a second-order cone), with the
  /// initial dual ball_dual in R^{m+1}; 0 / empty: no ball (then the min_radius rule above).
  /// With the ball the bound is the better of the one over the ball itself (R = ball_radius) and
  /// the one of the same dual point without the ball's dual, over the min_radius rule. A ball
  /// above kBallDropRatio ||x|| is dropped once the QR finish is wanted (primal_dual.cpp).
  double ball_radius = 0.0;
  Eigen::VectorXd ball_dual;
  /// Whether the ball may be dropped (kBallDropRatio). The iterates stay inside it either way.
  /// Phase II's endgame only: phase I's ball is what keeps its point moderate.
  bool allow_ball_drop = false;
  int max_iterations = 80;    ///< Predictor-corrector iterations.
  double time_limit = 1e300;  ///< Seconds.
  int verbosity = 0;          ///< 1: one line per iteration on stderr.
  /// Asked at every accepted primal iterate; true ends the run (EndgameResult::stopped), as
  /// phase I does once its margin is clear of the boundary.
  std::function<bool(const Eigen::VectorXd&)> stop;
  /// Infeasible start (the cold start of SDPT3 and CSDP, docs/solver.md "Primal-dual main
  /// iteration"): one positive definite slack S_j per block, not tied to x0 (S != -F(x0)). The
  /// primal residual S + F(x) shrinks by (1 - step) each iteration; from the first iterate with
  /// -F(x) > 0 on every block the run continues feasible, with S = -F(x). Empty: x0 is strictly
  /// feasible and S = -F(x0).
  std::vector<Eigen::MatrixXd> initial_slack;
};

/// The certificate's ball: ||x|| <= R with R = kCertificateRadius ||x|| for the point x it
/// certifies (at least EndgameOptions::min_radius).
inline constexpr double kCertificateRadius = 10.0;
/// A bound is stale once an iterate lies beyond this fraction of its ball's radius: the ball must
/// hold, with room, every strictly feasible point the solver has met, or one of them could lie
/// below the bound.
inline constexpr double kStaleBound = 0.5;
/// The last iterates, the last one included, that compete to be the point returned
/// (LogDetRun::returned_point) and on which the main iteration's stopping rule tries the newest
/// certificates (Endgame::recent_gap): the same set, so the rule stops where a point can be
/// returned.
inline constexpr size_t kReturnCandidates = 8;

/// One dual point's bound as a function of the ball it holds over: for every x with F(x) <= 0
/// and ||x|| <= R (any R >= 0), c'x >= intercept - R slope. intercept = tr(F0 Y), written from the
/// iterate as c'x - tr(Y S) - x'r (no cancellation), slope = ||r||, r = c + A*(Y)
/// (docs/solver.md, "Dual bound"). With the barrier's ball, recorded without the ball's dual.
struct DualCertificate {
  double intercept = 0.0;
  double slope = 0.0;
  double floor = 0.0;        ///< Rounding level of intercept.
  double floor_slope = 0.0;  ///< Rounding level of slope.
  /// The bound over ||x|| <= radius.
  [[nodiscard]] double bound(double radius) const { return intercept - radius * slope; }
  /// The rounding level of bound(radius).
  [[nodiscard]] double floor_at(double radius) const { return floor + radius * floor_slope; }
};

/// The best of `certificates` as the bound (and its rounding level) that certifies a point of
/// norm `norm`: over the ball kCertificateRadius norm, at least min_radius. The ball must not
/// contradict what the solver knows: a strictly feasible point of `known` outside it with an
/// objective c'x below the bound shows that the optimum lies outside, so the ball then grows to
/// hold that point with the endgame's room (kStaleBound). {-inf, 0} without certificates.
std::pair<double, double> best_bound_for(double norm, double min_radius,
                                         const std::vector<DualCertificate>& certificates,
                                         const std::vector<Eigen::VectorXd>& known,
                                         const Eigen::VectorXd& c);

/// Outcome of the endgame; x and bound are usable whenever `certified` is true.
struct EndgameResult {
  bool certified = false;     ///< Some iterate had a PSD dual point (finite gap).
  bool converged = false;     ///< gap <= gap_target reached.
  bool stopped = false;       ///< The stop predicate fired at `x`.
  bool feasible = false;      ///< `x` is strictly feasible (always, unless infeasible start).
  Eigen::VectorXd x;          ///< Last accepted primal iterate (strictly feasible).
  double objective = 0.0;     ///< c'x at `x`.
  double bound = -1e300;      ///< Best certified lower bound over all iterates...
  double bound_radius = 0.0;  ///< ...on min c'x over ||x|| <= bound_radius.
  double floor = 0.0;         ///< Rounding level of the gap at the best bound.
  int iterations = 0;         ///< Predictor-corrector iterations taken.
  std::vector<Eigen::VectorXd> iterates;  ///< Every strictly feasible primal iterate, in order.
  /// The certificate of every dual point the run certifies with (the iterate's Y, kept positive
  /// definite by the step length, and its projection when a shifted Cholesky factorisation shows
  /// it positive semidefinite beyond rounding);
  /// with a ball, each is taken without the ball's dual (it bounds the problem without the ball).
  /// The point returned can then be certified over a ball sized by its own norm (the caller's
  /// bound_for).
  std::vector<DualCertificate> certificates;
  std::string detail;  ///< Why it stopped.
};

/// Runs predictor-corrector NT steps from the strictly feasible x0 and the PSD dual estimate Y0
/// (one matrix per block of `op`, N x 1 columns for diagonal blocks).
EndgameResult primal_dual_endgame(const LogDetBarrier& op, const Eigen::VectorXd& c,
                                  const Eigen::VectorXd& x0, std::vector<Eigen::MatrixXd> Y0,
                                  const EndgameOptions& options);

}  // namespace filtersynth::synthesis::internal
