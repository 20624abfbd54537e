#include "synth_command.hpp"

#include "atomic_file.hpp"
#include "exit_status.hpp"
#include "filtersynth/io/regions_h2_json.hpp"
#include "filtersynth/io/result_json.hpp"
#include "option_checks.hpp"
#include "solver_option.hpp"

#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/search/search.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace filtersynth::cli {
namespace {

using nlohmann::json;
using synthesis::Matrix;

// The region and H2 certificate lines of synth and certify.
void print_regions_h2(const synthesis::Certificates& c) {
  const auto& r = c.regions;
  if (r.regions > 0) {
    std::printf("regions: %d region(s), %d poles, worst normalised f_D %.3e (%s)\n", r.regions,
                r.poles, r.worst_value, r.passed ? "all inside" : "OUTSIDE");
    for (const auto& v : r.outside)
      std::printf("  pole %.6e%+.6ej outside %s%s\n", v.pole.real(), v.pole.imag(),
                  v.region.c_str(),
                  v.unobservable ? " (unobservable mode, fixed by the plant)" : "");
  }
  if (c.h2.enabled)
    std::printf("H2: ||T_h||_2^2 %.6e (Lyapunov equation) vs tr Z %.6e%s (%s)\n", c.h2.squared,
                c.h2.claimed,
                c.h2.imposed > 0 ? (", bound " + std::to_string(c.h2.imposed)).c_str() : "",
                c.h2.passed ? "within" : "ABOVE");
}

}  // namespace

void add_synth_commands(CLI::App& app, int* exit_code) {
  struct Args {
    std::string problem, json, out, setting, result;
    double theta = -1, alpha = 0, lambda1 = 0, lambda2 = 0, time_limit = 600;
    int verbosity = 0;
    std::string solver = synthesis::kDefaultSolver;
    synthesis::InputLimits limits;
    std::vector<std::string> regions;  // --region, added to the problem file's
    double region_epsilon = 0, h2_bound = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* synth = app.add_subcommand(
      "synth", "Theorem 1: synthesise the ADFT filter gain for a YAML problem file");
  synth->add_option("problem", args->problem, "YAML problem file")->required()->check(input_file());
  synth->add_option("--json", args->json, "Result JSON (written atomically)")->required();
  synth->add_option("--setting", args->setting, "Supply rate preset: hinf, passive or dissipative")
      ->check(one_of({"hinf", "passive", "dissipative"}));
  synth->add_option("--theta", args->theta, "Parameter of the dissipative family, in [0, 1]")
      ->check(number_in(0.0, 1.0));
  synth->add_option("--alpha", args->alpha, "Tuning scalar alpha (> 0)")->check(positive());
  synth->add_option("--lambda1", args->lambda1, "lambda1 (> 0)")->check(positive());
  synth->add_option("--lambda2", args->lambda2, "lambda2 (> 0)")->check(positive());
  synth->add_option("--time-limit", args->time_limit, "Solver time limit, s")->check(positive());
  add_solver_option(synth, &args->solver);
  synth->add_option("-v,--verbosity", args->verbosity, "Solver log level")
      ->check(integer_in(0, 12));
  synth->add_option("--region", args->regions,
                    "LMI region for the error poles, repeatable: half_plane:H (Re z < -H), "
                    "disk:C,R, sector:THETA_DEG, strip:H1,H2 (-H2 < Re z < -H1); added to the "
                    "problem file's (docs/regions_h2.md)");
  synth
      ->add_option("--region-epsilon", args->region_epsilon,
                   "Dilation scalar of the region LMIs (default: alpha)")
      ->check(positive());
  synth
      ->add_option("--h2-bound", args->h2_bound,
                   "Impose ||T_h||_2^2 < BOUND on the problem file's H2 channel")
      ->check(positive());
  add_limit_option(synth, &args->limits);
  synth->callback([args, exit_code] {
    name_input(args->problem);
    check_output_path(args->json, {args->problem});  // before the solve, not after it
    if ((args->setting == "hinf" && args->theta >= 0 && args->theta != 1.0) ||
        (args->setting == "passive" && args->theta >= 0 && args->theta != 0.0))
      throw std::invalid_argument("--theta " + std::to_string(args->theta) +
                                  ": only --setting dissipative takes a theta (" + args->setting +
                                  " has theta " + (args->setting == "hinf" ? "1" : "0") + ")");
    synthesis::ProblemFile pf = synthesis::read_problem_file(args->problem, args->limits);
    auto& o = pf.options;
    if (!args->setting.empty() || args->theta >= 0) {
      const auto sys0 = synthesis::augment(pf.plant);
      o.supply = synthesis::make_supply_rate(
          args->setting.empty() ? std::string("dissipative") : args->setting,
          args->theta >= 0 ? args->theta : 1.0, int(sys0.Cd.rows()), int(sys0.Bbar1.cols()));
    }
    if (args->alpha > 0) o.alpha = args->alpha;
    if (args->lambda1 > 0) o.lambda1 = args->lambda1;
    if (args->lambda2 > 0) o.lambda2 = args->lambda2;
    for (const auto& r : args->regions) o.regions.push_back(synthesis::parse_region(r));
    if (args->region_epsilon > 0) o.region_epsilon = args->region_epsilon;
    if (args->h2_bound > 0) {
      if (!o.h2.enabled())
        throw std::invalid_argument("--h2-bound: " + args->problem +
                                    " has no h2 channel (h2.output)");
      o.h2.bound = args->h2_bound;
    }
    const synthesis::AugmentedSystem sys = synthesis::augment(pf.plant);
    synthesis::Design d = synthesis::synthesize(
        sys, o, *make_cli_solver(args->solver, args->time_limit, args->verbosity));
    json j = io::design_to_json(d, sys, o, pf.path, pf.sha256);
    io::add_problem_context(j, pf);
    if (d.P1.size() && pf.g && pf.region_lower.size()) {
      const double rg =
          synthesis::lipschitz_ratio(pf.g, pf.plant.U1, pf.region_lower, pf.region_upper, 20000, 1);
      const double rh =
          synthesis::lipschitz_ratio(pf.h, pf.plant.U2, pf.region_lower, pf.region_upper, 20000, 1);
      j["certificates"]["lipschitz"] = {
          {"g_ratio", rg}, {"h_ratio", rh}, {"samples", 20000}, {"passed", rg <= 1.0 && rh <= 1.0}};
    }
    write_file_atomically(args->json, j.dump(2) + "\n", {args->problem});
    std::printf(
        "status: %s%s\n", j["status"].get<std::string>().c_str(),
        d.feasible && !d.is_success() ? " (strictly feasible point, optimality uncertified)" : "");
    std::printf("message: %s\n", d.message.c_str());
    if (d.P1.size()) {
      std::printf(
          "gamma: %.9e\nobjective: %.9e\ncertificates: %s\nslowest closed-loop pole: %.6e 1/s\n",
          d.gamma, d.objective, d.certificates.passed ? "passed" : "FAILED",
          d.certificates.slowest_pole);
      print_regions_h2(d.certificates);
    }
    std::printf("observability (PBH, solver units):\n%s",
                synthesis::to_text(d.observability).c_str());
    *exit_code = d.is_usable() ? 0 : exit_status(d.status);
  });

  struct SearchArgs {
    std::string problem, json, algorithm = "neldermead";
    int max_evaluations = 60;
    double alpha_min = 1e-2, alpha_max = 1e2, lambda_min = 1e-4, lambda_max = 10, time_limit = 600;
    bool separate_lambdas = false, warm = false;
    std::string solver = synthesis::kDefaultSolver;
    synthesis::InputLimits limits;
  };
  auto sa = std::make_shared<SearchArgs>();
  CLI::App* search = app.add_subcommand(
      "search", "NLopt search over alpha and lambda minimising the problem's objective");
  search->add_option("problem", sa->problem, "YAML problem file")->required()->check(input_file());
  search
      ->add_option("--json", sa->json,
                   "Result JSON: the best design (as synth writes it) plus the evaluation log")
      ->required();
  search
      ->add_option("--algorithm", sa->algorithm,
                   "neldermead (default), sbplx, bobyqa, cobyla; direct or crs for a global search")
      ->check(one_of({"neldermead", "sbplx", "bobyqa", "cobyla", "direct", "crs"}));
  search->add_option("--max-evaluations", sa->max_evaluations, "Solves at most")
      ->check(integer_in(1, 1000000));
  search->add_option("--alpha-min", sa->alpha_min)->check(positive());
  search->add_option("--alpha-max", sa->alpha_max)->check(positive());
  search->add_option("--lambda-min", sa->lambda_min)->check(positive());
  search->add_option("--lambda-max", sa->lambda_max)->check(positive());
  add_limit_option(search, &sa->limits);
  search->add_flag("--separate-lambdas", sa->separate_lambdas,
                   "Search lambda1 and lambda2 separately (default: equal)");
  search->add_flag(
      "--warm", sa->warm,
      "Start each solve from the last usable design's interior point (default: from scratch)");
  search->add_option("--time-limit", sa->time_limit, "Solver time limit per solve, s")
      ->check(positive());
  add_solver_option(search, &sa->solver);
  search->callback([sa, exit_code] {
    name_input(sa->problem);
    if (sa->alpha_min > sa->alpha_max || sa->lambda_min > sa->lambda_max)
      throw std::invalid_argument(
          "--alpha-min <= --alpha-max and --lambda-min <= --lambda-max expected, alpha in [" +
          std::to_string(sa->alpha_min) + ", " + std::to_string(sa->alpha_max) +
          "] and lambda in [" + std::to_string(sa->lambda_min) + ", " +
          std::to_string(sa->lambda_max) + "] found");
    check_output_path(sa->json, {sa->problem});
    const synthesis::ProblemFile pf = synthesis::read_problem_file(sa->problem, sa->limits);
    synthesis::SearchOptions so;
    so.algorithm = sa->algorithm, so.max_evaluations = sa->max_evaluations;
    so.alpha_min = sa->alpha_min, so.alpha_max = sa->alpha_max, so.lambda_min = sa->lambda_min,
    so.lambda_max = sa->lambda_max;
    so.equal_lambdas = !sa->separate_lambdas;
    so.warm_start = sa->warm;
    const synthesis::AugmentedSystem sys = synthesis::augment(pf.plant);
    const synthesis::SearchResult r = synthesis::search_design(
        sys, pf.options, so, *make_cli_solver(sa->solver, sa->time_limit, 0));
    synthesis::DesignOptions o = pf.options;
    o.alpha = r.alpha, o.lambda1 = r.lambda1, o.lambda2 = r.lambda2;
    json j = r.found ? io::design_to_json(r.best, sys, o, pf.path, pf.sha256)
                     : json{{"status", "not-found"}};
    if (r.found) io::add_problem_context(j, pf);
    json log = json::array();
    for (const auto& e : r.log)
      log.push_back({{"alpha", e.alpha},
                     {"lambda1", e.lambda1},
                     {"lambda2", e.lambda2},
                     {"status", e.status},
                     {"usable", e.usable},
                     {"objective", e.objective},
                     {"seconds", e.seconds},
                     {"iterations", e.iterations},
                     {"warm_started", e.warm_started}});
    j["search"] = {{"algorithm", r.algorithm},
                   {"stop_reason", r.stop_reason},
                   {"evaluations", r.log.size()},
                   {"log", log}};
    write_file_atomically(sa->json, j.dump(2) + "\n", {sa->problem});
    std::printf("search: %zu solves, %s\n", r.log.size(), r.stop_reason.c_str());
    if (r.found)
      std::printf("best: alpha %.6g lambda1 %.6g lambda2 %.6g objective %.9e (%s)\n", r.alpha,
                  r.lambda1, r.lambda2, r.best.objective,
                  synthesis::to_string(r.best.status).c_str());
    else
      std::printf("no usable design in the box\n");
    *exit_code = r.found ? 0 : 1;
  });

  CLI::App* exp = app.add_subcommand(
      "export-sdpa", "Write LMI (29) of a YAML problem as an SDPA sparse file (solver units)");
  exp->add_option("problem", args->problem, "YAML problem file")->required()->check(input_file());
  exp->add_option("out", args->out, "Output .dat-s file")->required();
  add_limit_option(exp, &args->limits);
  exp->callback([args, exit_code] {
    name_input(args->problem);
    check_output_path(args->out, {args->problem});
    const synthesis::ProblemFile pf = synthesis::read_problem_file(args->problem, args->limits);
    const auto dp = synthesis::build_design_program(synthesis::augment(pf.plant), pf.options);
    std::ostringstream text;
    synthesis::write_sdpa(dp.theorem->program.canonicalize(), text);
    write_file_atomically(args->out, text.str(), {args->problem});
    std::printf("wrote %s\n", args->out.c_str());
    *exit_code = 0;
  });

  CLI::App* cert = app.add_subcommand(
      "certify", "Re-check a result JSON from its own matrices (no solver involved)");
  cert->add_option("result", args->result, "Result JSON written by synth")
      ->required()
      ->check(input_file());
  add_limit_option(cert, &args->limits);
  cert->callback([args, exit_code] {
    name_input(args->result);
    io::CertifyInput in;
    double h2_claimed = 0.0;
    try {
      const json rj = io::read_json_file(args->result, args->limits);
      in = io::certify_input_from_result(rj, args->limits);
      h2_claimed = io::read_regions_h2_json(rj, in.system, &in.options);
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      throw std::invalid_argument(m.rfind(args->result, 0) == 0 ? m : args->result + ": " + m);
    }
    const synthesis::Certificates c =
        synthesis::certify(in.system, in.options, in.supply, in.Lbar, in.P1, in.P2, in.R1, in.gamma,
                           in.lambda1, in.lambda2, h2_claimed);
    std::printf("closed loop: %s (slowest pole %.6e 1/s)\n", c.stable ? "stable" : "NOT stable",
                c.slowest_pole);
    std::printf("LMI (29): Jacobi-scaled lambda_max %.3e (%s)\n", c.lmi_max_eigenvalue,
                c.lmi_max_eigenvalue < 0 ? "negative definite" : "NOT negative definite");
    std::printf("H-infinity norm^2 %.6e vs gamma %.6e (%s)\n", c.hinf_squared, in.gamma,
                c.hinf_within_gamma ? "within" : "above");
    std::printf("dissipativity: min eigenvalue %.3e over %d frequencies (%s)\n",
                c.dissipativity.min_eigenvalue, c.dissipativity.frequencies,
                c.dissipativity.passed ? "passed" : "FAILED");
    std::printf("guaranteed cost: J2 %.6e <= %.6e (%s)\n", c.j2, c.cost_bound,
                c.j2_within_bound ? "yes" : "NO");
    print_regions_h2(c);
    std::printf("certificates: %s\n", c.passed ? "passed" : "FAILED");
    *exit_code = c.passed ? 0 : 1;
  });
}

}  // namespace filtersynth::cli
