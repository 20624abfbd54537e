#pragma once
// Runs the independent reference SDP solvers (Debian's CSDP, SDPA and DSDP binaries) on an SDPA
// file and reads their answer, converted to filtersynth's objective c'x.

#include <optional>
#include <string>

namespace filtersynth::testing {

struct ReferenceAnswer {
  std::string solver;
  enum class Status { kOptimal, kInfeasible, kUnbounded, kFailed } status = Status::kFailed;
  double objective = 0.0;  ///< c'x at the optimum (filtersynth's sign convention).
  double seconds = 0.0;
  std::string raw;  ///< The solver's output, for failure messages.
};

/// Output and exit status of a shell command.
struct CommandOutput {
  int exit_code = -1;
  std::string output;
};
CommandOutput run_command(const std::string& command);

ReferenceAnswer run_csdp(const std::string& sdpa_file);
ReferenceAnswer run_sdpa(const std::string& sdpa_file);
ReferenceAnswer run_dsdp(const std::string& sdpa_file);

}  // namespace filtersynth::testing
