#pragma once
// Presolve of the canonical form, before any back-end sees it: what can be decided or removed
// exactly. Today: variables that enter no block. With cost 0 such a variable is free and fixed
// at 0 (any value is optimal); with a non-zero cost the problem is unbounded below along it, a
// certificate that needs no solver. The report says what was done, for SdpResult::presolve.

#include "filtersynth/lmi/sdp.hpp"

#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// The reduced problem and the map back to the original variables.
struct Presolved {
  SdpProblem problem;     ///< Only the kept variables (same blocks, same c0).
  std::vector<int> kept;  ///< Original index of each kept variable, ascending.
  int original_size = 0;  ///< Number of variables of the original problem.
  std::string report;     ///< What was removed, one sentence (empty: nothing).
  /// Non-empty when presolve alone proves the problem unbounded (names the variable).
  std::string unbounded;

  /// x of the original problem from x of the reduced one (removed variables are 0).
  Eigen::VectorXd to_original(const Eigen::VectorXd& reduced) const;
  /// The kept entries of an original x (a warm start); empty if x has the wrong size.
  Eigen::VectorXd to_reduced(const Eigen::VectorXd& original) const;
};

/// Presolves a validated problem (SdpProblem::validate).
Presolved presolve(const SdpProblem& p);

}  // namespace filtersynth::synthesis
