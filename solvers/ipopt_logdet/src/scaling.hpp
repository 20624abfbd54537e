#pragma once
// Automatic scaling of an SdpProblem (internal; see docs/solver.md, "Scaling").
//
// Each block is rescaled by a diagonal congruence F_j -> D_j F_j D_j (D_j > 0 keeps the sign of
// F_j, so feasibility and the central path are unchanged: log det(-D F D) = log det(-F) + const),
// each variable by x_i = s_i x~_i, and the objective by sigma > 0. D_j and s come from Ruiz-style
// alternating equilibration, which drives the largest entry in every block row and every
// variable's coefficients towards 1. Results are mapped back to the user's units.

#include "filtersynth/lmi/sdp.hpp"

#include <vector>

namespace filtersynth::synthesis::internal {

struct Scaling {
  std::vector<Eigen::VectorXd> d;  ///< Congruence diagonal of each block.
  Eigen::VectorXd s;               ///< Variable scales: x = s .* x_scaled.
  double sigma = 1.0;              ///< Objective scale: scaled cost = sigma * s .* c.
};

/// Identity scaling (every factor 1).
Scaling identity_scaling(const SdpProblem& p);
/// Ruiz equilibration with the given number of passes.
Scaling equilibrate(const SdpProblem& p, int passes);
/// The scaled problem (c0 is kept; it is added back in the user's units).
SdpProblem apply_scaling(const SdpProblem& p, const Scaling& sc);

}  // namespace filtersynth::synthesis::internal
