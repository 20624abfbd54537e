#include "exit_status.hpp"

namespace filtersynth::cli {

int exit_status(synthesis::SolutionStatus s) {
  using synthesis::SolutionStatus;
  switch (s) {
    case SolutionStatus::kSolved:
    case SolutionStatus::kSolvedInaccurate:
      return 0;
    case SolutionStatus::kInfeasible:
    case SolutionStatus::kUnbounded:
      return 1;
    case SolutionStatus::kInvalidInput:
      return 2;
    case SolutionStatus::kNotSolved:
    case SolutionStatus::kIterationLimit:
    case SolutionStatus::kNumericalError:
      return 3;
  }
  return 3;
}

}  // namespace filtersynth::cli
