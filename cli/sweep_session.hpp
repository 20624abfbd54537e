#pragma once
// A sweep on its scheduling process (the only process with --jobs, rank 0 under --mpi): the
// plan built from the command line or loaded from the journal for --resume, checked before
// anything is written; the journal that records each finished point; and, at the end,
// sweep.csv, sweep.json and the plot from every finished point. Points come back from
// sweep_point_runner children, run here (run_local_sweep) or on MPI workers (sweep_mpi.hpp).

#include "sweep_journal.hpp"
#include "sweep_plan.hpp"
#include "sweep_point_runner.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace filtersynth::cli {

/// What the command line asks for.
struct SweepRequest {
  std::string
      input;  ///< A problem file or a sweep file (sweep_family.hpp); empty: from the journal.
  std::vector<SweepSetting> settings;
  std::vector<double> alphas, lambdas;
  double time_limit = 300;
  std::vector<std::string> synth_options;  ///< Passed to every synth child.
  /// With resume: the problem or a grid option was given, so the plan is built from the command
  /// line too and must equal the journal's.
  bool plan_given = true;
  std::string dir;              ///< --out, or the directory given to --resume.
  bool resume = false;          ///< Continue the sweep whose journal is in dir.
  size_t max_points = 1000000;  ///< Refuse larger plans (--max-points).
};

/// A prepared sweep: the plan, the open journal, the points still to solve.
class SweepSession {
 public:
  /// Builds the plan (or loads it from DIR's journal when resuming) and checks every plant and
  /// setting; only then creates DIR, DIR/runs, the plant files and the journal.
  /// @throws std::invalid_argument on invalid input (nothing written), std::runtime_error when
  /// DIR cannot be written or another sweep holds it.
  static SweepSession prepare(const SweepRequest& request);

  const SweepPlan& plan() const { return plan_; }
  const std::string& dir() const { return dir_; }
  /// Points not in the journal when the session started, in index order.
  const std::vector<size_t>& todo() const { return todo_; }
  /// The child task of a point.
  PointTask task(size_t index) const;
  /// Appends finished points' rows to the journal (one fsync) and advances the progress bar.
  void record(const std::vector<nlohmann::json>& rows);
  /// Points finished so far (journal and this run).
  size_t finished() const { return journal_.rows().size(); }
  /// Writes sweep.csv, sweep.json and the plot from the finished points and prints a summary
  /// (`stopped`: the run was interrupted, so it says how to resume). Returns the exit status:
  /// 0 when every point finished (failed points included: they are results), else 130.
  int finish(bool stopped);

 private:
  SweepSession(SweepPlan plan, std::string dir, SweepJournal journal);
  SweepPlan plan_;
  std::string dir_;
  SweepJournal journal_;
  std::vector<size_t> todo_;
  size_t resumed_ = 0;  // points already in the journal at the start
  std::chrono::steady_clock::time_point started_;
};

/// Runs the session's points as `jobs` local children at a time. SIGINT or SIGTERM stops it
/// cleanly: no new points, running children are sent SIGTERM and not recorded, the outputs are
/// written from what finished. Returns SweepSession::finish's status.
int run_local_sweep(SweepSession& session, int jobs);

}  // namespace filtersynth::cli
