#include "sdp_command.hpp"

#include "atomic_file.hpp"
#include "exit_status.hpp"
#include "filtersynth/io/result_json.hpp"
#include "option_checks.hpp"

#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "solver_option.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace filtersynth::cli {
namespace {

// The generic result JSON plus what the log-det back-end adds: its history of centerings
// (t = 0 marks a run of the primal-dual endgame).
nlohmann::json result_json(const synthesis::SdpResult& r) {
  nlohmann::json j = io::to_json(r);
  const auto* d = r.details_as<synthesis::IpoptLogDetDetails>();
  if (!d) return j;
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& h : d->history) {
    hist.push_back({{"phase", h.phase},
                    {"t", h.t},
                    {"objective", h.objective},
                    {"gap_bound", io::json_number(h.gap_bound)},
                    {"inner_iterations", h.inner_iterations}});
  }
  j["history"] = hist;
  return j;
}

}  // namespace

void add_sdp_command(CLI::App& app, int* exit_code) {
  struct Args {
    std::string file, json;
    // The library's target (1e-8, CSDP's objtol too): before stop 18 `sdp` alone asked 1e-9, so
    // the same file read "solved-inaccurate" here and "solved" in the benchmark.
    double rel_tol = synthesis::IpoptLogDetSolver::Options{}.rel_gap_tol, time_limit = 600;
    int verbosity = 0;
    synthesis::InputLimits limits;
    bool no_scale = false;
    bool no_endgame = false;
    std::string solver = synthesis::kDefaultSolver;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("sdp",
                                     "Solve an SDPA sparse file (min c'x s.t. sum x_i F_i - F_0 >= "
                                     "0) with the Ipopt log-det barrier back-end or CSDP");
  cmd->add_option("file", args->file, "SDPA sparse (.dat-s) file")->required()->check(input_file());
  CLI::Option* json_option =
      cmd->add_option("--json", args->json, "Write the full result as JSON to this file");
  add_solver_option(cmd, &args->solver);
  CLI::Option* rel_tol =
      cmd->add_option("--rel-tol", args->rel_tol,
                      "Relative suboptimality target, in (0, 1] (default 1e-8; csdp: its objtol)")
          ->check(number_in(0.0, 1.0, true));
  cmd->add_option("--time-limit", args->time_limit, "Solver time limit, s (default 600)")
      ->check(positive());
  add_limit_option(cmd, &args->limits);
  cmd->add_flag("--no-scale", args->no_scale, "Disable automatic scaling");
  cmd->add_flag(
      "--no-endgame", args->no_endgame,
      "Barrier path only: no Nesterov-Todd primal-dual endgame (docs/solver.md), for cross-checks");
  cmd->add_option("-v,--verbosity", args->verbosity,
                  "0 quiet, 1 per centering step, 2 with Ipopt output")
      ->check(integer_in(0, 12));
  cmd->callback([args, exit_code, rel_tol, json_option] {
    name_input(args->file);
    if (json_option->count() > 0 && args->json.empty())
      throw std::invalid_argument("--json: an output path expected, an empty one found");
    if (json_option->count() > 0) check_output_path(args->json, {args->file});
    const synthesis::SdpProblem p = synthesis::read_sdpa_file(args->file, args->limits);
    synthesis::SolverOptions so;
    so.ipopt_logdet.rel_gap_tol = args->rel_tol;
    so.ipopt_logdet.scale = !args->no_scale;
    so.ipopt_logdet.primal_dual_endgame = !args->no_endgame;
    if (rel_tol->count() > 0) so.csdp.objtol = args->rel_tol;
    const synthesis::SdpResult r =
        make_cli_solver(args->solver, args->time_limit, args->verbosity, so)->solve(p);
    if (r.status == synthesis::SolutionStatus::kInvalidInput)
      throw std::invalid_argument(args->file + ": the solver refused the problem: " + r.message);
    std::printf("status: %s\n", synthesis::to_string(r.status).c_str());
    std::printf("message: %s\n", r.message.c_str());
    if (r.is_success()) {
      std::printf("objective: %.12e\n", r.objective);
      std::printf("suboptimality bound: %.3e\n", r.suboptimality);
    } else if (r.x.size() == p.num_variables()) {
      std::printf("objective at the last point (not certified): %.12e\n", r.objective);
    }
    double worst = -1e300;
    std::string where;
    for (const auto& mg : r.margins)
      if (mg.max_eigenvalue > worst) {
        worst = mg.max_eigenvalue;
        where = mg.name;
      }
    if (!r.margins.empty()) {
      std::printf("margin: %.3e (largest eigenvalue of F_0 - sum x_i F_i, in %s)\n", worst,
                  where.c_str());
    }
    std::printf("iterations: %d  seconds: %.3f\n", r.iterations, r.seconds);
    if (!args->json.empty())
      write_file_atomically(args->json, result_json(r).dump(2) + "\n", {args->file});
    *exit_code = exit_status(r.status);
  });
}

}  // namespace filtersynth::cli
