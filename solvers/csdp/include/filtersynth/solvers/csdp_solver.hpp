#pragma once
// CSDP back-end: Borchers' infeasible-start predictor-corrector (HKM) method, called through
// its C library (Debian libsdp-dev), behind the same SdpSolver seam as the Ipopt log-det
// back-end.
//
// Mapping. CSDP solves the pair (csdpuser.pdf, section 2)
//
//   (P)  max tr(C X)  s.t.  tr(A_i X) = a_i,  X >= 0
//   (D)  min a'y      s.t.  sum_i y_i A_i - C = Z >= 0,
//
// and filtersynth's canonical form (sdp.hpp) is min c'x + c0 s.t. F_j0 + sum_i x_i F_ji <= 0.
// With y = x, a = c, C = F_0 and A_i = -F_i (blockwise), CSDP's *dual* (D) is our problem,
// Z = -F(x), and CSDP's *primal* (P) is its Lagrange dual: X is our dual matrix, and
// pobj = tr(F_0 X) + c0 the dual bound. This is the convention of SDPA files read by the csdp
// binary (sdpa.hpp: F_i = -G_i, A_i = G_i). Consequently CSDP's return code 1 ("primal
// infeasible") means our problem is unbounded (if feasible) and code 2 ("dual infeasible")
// means it is infeasible. Blocks flagged diagonal, and blocks whose data are all diagonal,
// become DIAG blocks; indices are 1-based as CSDP wants. A variable with no coefficient in
// any block is left out of CSDP (it would stop the process, exit(206)): with cost 0 it is set
// to 0; with a nonzero cost the problem is unbounded if it is feasible at all.
//
// Status (docs/solver.md, "CSDP back-end"). Every status is decided from quantities
// recomputed here from filtersynth's own data, not from CSDP's arithmetic:
//   code 0        -> kSolved when compute_margins() finds every block strictly negative
//                    definite (after the pull-back below) and the recomputed primal residual
//                    and gap are within 10x CSDP's tolerances; kSolvedInaccurate when a margin
//                    is within rounding of 0 or the recomputed residuals are looser;
//                    kNumericalError when a margin is positive beyond rounding; kInfeasible
//                    when phase I (below) shows there is no strictly feasible point.
//                    The gap must also be within 10 objtol of max(|objective|, |dual bound|)
//                    itself (plus kAbsoluteGap): CSDP's "1 +" denominator lets an objective of
//                    1e-9 stop with a gap of 1e-8, and its value then follows the units.
//   code 3        -> the same, but never better than kSolvedInaccurate.
//
// Cost normalisation. A success whose gap passes CSDP's test but not the one relative to the
// objective (|objective| < 1) is solved once more with c and c0 divided by v = max(|objective|,
// |dual bound|), which makes CSDP's test relative; x is the same point, objective, bound and X
// are multiplied back by v (CsdpSolverDetails::cost_scale = 1 / v), and the better-classified
// of the two results is returned.
//   code 2        -> kInfeasible when CSDP's Farkas matrix X, projected onto the PSD cone,
//                    gives tr(F_0 X) > 0 with tr(F_i X) small enough to exclude every
//                    x with ||x||_2 < dinftol (the radius is in the message and the details);
//                    otherwise kNumericalError.
//   code 1        -> kUnbounded when the ray d = y recomputed has c'd < 0 and
//                    lambda_max(sum d_i F_i) <= max(rounding, 10 |c'd| / pinftol) and a second
//                    CSDP solve of the same LMIs with cost 0 returns a feasible point (then
//                    x); kInfeasible if that solve proves infeasibility; else kNumericalError.
//   code 4        -> kIterationLimit; code 10 after our time limit -> kIterationLimit.
//   codes 5 to 10 -> kNumericalError (x and margins are still filled, so
//                    ProgramResult::is_feasible_point() can use a feasible last point).
//
// Interior pull-back. CSDP's last point lies on the boundary of the LMIs: within rounding of
// it, or (objective perturbation, perturbobj) just outside it by CSDP's dual residual, so the
// independent check cannot call it strictly feasible. Every block is affine in x, hence
// lambda_max F_j(x + t (x_k - x)) <= (1 - t) lambda_max F_j(x) + t lambda_max F_j(x_k): from
// an earlier CSDP iterate x_k strictly inside, the smallest t that puts every block below 4x its
// rounding level moves x inside at an objective cost t c'(x_k - x) (typically 1e-10..1e-7
// relative; interior_step and interior_iterate in the details). If no iterate is inside, phase I
// (min s s.t. F_j(x) - s I <= 0, solved by CSDP) provides the interior point, or certifies that
// no x has a margin above 1e-8 (relative to ||F_0||): kInfeasible, as the barrier back-end
// reports LMIs without a strictly feasible point.
//
// dual_bound is tr(F_0 X) + c0 with X the returned primal matrix projected onto the PSD cone.
// It bounds the optimum only up to the primal residual r_i = c_i + tr(F_i X): for every
// feasible x, c'x >= tr(F_0 X) + r'x. The residual is reported in CsdpSolverDetails
// (relative_primal_infeasibility); with code 0 it is below axtol (1e-8) relative.
//
// Parameters are passed to CSDP's sdp() directly: CSDP's easy_sdp() would read param.csdp from
// the current directory and print to stdout, so neither happens here (print_level 0 is silent).
// CSDP calls the hook user_exit() once per iteration; this back-end defines it (CSDP's
// documented replacement point) to count iterations, record the objectives and enforce
// time_limit. The hook is inert outside CsdpSolver::solve, so other users of libsdp in the same
// program see CSDP's default behaviour.

#include "filtersynth/lmi/solver.hpp"

#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// One CSDP iteration, as seen by user_exit (objectives include c0).
struct CsdpIterate {
  double primal_objective = 0.0;  ///< CSDP's pobj: tr(F_0 X) + c0 (our dual side).
  double dual_objective = 0.0;    ///< CSDP's dobj: c'y + c0 (our objective).
};

/// CSDP-specific outcome of a solve: SdpResult::details of a CsdpSolver result
/// (read with result.details_as<CsdpSolverDetails>()).
struct CsdpSolverDetails final : SolverDetails {
  /// sdp()'s return code (csdpuser.pdf, "Return Codes"); -1 when CSDP was not called.
  int return_code = -1;
  /// CSDP's pobj and dobj (constant c0 included) as CSDP computed them.
  double primal_objective = 0.0;
  double dual_objective = 0.0;
  /// (dobj - pobj) / (1 + |dobj| + |pobj|), from the recomputed objectives.
  double relative_gap = 0.0;
  /// ||c + (tr(F_i X))_i||_2 / (1 + ||c||_2): CSDP's ||A(X) - a|| / (1 + ||a||), recomputed.
  double relative_primal_infeasibility = 0.0;
  /// ||F(x) + Z||_F / (1 + ||F_0||_F): CSDP's ||A'(y) - C - Z|| / (1 + ||C||), recomputed.
  double relative_dual_infeasibility = 0.0;
  /// Smallest eigenvalue of the returned X and Z (CSDP keeps both positive definite).
  double min_eigenvalue_x = 0.0;
  double min_eigenvalue_z = 0.0;
  /// For code 2 (our problem infeasible): tr(F_0 X) of the projected Farkas matrix and the
  /// radius tr(F_0 X) / ||(tr(F_i X))_i||_2 within which no x is feasible; 0 otherwise.
  double farkas_value = 0.0;
  double farkas_radius = 0.0;
  /// CSDP's X, one dense matrix per block (diagonal blocks as diagonal matrices): the dual
  /// matrix of the solution, or the Farkas certificate for code 2.
  std::vector<Eigen::MatrixXd> X;
  /// Interior pull-back: x = x_csdp + interior_step (x_k - x_csdp) with x_k CSDP's iterate number
  /// interior_iterate (0-based); 0 and -1 when CSDP's point was kept as returned.
  double interior_step = 0.0;
  int interior_iterate = -1;
  /// That iterate x_k (or the phase-I point), strictly inside every LMI; empty if none was used.
  Eigen::VectorXd interior_point;
  /// interior_point: a strictly feasible point for warm starts (SdpResult::warm_start_point()).
  Eigen::VectorXd warm_start_point() const override { return interior_point; }
  /// Variables left out of CSDP because no block depends on them (0-based).
  std::vector<int> dropped_variables;
  /// One entry per CSDP iteration.
  std::vector<CsdpIterate> iterates;
  /// The factor applied to c and c0 for CSDP (cost normalisation, file comment); 1 when the
  /// problem went to CSDP as given. The relative_* figures are those of the scaled problem.
  double cost_scale = 1.0;
};

/// SDP back-end on top of CSDP's C library.
class CsdpSolver final : public SdpSolver {
 public:
  /// CSDP's parameters (csdpuser.pdf, "Parameters"; defaults as CSDP's own but perturbobj), plus a
  /// time limit and the print level. CSDP stops when tr(XZ) / (1 + |a'y| + |tr(CX)|) < objtol,
  /// ||A(X) - a|| / (1 + ||a||) < axtol and ||A'(y) - C - Z||_F / (1 + ||C||_F) < atytol.
  struct Options {
    double axtol = 1e-8;        ///< Relative primal feasibility tolerance (> 0).
    double atytol = 1e-8;       ///< Relative dual feasibility tolerance (> 0).
    double objtol = 1e-8;       ///< Relative duality gap tolerance (> 0).
    double pinftol = 1e8;       ///< Primal infeasibility test threshold (> 1).
    double dinftol = 1e8;       ///< Dual infeasibility test threshold (> 1).
    int max_iterations = 100;   ///< CSDP's maxiter (>= 1).
    double minstepfrac = 0.90;  ///< Smallest fraction of the step to the boundary, (0, 1).
    double maxstepfrac = 0.97;  ///< Largest fraction, [minstepfrac, 1).
    double minstepp = 1e-8;     ///< Primal step below which CSDP gives up (> 0).
    double minstepd = 1e-8;     ///< Dual step below which CSDP gives up (> 0).
    bool usexzgap = true;       ///< Gap measured as tr(XZ) (true) or dobj - pobj.
    bool tweakgap = false;      ///< Try to fix a negative gap (only with usexzgap false).
    bool affine = false;        ///< Primal-dual affine steps only (no centring).
    /// Objective perturbation factor (>= 0; 0 off). CSDP's default is 1; 0 here: the
    /// perturbation leaves CSDP's point outside the LMIs by its dual residual (on the shared
    /// set 6 of the 9 feasible problems failed the independent check before the pull-back with 1,
    /// none with 0), and the pull-back then costs up to 2e-7 of the objective instead of 1e-9.
    double perturbobj = 0.0;
    bool fastmode = false;       ///< Skip accuracy-improving work.
    double time_limit = 3600.0;  ///< Seconds for the whole solve (> 0), checked per iteration.
    int print_level = 0;         ///< CSDP's printlevel: 0 silent; >= 1 CSDP writes to stdout.
    /// Presolve's facial reduction of monotone free variables (lmi/presolve.hpp); a reduced
    /// solve that settles nothing is repeated on the whole problem.
    bool facial_reduction = true;

    /// @return true if every field is in range; otherwise false, with `error` naming the field.
    bool is_valid(std::string* error) const;
  };

  CsdpSolver() = default;
  explicit CsdpSolver(Options options) : options_(std::move(options)) {}

  std::string name() const override { return "csdp"; }
  /// Solves p with CSDP and classifies the result as in the file comment; fills every
  /// SdpResult field (iterations: CSDP iterations of every CSDP run of the solve) and a
  /// CsdpSolverDetails. Never throws for numerical trouble; invalid p or options give
  /// kInvalidInput. solve_from() ignores its hint (CSDP starts from its own initsoln()).
  SdpResult solve(const SdpProblem& p) const override;
  /// The options in use.
  const Options& options() const { return options_; }

 private:
  /// solve() without the cost normalisation.
  SdpResult solve_as_given(const SdpProblem& p) const;

  Options options_;
};

}  // namespace filtersynth::synthesis
