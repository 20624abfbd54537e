#pragma once
// The command line's exit status for a solver outcome: the one mapping every command uses.

#include "filtersynth/lmi/solver.hpp"

namespace filtersynth::cli {

/// 0 solved (or solved-inaccurate); 1 a definitive "no" (infeasible, unbounded); 2 invalid
/// input; 3 the solver did not reach an answer (iteration-limit, numerical-error, not solved).
int exit_status(synthesis::SolutionStatus s);

}  // namespace filtersynth::cli
