#pragma once
// Solving sweep points: each point is one `filtersynth synth` child process (Ipopt with MUMPS is
// not thread-safe, processes are; a crash costs one point, not the sweep), started with
// posix_spawn so that it is also safe inside an MPI rank. A finished child becomes a row: the
// numbers sweep.csv shows, read from its result JSON, or the reason it gave none. The local run
// and the MPI workers use this same path, so their rows are identical.

#include <nlohmann/json.hpp>

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace filtersynth::cli {

/// One point to solve: the child's arguments and where it writes its result.
struct PointTask {
  size_t index = 0;
  std::vector<std::string> args;  ///< After the executable (synth_arguments).
  std::string json_path;          ///< The result JSON; its log is json_path + ".log".
};

/// The task as a JSON message (for MPI) and back. @throws std::invalid_argument on a bad message.
nlohmann::json task_to_json(const PointTask& t);
PointTask task_from_json(const nlohmann::json& j);

/// The executable the children run: $FILTERSYNTH_SWEEP_CHILD when set (a wrapper, for tests and
/// for measuring the scheduler with cheap fake points), else this filtersynth (/proc/self/exe).
/// @throws std::runtime_error when neither can be found.
std::string child_executable();

/// The row of a finished point: index, exit_code, status, usable, gamma, objective,
/// certificates_passed, hinf_squared, gain_norm, slowest_pole, seconds (the solver's),
/// wall_seconds (the child's) and reason. A point without a result JSON gets status
/// "invalid-input" (exit status 2) or "no-result", and the reason from the last line of its log,
/// its exit status or the signal that killed it. Numbers that are absent are null.
nlohmann::json point_row(const PointTask& task, int wait_status, double wall_seconds);

/// Runs point children, as many at once as the caller starts, and hands back their rows.
class ChildPool {
 public:
  /// Children run `exe` (see child_executable). With `jobs` > 1 children at once, each runs its
  /// BLAS and OpenMP on one thread (OPENBLAS_NUM_THREADS, OMP_NUM_THREADS = 1 unless the caller's
  /// environment sets them): the jobs already fill the cores, and spinning threads of concurrent
  /// children on 2 cores made the INS sweep about 2x slower.
  ChildPool(std::string exe, int jobs);
  /// Starts the point's child after removing a stale result and log of the point. A child that
  /// cannot be started gives a "no-result" row at the next wait_one().
  void start(const PointTask& task);
  /// Children started and not yet collected.
  size_t running() const { return running_.size() + failed_.size(); }
  /// Waits for one child to end and returns its row (point_row), or null when a signal
  /// interrupted the wait. Precondition: running() > 0.
  /// @throws std::runtime_error when waiting fails.
  nlohmann::json wait_one();
  /// Sends `signal` to every running child (for an orderly stop).
  void signal_all(int signal) const;

 private:
  struct Running {
    PointTask task;
    std::chrono::steady_clock::time_point started;
  };
  std::string exe_;
  std::vector<std::string> env_;  // the children's environment
  std::map<pid_t, Running> running_;
  std::vector<nlohmann::json> failed_;  // rows of children that could not be started
};

}  // namespace filtersynth::cli
