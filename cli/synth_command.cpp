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
  if (c.h2.enabled && c.h2.claimed <= 0 && c.h2.imposed <= 0)
    std::printf("H2: ||T_h||_2^2 %.6e (Lyapunov equation; reported, not imposed)\n", c.h2.squared);
  else if (c.h2.enabled)
    std::printf("H2: ||T_h||_2^2 %.6e (Lyapunov equation) vs tr Z %.6e%s (%s)\n", c.h2.squared,
                c.h2.claimed,
                c.h2.imposed > 0 ? (", bound " + std::to_string(c.h2.imposed)).c_str() : "",
                c.h2.passed ? "within" : "ABOVE");
}

// Registers the subcommand Args::kName: its options fill an Args shared with the callback, which
// runs `run` once CLI11 has parsed them.
template <class Args>
void add_command(CLI::App& app, void (*add_options)(CLI::App*, Args*),
                 void (*run)(const Args&, int*), int* exit_code) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(Args::kName, Args::kDescription);
  add_options(cmd, args.get());
  cmd->callback([args, run, exit_code] { run(*args, exit_code); });
}

// The command-line overrides of a problem file's design options, shared by synth and export-sdpa
// so that an exported SDP is the one synth solves with the same flags.
struct DesignOverrides {
  std::string setting;
  std::string objective;  // --objective: empty keeps the problem file's
  double theta = -1, alpha = 0, lambda1 = 0, lambda2 = 0;
  std::vector<std::string> regions;  // --region, added to the problem file's
  double region_epsilon = 0, h2_bound = 0;
};

void add_override_options(CLI::App* cmd, DesignOverrides* a) {
  cmd->add_option("--setting", a->setting, "Supply rate preset: hinf, passive or dissipative")
      ->check(one_of({"hinf", "passive", "dissipative"}));
  cmd->add_option("--theta", a->theta, "Parameter of the dissipative family, in [0, 1]")
      ->check(number_in(0.0, 1.0));
  cmd->add_option("--alpha", a->alpha, "Tuning scalar alpha (> 0)")->check(positive());
  cmd->add_option("--lambda1", a->lambda1, "lambda1 (> 0)")->check(positive());
  cmd->add_option("--lambda2", a->lambda2, "lambda2 (> 0)")->check(positive());
  cmd->add_option("--objective", a->objective,
                  "Minimise gamma, cost (X(0)'P1 X(0)) or h2 (tr Z) instead of the problem "
                  "file's objective (default: the file's)")
      ->check(one_of({"gamma", "cost", "h2"}));
  cmd->add_option("--region", a->regions,
                  "LMI region for the error poles, repeatable: half_plane:H (Re z < -H), "
                  "disk:C,R, sector:THETA_DEG, strip:H1,H2 (-H2 < Re z < -H1); added to the "
                  "problem file's (docs/regions_h2.md)");
  cmd->add_option("--region-epsilon", a->region_epsilon,
                  "Dilation scalar of the region LMIs (default: alpha)")
      ->check(positive());
  cmd->add_option("--h2-bound", a->h2_bound,
                  "Impose ||T_h||_2^2 < BOUND on the problem file's H2 channel")
      ->check(positive());
}

// --theta belongs to the dissipative family only: hinf and passive fix it (1 and 0). Checked
// before the problem file is read, so that the message does not depend on the file.
void check_theta(const DesignOverrides& a) {
  if ((a.setting == "hinf" && a.theta >= 0 && a.theta != 1.0) ||
      (a.setting == "passive" && a.theta >= 0 && a.theta != 0.0))
    throw std::invalid_argument("--theta " + std::to_string(a.theta) +
                                ": only --setting dissipative takes a theta (" + a.setting +
                                " has theta " + (a.setting == "hinf" ? "1" : "0") + ")");
}

// The command-line options override the problem file's: supply rate, objective, tuning scalars,
// regions (added to the file's) and the H2 bound (only on a channel the file defines).
// `problem` names the file in messages.
void apply_overrides(const DesignOverrides& a, const std::string& problem,
                     const synthesis::Plant& plant, synthesis::DesignOptions* o) {
  if (!a.setting.empty() || a.theta >= 0) {
    const auto sys0 = synthesis::augment(plant);
    o->supply = synthesis::make_supply_rate(
        a.setting.empty() ? std::string("dissipative") : a.setting, a.theta >= 0 ? a.theta : 1.0,
        int(sys0.Cd.rows()), int(sys0.Bbar1.cols()));
  }
  if (!a.objective.empty()) {
    o->objective = synthesis::parse_objective(a.objective);
    if (o->objective == synthesis::Objective::kH2 && !o->h2.enabled())
      throw std::invalid_argument("--objective h2: " + problem + " has no h2 channel (h2.output)");
  }
  if (a.alpha > 0) o->alpha = a.alpha;
  if (a.lambda1 > 0) o->lambda1 = a.lambda1;
  if (a.lambda2 > 0) o->lambda2 = a.lambda2;
  for (const auto& r : a.regions) o->regions.push_back(synthesis::parse_region(r));
  if (a.region_epsilon > 0) o->region_epsilon = a.region_epsilon;
  if (a.h2_bound > 0) {
    if (!o->h2.enabled())
      throw std::invalid_argument("--h2-bound: " + problem + " has no h2 channel (h2.output)");
    o->h2.bound = a.h2_bound;
  }
}

// synth: Theorem 1 for one problem file, with command-line overrides.

struct SynthArgs {
  static constexpr const char* kName = "synth";
  static constexpr const char* kDescription =
      "Theorem 1: synthesise the ADFT filter gain for a YAML problem file";
  std::string problem, json;
  DesignOverrides overrides;
  double time_limit = 600;
  int verbosity = 0;
  std::string solver = synthesis::kDefaultSolver;
  synthesis::InputLimits limits;
  bool condition_p1 = false;
};

void add_synth_options(CLI::App* synth, SynthArgs* a) {
  synth->add_option("problem", a->problem, "YAML problem file")->required()->check(input_file());
  synth->add_option("--json", a->json, "Result JSON (written atomically)")->required();
  add_override_options(synth, &a->overrides);
  synth->add_option("--time-limit", a->time_limit, "Solver time limit, s")->check(positive());
  add_solver_option(synth, &a->solver);
  synth->add_option("-v,--verbosity", a->verbosity, "Solver log level")->check(integer_in(0, 12));
  synth->add_flag("--condition-p1", a->condition_p1,
                  "Then pick the best-conditioned P1 among points within 1e-3 of the objective "
                  "(up to 1e-2 where needed; two more solves; docs/theorem1.md)");
  add_limit_option(synth, &a->limits);
}

// The sampled Lipschitz ratios of g and h over the file's region (20000 samples, seed 1), when
// there is a design and the file has a nonlinearity with a region.
void add_lipschitz_certificate(const synthesis::Design& d, const synthesis::ProblemFile& pf,
                               json* j) {
  if (!(d.P1.size() && pf.g && pf.region_lower.size())) return;
  const double rg =
      synthesis::lipschitz_ratio(pf.g, pf.plant.U1, pf.region_lower, pf.region_upper, 20000, 1);
  const double rh =
      synthesis::lipschitz_ratio(pf.h, pf.plant.U2, pf.region_lower, pf.region_upper, 20000, 1);
  (*j)["certificates"]["lipschitz"] = {
      {"g_ratio", rg}, {"h_ratio", rh}, {"samples", 20000}, {"passed", rg <= 1.0 && rh <= 1.0}};
}

void print_synth_summary(const synthesis::Design& d, const json& j) {
  std::printf(
      "status: %s%s\n", j["status"].get<std::string>().c_str(),
      d.feasible && !d.is_success() ? " (strictly feasible point, optimality uncertified)" : "");
  std::printf("message: %s\n", d.message.c_str());
  if (!d.presolve.empty()) std::printf("presolve: %s\n", d.presolve.c_str());
  if (d.P1.size()) {
    std::printf(
        "gamma: %.9e\nobjective: %.9e\ncertificates: %s\nslowest closed-loop pole: %.6e 1/s\n",
        d.gamma, d.objective, d.certificates.passed ? "passed" : "FAILED",
        d.certificates.slowest_pole);
    print_regions_h2(d.certificates);
  }
  std::printf("observability (PBH, solver units):\n%s",
              synthesis::to_text(d.observability).c_str());
}

void run_synth(const SynthArgs& a, int* exit_code) {
  name_input(a.problem);
  check_output_path(a.json, {a.problem});  // before the solve, not after it
  check_theta(a.overrides);
  synthesis::ProblemFile pf = synthesis::read_problem_file(a.problem, a.limits);
  apply_overrides(a.overrides, a.problem, pf.plant, &pf.options);
  if (a.condition_p1) pf.options.condition_p1 = true;
  const synthesis::DesignOptions& o = pf.options;
  const synthesis::AugmentedSystem sys = synthesis::augment(pf.plant);
  synthesis::Design d =
      synthesis::synthesize(sys, o, *make_cli_solver(a.solver, a.time_limit, a.verbosity));
  json j = io::design_to_json(d, sys, o, pf.path, pf.sha256);
  io::add_problem_context(j, pf);
  add_lipschitz_certificate(d, pf, &j);
  write_file_atomically(a.json, j.dump(2) + "\n", {a.problem});
  print_synth_summary(d, j);
  *exit_code = d.is_usable() ? 0 : exit_status(d.status);
}

// search: NLopt over alpha and lambda, one Theorem 1 solve per evaluation.

struct SearchArgs {
  static constexpr const char* kName = "search";
  static constexpr const char* kDescription =
      "NLopt search over alpha and lambda minimising the problem's objective";
  std::string problem, json, algorithm = "neldermead";
  int max_evaluations = 60;
  double alpha_min = 1e-2, alpha_max = 1e2, lambda_min = 1e-4, lambda_max = 10, time_limit = 600;
  bool separate_lambdas = false, warm = false, no_condition_p1 = false;
  std::string solver = synthesis::kDefaultSolver;
  synthesis::InputLimits limits;
};

void add_search_options(CLI::App* search, SearchArgs* sa) {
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
  search->add_flag("--no-condition-p1", sa->no_condition_p1,
                   "Keep the best design's P1 as solved (default: recondition it, two more "
                   "solves; docs/theorem1.md)");
  add_solver_option(search, &sa->solver);
}

// An empty box cannot be searched; checked before anything is read.
void check_search_box(const SearchArgs& sa) {
  if (sa.alpha_min > sa.alpha_max || sa.lambda_min > sa.lambda_max)
    throw std::invalid_argument(
        "--alpha-min <= --alpha-max and --lambda-min <= --lambda-max expected, alpha in [" +
        std::to_string(sa.alpha_min) + ", " + std::to_string(sa.alpha_max) + "] and lambda in [" +
        std::to_string(sa.lambda_min) + ", " + std::to_string(sa.lambda_max) + "] found");
}

synthesis::SearchOptions search_options(const SearchArgs& sa) {
  synthesis::SearchOptions so;
  so.algorithm = sa.algorithm, so.max_evaluations = sa.max_evaluations;
  so.alpha_min = sa.alpha_min, so.alpha_max = sa.alpha_max, so.lambda_min = sa.lambda_min,
  so.lambda_max = sa.lambda_max;
  so.equal_lambdas = !sa.separate_lambdas;
  so.warm_start = sa.warm;
  return so;
}

// The "search" member of the result JSON: how the search ended and one entry per solve.
json search_json(const synthesis::SearchResult& r) {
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
  return {{"algorithm", r.algorithm},
          {"stop_reason", r.stop_reason},
          {"evaluations", r.log.size()},
          {"log", log}};
}

void run_search(const SearchArgs& sa, int* exit_code) {
  name_input(sa.problem);
  check_search_box(sa);
  check_output_path(sa.json, {sa.problem});
  synthesis::ProblemFile pf = synthesis::read_problem_file(sa.problem, sa.limits);
  pf.options.condition_p1 = !sa.no_condition_p1;
  const synthesis::AugmentedSystem sys = synthesis::augment(pf.plant);
  const synthesis::SearchResult r = synthesis::search_design(
      sys, pf.options, search_options(sa), *make_cli_solver(sa.solver, sa.time_limit, 0));
  synthesis::DesignOptions o = pf.options;
  o.alpha = r.alpha, o.lambda1 = r.lambda1, o.lambda2 = r.lambda2;
  json j = r.found ? io::design_to_json(r.best, sys, o, pf.path, pf.sha256)
                   : json{{"status", "not-found"}};
  if (r.found) io::add_problem_context(j, pf);
  j["search"] = search_json(r);
  write_file_atomically(sa.json, j.dump(2) + "\n", {sa.problem});
  std::printf("search: %zu solves, %s\n", r.log.size(), r.stop_reason.c_str());
  if (r.found)
    std::printf("best: alpha %.6g lambda1 %.6g lambda2 %.6g objective %.9e (%s)\n", r.alpha,
                r.lambda1, r.lambda2, r.best.objective,
                synthesis::to_string(r.best.status).c_str());
  else
    std::printf("no usable design in the box\n");
  *exit_code = r.found ? 0 : 1;
}

// export-sdpa: LMI (29) as an SDPA sparse file, for other solvers.

struct ExportArgs {
  static constexpr const char* kName = "export-sdpa";
  static constexpr const char* kDescription =
      "Write LMI (29) of a YAML problem as an SDPA sparse file (solver units), with synth's "
      "overrides";
  std::string problem, out;
  DesignOverrides overrides;
  synthesis::InputLimits limits;
};

void add_export_sdpa_options(CLI::App* exp, ExportArgs* a) {
  exp->add_option("problem", a->problem, "YAML problem file")->required()->check(input_file());
  exp->add_option("out", a->out, "Output .dat-s file")->required();
  add_override_options(exp, &a->overrides);
  add_limit_option(exp, &a->limits);
}

void run_export_sdpa(const ExportArgs& a, int* exit_code) {
  name_input(a.problem);
  check_output_path(a.out, {a.problem});
  check_theta(a.overrides);
  synthesis::ProblemFile pf = synthesis::read_problem_file(a.problem, a.limits);
  apply_overrides(a.overrides, a.problem, pf.plant, &pf.options);
  const auto dp = synthesis::build_design_program(synthesis::augment(pf.plant), pf.options);
  std::ostringstream text;
  synthesis::write_sdpa(dp.theorem->program.canonicalize(), text);
  write_file_atomically(a.out, text.str(), {a.problem});
  std::printf("wrote %s\n", a.out.c_str());
  *exit_code = 0;
}

// certify: the certificates of a result JSON, from its own matrices.

struct CertifyArgs {
  static constexpr const char* kName = "certify";
  static constexpr const char* kDescription =
      "Re-check a result JSON from its own matrices (no solver involved)";
  std::string result;
  synthesis::InputLimits limits;
};

void add_certify_options(CLI::App* cert, CertifyArgs* a) {
  cert->add_option("result", a->result, "Result JSON written by synth")
      ->required()
      ->check(input_file());
  add_limit_option(cert, &a->limits);
}

// The certify input of a result JSON and the H2 bound it claims (tr Z; 0 without an H2 channel).
// @throws std::invalid_argument whose message starts with the result's path.
io::CertifyInput read_certify_input(const CertifyArgs& a, double* h2_claimed) {
  try {
    const json rj = io::read_json_file(a.result, a.limits);
    io::CertifyInput in = io::certify_input_from_result(rj, a.limits);
    *h2_claimed = io::read_regions_h2_json(rj, in.system, &in.options);
    return in;
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    throw std::invalid_argument(m.rfind(a.result, 0) == 0 ? m : a.result + ": " + m);
  }
}

void print_certificates(const synthesis::Certificates& c, double gamma) {
  std::printf("closed loop: %s (slowest pole %.6e 1/s)\n", c.stable ? "stable" : "NOT stable",
              c.slowest_pole);
  std::printf("LMI (29): Jacobi-scaled lambda_max %.3e (%s)\n", c.lmi_max_eigenvalue,
              c.lmi_max_eigenvalue < 0 ? "negative definite" : "NOT negative definite");
  std::printf("H-infinity norm^2 %.6e vs gamma %.6e (%s)\n", c.hinf_squared, gamma,
              c.hinf_within_gamma ? "within" : "above");
  std::printf("dissipativity: min eigenvalue %.3e over %d frequencies (%s)\n",
              c.dissipativity.min_eigenvalue, c.dissipativity.frequencies,
              c.dissipativity.passed ? "passed" : "FAILED");
  std::printf("guaranteed cost: J2 %.6e <= %.6e (%s)\n", c.j2, c.cost_bound,
              c.j2_within_bound ? "yes" : "NO");
  print_regions_h2(c);
  std::printf("certificates: %s\n", c.passed ? "passed" : "FAILED");
}

void run_certify(const CertifyArgs& a, int* exit_code) {
  name_input(a.result);
  double h2_claimed = 0.0;
  const io::CertifyInput in = read_certify_input(a, &h2_claimed);
  const synthesis::Certificates c =
      synthesis::certify(in.system, in.options, in.supply, in.Lbar, in.P1, in.P2, in.R1, in.gamma,
                         in.lambda1, in.lambda2, h2_claimed);
  print_certificates(c, in.gamma);
  *exit_code = c.passed ? 0 : 1;
}

}  // namespace

void add_synth_commands(CLI::App& app, int* exit_code) {
  // The order of registration is the order of `filtersynth --help`.
  add_command(app, add_synth_options, run_synth, exit_code);
  add_command(app, add_search_options, run_search, exit_code);
  add_command(app, add_export_sdpa_options, run_export_sdpa, exit_code);
  add_command(app, add_certify_options, run_certify, exit_code);
}

}  // namespace filtersynth::cli
