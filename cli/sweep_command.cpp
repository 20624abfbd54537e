#include "sweep_command.hpp"

#include "option_checks.hpp"
#include "solver_option.hpp"
#include "sweep_mpi.hpp"
#include "sweep_session.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace filtersynth::cli {
namespace {

// "hinf,passive,dissipative:0.5" -> settings with their theta.
std::vector<std::pair<std::string, double>> parse_settings(const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    const std::string name = item.substr(0, colon);
    double theta = name == "passive" ? 0.0 : 1.0;
    if (colon != std::string::npos) {
      try {
        theta = std::stod(item.substr(colon + 1));
      } catch (const std::exception&) {
        throw std::invalid_argument("sweep: --settings entry '" + item +
                                    "': theta must be a number");
      }
    } else if (name == "dissipative") {
      theta = 0.5;
    }
    if (name != "hinf" && name != "passive" && name != "dissipative")
      throw std::invalid_argument("sweep: --settings entry '" + item +
                                  "': hinf, passive or dissipative[:theta] expected");
    if (!(theta >= 0 && theta <= 1))
      throw std::invalid_argument("sweep: theta in [0, 1] expected in '" + item + "'");
    out.emplace_back(name, theta);
  }
  if (out.empty()) throw std::invalid_argument("sweep: --settings is empty");
  return out;
}

}  // namespace

void add_sweep_command(CLI::App& app, int* exit_code) {
  struct Args {
    std::string problem, out, resume, settings = "hinf,passive,dissipative:0.5";
    std::string objective = "gamma";
    double alpha_min = 0.1, alpha_max = 100, lambda_min = 1e-3, lambda_max = 1;
    int alphas = 20, lambdas = 5, jobs = 0;
    double time_limit = 300;
    size_t max_points = 1000000;
    bool mpi = false;
    std::string solver = synthesis::kDefaultSolver;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Grid over plants x settings x alpha x lambda (lambda1 = lambda2), in parallel processes");
  cmd->add_option("problem", a->problem,
                  "YAML problem file, or a sweep file listing plants (docs/sweeps.md)")
      ->check(input_file());
  cmd->add_option("--out", a->out, "Output directory");
  std::vector<CLI::Option*> grid{
      cmd->add_option("--settings", a->settings, "Comma list: hinf, passive, dissipative[:theta]")
          ->check(settings_list()),
      cmd->add_option("--alpha-min", a->alpha_min)->check(positive()),
      cmd->add_option("--alpha-max", a->alpha_max)->check(positive()),
      cmd->add_option("--alphas", a->alphas, "Number of alpha values (log-spaced, 1..10000)")
          ->check(integer_in(1, 10000)),
      cmd->add_option("--lambda-min", a->lambda_min)->check(positive()),
      cmd->add_option("--lambda-max", a->lambda_max)->check(positive()),
      cmd->add_option("--lambdas", a->lambdas, "Number of lambda values (log-spaced, 1..10000)")
          ->check(integer_in(1, 10000)),
      cmd->add_option("--time-limit", a->time_limit, "Solver time limit per point, s")
          ->check(positive()),
      cmd->add_option("--objective", a->objective,
                      "What every point minimises: gamma (default; the supply rate's level, so "
                      "the settings compare on it) or file (the problem file's own objective)")
          ->check(one_of({"gamma", "file"})),
      add_solver_option(cmd, &a->solver)};
  cmd->add_option(
         "--jobs", a->jobs,
         "Parallel solves (default: the number of cores; with --mpi: per worker rank, default 1)")
      ->check(integer_in(1, 1024));
  cmd->add_option(
      "--resume", a->resume,
      "Continue the sweep in this directory from its journal (finished points are kept)");
  cmd->add_flag("--mpi", a->mpi,
                "Run as one MPI job (mpirun/srun): rank 0 schedules, the other ranks solve");
  cmd->add_option("--max-points", a->max_points, "Refuse plans with more points (default 1000000)")
      ->check(integer_in(1, 100000000));
  cmd->callback([a, exit_code, grid] {
    namespace fs = std::filesystem;
    if (a->resume.empty() && (a->problem.empty() || a->out.empty()))
      throw std::invalid_argument("sweep: give PROBLEM and --out DIR, or --resume DIR");
    if (!a->resume.empty() && !a->out.empty() &&
        fs::absolute(a->out).lexically_normal() != fs::absolute(a->resume).lexically_normal())
      throw std::invalid_argument("sweep: --out " + a->out + " and --resume " + a->resume +
                                  " name different directories");
    const bool grid_given =
        std::any_of(grid.begin(), grid.end(), [](const CLI::Option* o) { return o->count() > 0; });
    if (!a->resume.empty() && grid_given && a->problem.empty())
      throw std::invalid_argument(
          "sweep: --resume with grid options needs the problem file too (or give --resume DIR "
          "alone)");
    if (a->alpha_max < a->alpha_min || a->lambda_max < a->lambda_min)
      throw std::invalid_argument("sweep: the grid bounds must satisfy min <= max");
    SweepRequest r;
    for (const auto& [name, theta] : parse_settings(a->settings))
      r.settings.push_back({name, theta});
    r.input = a->problem;
    r.alphas = log_grid(a->alpha_min, a->alpha_max, a->alphas);
    r.lambdas = log_grid(a->lambda_min, a->lambda_max, a->lambdas);
    r.time_limit = a->time_limit;
    // Passed through to every synth child and recorded in the plan. `--objective file` and the
    // default back-end add nothing, so journals written before --objective existed (which used
    // the file's objective) resume unchanged.
    if (a->objective == "gamma") r.synth_options = {"--objective", "gamma"};
    if (a->solver != synthesis::kDefaultSolver)
      r.synth_options.insert(r.synth_options.end(), {"--solver", a->solver});
    r.plan_given = !a->problem.empty();
    r.resume = !a->resume.empty();
    r.dir = r.resume ? a->resume : a->out;
    r.max_points = a->max_points;
    if (a->mpi) {
      *exit_code = run_mpi_sweep(r, a->jobs > 0 ? a->jobs : 1);
      return;
    }
    SweepSession session = SweepSession::prepare(r);
    *exit_code = run_local_sweep(
        session, a->jobs > 0 ? a->jobs : std::max(1, int(std::thread::hardware_concurrency())));
  });
}

}  // namespace filtersynth::cli
