#pragma once
// The NLopt outer search over the tuning scalars of Theorem 1: alpha (log scale) and lambda1,
// lambda2 (log scale), minimising the design objective (gamma, X(0)'P1 X(0), or the weighted sum)
// over a box. Each evaluation is a full synthesize() call; infeasible or failed points get a
// penalty above every usable value seen, so derivative-free methods move away from them.

#include "filtersynth/theorem1/design.hpp"

#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// Search settings.
struct SearchOptions {
  /// NLopt algorithm: "neldermead" (LN_NELDERMEAD, default: robust to the penalty steps),
  /// "sbplx", "bobyqa", "cobyla" (local, derivative-free); "direct" (GN_DIRECT_L) or "crs"
  /// (GN_CRS2_LM) for a global search of the box.
  std::string algorithm = "neldermead";
  double alpha_min = 1e-2, alpha_max = 1e2;    ///< Box for alpha (> 0).
  double lambda_min = 1e-4, lambda_max = 1e1;  ///< Box for lambda1, lambda2 (> 0).
  bool search_alpha = true;
  bool search_lambdas = true;
  bool equal_lambdas = true;  ///< One lambda for both (the paper uses lambda1 = lambda2).
  int max_evaluations = 60;
  double xtol_log10 = 1e-3;  ///< Stop when the step in log10 units is below this.
  /// Start each solve from the last usable design's interior point (SdpSolver::solve_from): phase I
  /// is skipped when that point is still strictly feasible for the new alpha, lambdas. Off by
  /// default: on the INS problem, whose solves stop at a feasible point short of the optimum, the
  /// stopping point depends on the start; warm starts made 4 of 11 solves unusable and both points
  /// the two runs shared worse, for 9 % less time (docs/theorem1.md, "Warm starts").
  bool warm_start = false;
  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// One synthesize() call made by the search (its evaluation log).
struct SearchEvaluation {
  double alpha = 0.0, lambda1 = 0.0, lambda2 = 0.0;
  std::string status;
  bool usable = false;
  double objective = 0.0;  ///< The design objective (meaningful when usable).
  double seconds = 0.0;
  int iterations = 0;  ///< Centering steps of the solve.
  bool warm_started = false;
};

/// The best design found and how it was found.
struct SearchResult {
  bool found = false;  ///< At least one usable design.
  Design best;
  double alpha = 0.0, lambda1 = 0.0, lambda2 = 0.0;
  std::vector<SearchEvaluation> log;
  std::string algorithm, stop_reason;
};

/// Runs the search from base.alpha, base.lambda1, base.lambda2 (clamped into the box). The
/// evaluations never recondition P1; with base.condition_p1 the best design is passed through
/// condition_p1 once at the end (its log entry keeps the unconditioned figures).
/// @throws std::invalid_argument on invalid options.
SearchResult search_design(const AugmentedSystem& sys, const DesignOptions& base,
                           const SearchOptions& options, const SdpSolver& solver);

}  // namespace filtersynth::synthesis
