#include "sweep_session.hpp"

#include "sweep_family.hpp"
#include "sweep_output.hpp"

#include <signal.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace filtersynth::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

volatile std::sig_atomic_t g_stop = 0;

void on_stop_signal(int) {
  g_stop = 1;
}

// Redrawn when the bar grows, at the end, and at most every 0.2 s otherwise: a fast sweep would
// spend more on its progress bar (forwarded by mpirun under MPI) than on scheduling.
void progress(size_t done, size_t total) {
  static std::chrono::steady_clock::time_point last;
  static int last_fill = -1;
  const int width = 40;
  const int fill = total ? int(width * done / total) : width;
  const auto now = std::chrono::steady_clock::now();
  if (fill == last_fill && done != total && now - last < std::chrono::milliseconds(200)) return;
  last = now, last_fill = fill;
  std::fprintf(stderr, "\rsweep [%s%s] %zu/%zu", std::string(size_t(fill), '#').c_str(),
               std::string(size_t(width - fill), '.').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

SweepPlan build_plan(const SweepRequest& r, const std::string& dir,
                     std::vector<std::string>* texts) {
  SweepPlan plan;
  plan.settings = r.settings;
  plan.alphas = r.alphas;
  plan.lambdas = r.lambdas;
  plan.time_limit = r.time_limit;
  plan.synth_options = r.synth_options;
  const std::vector<PlantSpec> specs = is_sweep_file(r.input)
                                           ? read_sweep_file(r.input)
                                           : std::vector<PlantSpec>{plain_plant(r.input)};
  // Count before reading thousands of plants for a plan that is refused anyway.
  const double points = double(specs.size()) * double(r.settings.size()) * double(r.alphas.size()) *
                        double(r.lambdas.size());
  if (points > double(r.max_points))
    throw std::invalid_argument("sweep: " + std::to_string(size_t(points)) +
                                " points exceed the limit of " + std::to_string(r.max_points) +
                                " (raise it with --max-points)");
  plan.plants = check_plants(specs, r.settings, dir, texts);
  return plan;
}

// Stops on SIGINT/SIGTERM while alive (no SA_RESTART, so waitpid returns with EINTR).
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa = {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

}  // namespace

SweepSession::SweepSession(SweepPlan plan, std::string dir, SweepJournal journal)
    : plan_(std::move(plan)), dir_(std::move(dir)), journal_(std::move(journal)) {
  const size_t n = point_count(plan_);
  for (size_t k = 0; k < n; ++k)
    if (!journal_.rows().count(k)) todo_.push_back(k);
  resumed_ = n - todo_.size();
  started_ = std::chrono::steady_clock::now();
}

SweepSession SweepSession::prepare(const SweepRequest& r) {
  const std::string dir = fs::absolute(r.dir).lexically_normal().string();
  (void)gnuplot_quote(dir);  // a line break in DIR is refused before anything runs
  std::vector<std::string> texts;
  if (r.resume) {
    SweepJournal journal = SweepJournal::open(dir);
    const std::string where = SweepJournal::path_in(dir);
    SweepPlan stored = plan_from_json(journal.plan(), where);
    if (r.plan_given) {
      const std::string diff = plan_difference(build_plan(r, dir, &texts), stored);
      if (!diff.empty())
        throw std::invalid_argument(where + ": belongs to another sweep: its " + diff +
                                    " differs from the command line's (resume with `--resume " +
                                    dir + "` alone)");
    }
    verify_plants(stored);
    journal.check_indices(point_count(stored));
    if (journal.torn_bytes())
      std::fprintf(stderr, "sweep: %s: cut a torn last line (%zu bytes) left by the kill\n",
                   where.c_str(), journal.torn_bytes());
    fs::create_directories(fs::path(dir) / "runs");
    return SweepSession(std::move(stored), dir, std::move(journal));
  }
  SweepPlan plan = build_plan(r, dir, &texts);
  if (fs::exists(SweepJournal::path_in(dir)))
    throw std::invalid_argument(
        SweepJournal::path_in(dir) + ": a sweep journal exists already; continue it with " +
        "`filtersynth sweep --resume " + dir + "`, or remove it to start again");
  fs::create_directories(fs::path(dir) / "runs");
  write_plant_files(plan.plants, texts);
  SweepJournal journal = SweepJournal::create(dir, plan_to_json(plan));
  return SweepSession(std::move(plan), dir, std::move(journal));
}

PointTask SweepSession::task(size_t index) const {
  const std::string json_path = point_result_path(dir_, index);
  return {index, synth_arguments(plan_, point_at(plan_, index), json_path), json_path};
}

void SweepSession::record(const std::vector<json>& rows) {
  journal_.append(rows);
  progress(finished(), point_count(plan_));
}

int SweepSession::finish(bool stopped) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const size_t total = point_count(plan_), done = finished(), now = done - resumed_;
  if (stopped) std::fprintf(stderr, "\n");
  write_sweep_outputs(plan_, dir_, journal_.rows());
  size_t usable = 0, failed = 0;
  for (const auto& [k, row] : journal_.rows()) {
    usable += row.value("usable", false);
    const std::string status = row.value("status", std::string());
    failed += status == "no-result" || status == "invalid-input";
  }
  std::printf(
      "sweep: %zu of %zu points finished, %zu usable, %zu without a result; %zu solved in this run "
      "in %.2f s (%.3g points/s); "
      "results in %s (sweep.csv, sweep.json, gamma_vs_alpha.png)\n",
      done, total, usable, failed, now, seconds, seconds > 0 ? double(now) / seconds : 0.0,
      dir_.c_str());
  if (done < total)
    std::printf("sweep: %zu points left; continue with: filtersynth sweep --resume %s\n",
                total - done, dir_.c_str());
  return stopped || done < total ? 130 : 0;
}

int run_local_sweep(SweepSession& session, int jobs) {
  const StopSignals stop_signals;
  ChildPool pool(child_executable(), jobs);
  const std::vector<size_t>& todo = session.todo();
  size_t next = 0;
  bool signalled = false;
  progress(session.finished(), point_count(session.plan()));
  while (next < todo.size() || pool.running() > 0) {
    while (!g_stop && int(pool.running()) < jobs && next < todo.size())
      pool.start(session.task(todo[next++]));
    if (pool.running() == 0) break;
    if (g_stop && !signalled) {
      pool.signal_all(SIGTERM);
      signalled = true;
    }
    const json row = pool.wait_one();
    if (row.is_null()) continue;
    // A child ended by the stop is interrupted, not finished: the resumed run solves it again.
    if (g_stop && row.value("exit_code", 0) > 128) continue;
    session.record({row});
  }
  return session.finish(g_stop != 0);
}

}  // namespace filtersynth::cli
