#pragma once
// The narrow interface between problems and solver back-ends, and the result every back-end
// returns. A result starts "not solved"; it is "solved" only when the margins recomputed
// independently of the back-end's own arithmetic (dense assembly + symmetric eigensolver) confirm
// strict feasibility.

#include "filtersynth/lmi/farkas.hpp"
#include "filtersynth/lmi/jacobi.hpp"
#include "filtersynth/lmi/program.hpp"
#include "filtersynth/lmi/sdp.hpp"

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace filtersynth::synthesis {

/// Outcome of a solve. Only kSolved and kSolvedInaccurate carry a usable x.
enum class SolutionStatus {
  kNotSolved,         ///< No solve attempted yet.
  kSolved,            ///< Strictly feasible, suboptimality within tolerance, margins verified.
  kSolvedInaccurate,  ///< Feasible and verified, but the optimality or margin test is only
                      ///< met loosely (gap above tolerance, or a margin within rounding of 0).
  kInfeasible,        ///< No strictly feasible point (certified by a phase-I dual bound, or
                      ///< the phase-I optimum is 0 to within tolerance).
  kUnbounded,         ///< The objective decreases without bound along a verified recession ray.
  kIterationLimit,    ///< Stopped by the iteration or time limit.
  kNumericalError,    ///< The inner solver failed or the independent check disagreed.
  kInvalidInput,      ///< The problem was rejected before solving (see message).
};

/// "solved", "solved-inaccurate", "infeasible", ...
std::string to_string(SolutionStatus s);

/// Largest eigenvalue of one LMI at the returned point, recomputed independently.
struct LmiMargin {
  std::string name;
  /// lambda_max of the canonical F(x) (so the margin is negative when satisfied). In the
  /// user's units: for E < 0 this is lambda_max(E) + margin; for E > 0 it is lambda_max(-E).
  double max_eigenvalue = 0.0;
  /// Rounding level of that eigenvalue: 64 * eps * ||F(x)||_F; a |margin| below it is not
  /// distinguishable from 0.
  double rounding = 0.0;
  /// Diagonal block (0-based) in which the top eigenvector has most of its mass: the binding block.
  int binding_block = 0;
  /// The same test after the diagonal congruence D F D, D = diag(|F_ii|)^{-1/2} (same inertia),
  /// with the rounding level 64 eps ||D |F| D||_F where |F| = |F0| + sum |x_i| |F_i| bounds the
  /// entries' accumulated rounding. It decides definiteness when F's rows span many decades
  /// (set by solve(Program, ...); 0 / +inf when not computed).
  double scaled_max_eigenvalue = 0.0;
  double scaled_rounding = std::numeric_limits<double>::infinity();
  /// lambda_max < -rounding, or the scaled test passes.
  [[nodiscard]] bool strictly_satisfied() const { return clear_by(1.0); }
  /// The same test with room times each rounding level (room >= 1).
  [[nodiscard]] bool clear_by(double room) const {
    return strictly_negative(max_eigenvalue, room * rounding, scaled_max_eigenvalue,
                             room * scaled_rounding);
  }
};

/// How far a back-end keeps the point it returns inside every LMI, in units of the rounding
/// level: a point only just clear of rounding can fail a re-check that evaluates the same block
/// another way (the Program-level check from the expressions; an H2 bound is tight at its optimum:
/// H2.RegionConstrainedOptimaSitOnTheNearestBoundary failed at 1). The pull into the interior
/// costs objective in proportion (about room x rounding x tr(Y)): 4 until stop 24, 2 since stop 25
/// (docs/solver.md, "Limits", stop 25: thm1_n16_1 and the held-out n16_3 end solved, n24 and n32_1
/// two iterations sooner, every test and the INS sweep's 300 points as before).
inline constexpr double kReturnedPointRoom = 2.0;

/// What only one back-end produces (its iteration log, its native status codes), kept out of
/// the generic result the way Drake keeps CsdpSolverDetails: each back-end derives its own
/// struct, and a caller that knows the back-end reads it with SdpResult::details_as<T>().
struct SolverDetails {
  virtual ~SolverDetails() = default;
  /// A strictly feasible point well inside the LMIs (user's units), if the back-end found one
  /// that a nearby problem's solve can start from (SdpSolver::solve_from); empty otherwise. A
  /// solution sits on the boundary, where a barrier path starts slower than from scratch.
  virtual Eigen::VectorXd warm_start_point() const { return {}; }
};

/// What every back-end returns.
struct SdpResult {
  SolutionStatus status = SolutionStatus::kNotSolved;
  std::string message;
  Eigen::VectorXd x;             ///< Solution (user's units), when solved.
  double objective = 0.0;        ///< c'x + c0 at x.
  double dual_bound = -1e300;    ///< Certified lower bound on the optimum (-1e300 if none).
  double suboptimality = 1e300;  ///< objective - dual_bound.
  std::vector<LmiMargin> margins;
  int iterations = 0;    ///< Inner (Newton) iterations in total.
  double seconds = 0.0;  ///< Wall time of the solve.
  /// What presolve did before the back-end saw the problem (empty: nothing).
  std::string presolve;
  /// For kInfeasible: the Farkas certificate Y (one matrix per block, user's units; N x 1 for
  /// diagonal blocks; empty if the back-end has none) and its independent check.
  std::vector<Eigen::MatrixXd> farkas;
  FarkasCheck farkas_check;
  /// Back-end specific details (may be null).
  std::shared_ptr<const SolverDetails> details;

  /// The details as the back-end's own type, or nullptr if they are of another type.
  template <class T>
  [[nodiscard]] const T* details_as() const {
    return dynamic_cast<const T*>(details.get());
  }
  /// details->warm_start_point(), or empty.
  [[nodiscard]] Eigen::VectorXd warm_start_point() const {
    return details ? details->warm_start_point() : Eigen::VectorXd();
  }

  [[nodiscard]] bool is_success() const {
    return status == SolutionStatus::kSolved || status == SolutionStatus::kSolvedInaccurate;
  }
};

/// A solver back-end for the canonical form. Implementations must fill every field of SdpResult
/// and must not report success unless verify() agrees.
class SdpSolver {
 public:
  virtual ~SdpSolver() = default;
  /// Short identifier ("ipopt-logdet").
  virtual std::string name() const = 0;
  /// Solves p. Invalid input yields status kInvalidInput with the validation message; never throws
  /// for numerical trouble.
  virtual SdpResult solve(const SdpProblem& p) const = 0;
  /// Solves p starting from a hint: a point in p's variables, typically the solution of a nearby
  /// problem (the previous alpha, lambda of a search). A back-end may use it or ignore it; the
  /// answer must not depend on it beyond the tolerances. The default ignores it.
  virtual SdpResult solve_from(const SdpProblem& p, const Eigen::VectorXd& hint) const {
    static_cast<void>(hint);
    return solve(p);
  }
};

/// Margins of every block at x, from the dense F_j(x) and a symmetric eigensolver.
std::vector<LmiMargin> compute_margins(const SdpProblem& p, const Eigen::VectorXd& x);

/// The verdict every back-end draws from compute_margins() at the point it returns.
struct MarginCheck {
  /// Some block has lambda_max above its rounding level and fails the scaled test too: the point
  /// is not feasible (numerical error, never success).
  bool violated = false;
  /// Some block is not strictly_satisfied(): its margin is within rounding of 0 (at best
  /// solved-inaccurate).
  bool near_zero = false;
  /// "block 'name': lambda_max 1.2e-03 (rounding 3.1e-14)" for the block with the largest
  /// lambda_max; empty when there are no margins.
  std::string summary;
};
/// Classifies margins as above.
MarginCheck check_margins(const std::vector<LmiMargin>& margins);

/// An interior pull-back: x moved to x + step (candidates[from] - x).
struct PullBack {
  double step = 0.0;
  int from = -1;
};
/// Interior pull-back of a point x on (or within rounding of) the boundary of the LMIs, the
/// last iterate of an interior-point method. Every block is affine in x and lambda_max convex,
/// so on the segment to a candidate x_k that is strictly inside,
///     lambda_max F_j(x + t (x_k - x)) <= (1 - t) lambda_max F_j(x) + t lambda_max F_j(x_k).
/// The smallest t that puts every block below -room times its rounding level (64 eps ||F_j||,
/// the larger of its values at x and x_k) is taken, from the candidate where it
/// costs the least objective t c'(x_k - x); a candidate far inside costs least (t is about the
/// rounding level over its margin). Returns nullopt, x unchanged, when no candidate is inside.
/// Callers verify the moved point with compute_margins(): the bound is exact in real arithmetic.
std::optional<PullBack> pull_into_interior(const SdpProblem& p,
                                           const std::vector<Eigen::VectorXd>& candidates,
                                           Eigen::VectorXd* x, double room = kReturnedPointRoom);
/// (lambda_max, rounding level 64 eps ||F_j(x)||_F) of every block j: the plain test of
/// compute_margins(), eigenvalues only.
using BlockMaxima = std::vector<std::pair<double, double>>;
BlockMaxima block_maxima(const SdpProblem& p, const Eigen::VectorXd& x);
/// The same pull-back with the candidates' block_maxima() computed once by the caller (who
/// pulls several points towards the same candidates). @throws std::invalid_argument when
/// candidate_maxima is not one entry per candidate with one pair per block of p.
std::optional<PullBack> pull_into_interior(const SdpProblem& p,
                                           const std::vector<Eigen::VectorXd>& candidates,
                                           const std::vector<BlockMaxima>& candidate_maxima,
                                           Eigen::VectorXd* x, double room = kReturnedPointRoom);
/// x0 steered off the boundary at constant objective: the least-norm d with c'd = 0 that moves
/// every eigenvalue of every block above -room times its rounding level (64 eps ||F_j||_F) to
/// -1.5 room levels, to first order:
///     V' F_j(x + d) V = V' F_j(x) V + V' A_j(d) V,   V: those eigenvectors of F_j(x),
/// one linear condition per entry of V' A_j(d) V. The nearest eigenvalues below (down to -1e6
/// room levels, 64 per block) are watched: one the step would raise above -room is held at -1.5
/// room levels by one more condition (an active set). Then re-linearised at x + d (eigenvalues
/// and rounding levels recomputed there), 4 rounds.
/// Why it is cheap where pull_into_interior is not: on a degenerate LMI the last iterate of an
/// interior-point method has the eigenvalues on the dual's range spread over decades (thm1_n24_1:
/// 1e-13, 1e-9, 3e-9, ...), and only the few at rounding level must move. A step along c's null
/// space trades them against the others at no cost in objective, while the pull towards a centre
/// raises them all and pays about 2N room levels. nullopt when the conditions depend on c (no
/// step at constant objective moves them: the point is a vertex of the optimal face), when more
/// than 12 eigenvalues of one block lie above -room, when the point would move more than
/// 1e-6 (1 + ||x0||), or when the rounds do not end clear. Callers verify the
/// point with compute_margins(), as after a pull.
std::optional<Eigen::VectorXd> steer_into_interior(const SdpProblem& p, const Eigen::VectorXd& x0,
                                                   double room = kReturnedPointRoom);
/// Whether every block of p clears room times its rounding level at x (LmiMargin::clear_by):
/// compute_margins()'s verdict without its eigenvectors, the Jacobi-scaled test computed only for
/// blocks that fail the plain one.
bool clear_by(const SdpProblem& p, const Eigen::VectorXd& x, double room);

/// A solved Program: the SdpResult with variable values and margins recomputed from the
/// program's own expressions (independent of canonicalisation).
struct ProgramResult {
  SdpResult sdp;
  VariableLayout layout;
  /// Value of a variable at the solution. @throws std::invalid_argument if not solved.
  Matrix value(const Variable& v) const;
  /// Objective in the user's sense (maximisation problems report the maximum).
  double objective = 0.0;
  [[nodiscard]] bool is_success() const { return sdp.is_success(); }
  /// True when the back-end returned a point and every LMI, re-evaluated from the expressions,
  /// is strictly satisfied beyond its rounding level, whatever the status says about optimality
  /// (a feasible point of an LMI still carries every guarantee the LMI encodes).
  [[nodiscard]] bool is_feasible_point() const;
  /// Value of a variable at a feasible point (is_feasible_point()). @throws std::invalid_argument
  /// otherwise.
  Matrix point_value(const Variable& v) const;
};

/// Canonicalises and solves a program, then re-checks every LMI by evaluating its expressions
/// at the solution; a disagreement with the back-end downgrades the status to kNumericalError.
ProgramResult solve(const Program& program, const SdpSolver& solver);
/// The same, started from `hint` (the program's scalar layout, e.g. a previous result's
/// sdp.warm_start_point()):
/// SdpSolver::solve_from. A hint of the wrong size is ignored.
ProgramResult solve(const Program& program, const SdpSolver& solver, const Eigen::VectorXd& hint);

}  // namespace filtersynth::synthesis
