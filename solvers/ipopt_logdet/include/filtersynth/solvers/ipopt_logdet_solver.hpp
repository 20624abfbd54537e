#pragma once
// Interior-point SDP back-end: a primal log-det barrier method whose centering problems are
// solved by Ipopt with exact gradients and Hessians. See docs/solver.md for the derivation.
//
//   Phase I  : minimise s subject to F_j(x) - s I < 0, from x = 0, s = lambda_max + 1; stops as
//              soon as a centred point has s < 0, or certifies infeasibility by a dual bound > 0.
//   Phase II : for t = t0, mu t0, mu^2 t0, ... minimise t c'x - sum_j log det(-F_j(x)) (Ipopt),
//              then certify a dual point Y_j = (Z_j + Z_j dF_j Z_j)/t from the Newton step, which
//              bounds the suboptimality by c'x - sum_j tr(Y_j F_j0).
//
// Blocks are factorised densely with Eigen below `sparse_threshold` rows (or when the union
// sparsity pattern is denser than `sparse_density`), and by CHOLMOD otherwise, with one symbolic
// analysis per solve reused by every evaluation.

#include "filtersynth/lmi/solver.hpp"

#include <vector>

namespace filtersynth::synthesis {

/// One centering step of the barrier method (IpoptLogDetDetails::history).
struct IterationRecord {
  int phase = 2;             ///< 1: feasibility, 2: optimisation.
  double t = 0.0;            ///< Barrier weight on the objective; 0 marks a run of the primal-dual
                             ///< endgame (inner_iterations = its iterations, see docs/solver.md).
  double objective = 0.0;    ///< c'x + c0 (phase 2) or the max-eigenvalue bound s (phase 1).
  double gap_bound = 0.0;    ///< Objective minus the certified dual bound (inf if uncertified).
  int inner_iterations = 0;  ///< Ipopt iterations of this centering.
};

/// What the log-det back-end adds to SdpResult (SdpResult::details_as<IpoptLogDetDetails>()).
struct IpoptLogDetDetails final : SolverDetails {
  /// Every centering and every endgame run, in order.
  std::vector<IterationRecord> history;
  /// Where the phase-II central path started (user's units; empty if phase I found nothing).
  Eigen::VectorXd interior;
  Eigen::VectorXd warm_start_point() const override { return interior; }
};

/// Log-det barrier SDP solver on top of Ipopt.
class IpoptLogDetSolver final : public SdpSolver {
 public:
  /// Options; every field has a default. Stopping rule: objective - dual_bound <=
  /// abs_gap_tol / sigma + rel_gap_tol |objective|, sigma the objective scale of the scaled
  /// problem (the largest |c_i s_i| made 1; sigma = 1 without scaling). An absolute target in the
  /// user's units would follow the units: with an objective of 1e-9 (an H2 bound in rad^2) a gap
  /// of 1e-12 is 1e-3 relative.
  struct Options {
    double rel_gap_tol = 1e-8;       ///< Relative suboptimality target.
    double abs_gap_tol = 1e-12;      ///< Absolute suboptimality target (scaled problem's units).
    double mu = 20.0;                ///< Growth factor of t between centering steps (> 1).
    int max_centering_steps = 200;   ///< Outer iterations, both phases together.
    int max_inner_iterations = 100;  ///< Ipopt iterations per centering.
    double time_limit = 3600.0;      ///< Seconds for the whole solve.
    bool scale = true;               ///< Automatic variable and congruence scaling.
    int scaling_passes = 10;         ///< Ruiz equilibration passes.
    int sparse_threshold = 200;      ///< Blocks with at least this many rows may use CHOLMOD...
    double sparse_density = 0.05;    ///< ...when their union pattern has at most this density.
    /// Smallest radius R of the ball ||x_scaled|| <= R added to both phases so that every
    /// centering has a minimiser. The ball follows the iterates (R about 10 ||x||), growing when a
    /// centre presses against it; the dual bound is valid because the ball is inactive at the
    /// centres it certifies. A solution pressed against max_variable_bound is tested for a
    /// recession ray (unbounded) or reported solved-inaccurate.
    double variable_bound = 10.0;
    /// Largest radius the ball may grow to.
    double max_variable_bound = 1e15;
    /// Initial ball radius in phase I (whose centres press against it; it grows tenfold when no
    /// feasible point fits).
    double phase1_bound = 1e6;
    /// Hand over from the barrier path to Nesterov-Todd primal-dual steps at the first certified
    /// centre of phase II (docs/solver.md, "Primal-dual endgame"); if they stop short of the
    /// tolerance, path following resumes from their last point. false: barrier path only.
    bool primal_dual_endgame = true;
    int max_endgame_iterations = 80;  ///< Predictor-corrector iterations of the endgame.
    /// Start with the infeasible-start primal-dual iteration from a cold start (as CSDP and
    /// SDPT3 do; docs/solver.md, "Primal-dual main iteration"); if it does not reach the gap
    /// target at a strictly feasible point, the barrier path (phase I, phase II) solves from
    /// scratch. Needs primal_dual_endgame. false: the barrier path from the start.
    bool primal_dual_start = true;
    /// Presolve's facial reduction of monotone free variables (lmi/presolve.hpp). A solve of the
    /// reduced problem that settles nothing (settles_problem) is repeated on the whole problem.
    bool facial_reduction = true;
    int verbosity = 0;  ///< 0 silent, 1 one line per centering, 2 plus Ipopt output.

    /// @return true if every field is in range; otherwise false, with `error` naming the field.
    bool is_valid(std::string* error) const;
  };

  IpoptLogDetSolver() = default;
  explicit IpoptLogDetSolver(Options options) : options_(std::move(options)) {}

  std::string name() const override { return "ipopt-logdet"; }
  SdpResult solve(const SdpProblem& p) const override;
  /// Warm start: when the hint is strictly feasible phase I is skipped and phase II starts there;
  /// otherwise phase I starts from the hint instead of 0.
  SdpResult solve_from(const SdpProblem& p, const Eigen::VectorXd& hint) const override;
  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace filtersynth::synthesis
