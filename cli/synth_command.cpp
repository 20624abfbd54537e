#include "synth_command.hpp"

#include "atomic_file.hpp"
#include "result_json.hpp"

#include "filtersynth/synthesis/ipopt_logdet_solver.hpp"
#include "filtersynth/synthesis/problem_file.hpp"
#include "filtersynth/synthesis/sdpa.hpp"
#include "filtersynth/synthesis/search.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace filtersynth::cli {
namespace {

using nlohmann::json;
using synthesis::Matrix;

Matrix matrix_from_json(const json& j, const std::string& name) {
  if (!j.is_array()) throw std::invalid_argument("result: '" + name + "' must be a matrix (list of rows)");
  if (j.empty()) return Matrix(0, 0);
  const size_t cols = j[0].is_array() ? j[0].size() : 0;
  Matrix M(Eigen::Index(j.size()), Eigen::Index(cols));
  for (size_t r = 0; r < j.size(); ++r) {
    if (!j[r].is_array() || j[r].size() != cols)
      throw std::invalid_argument("result: '" + name + "' row " + std::to_string(r + 1) + " must have " + std::to_string(cols) + " numbers");
    for (size_t c = 0; c < cols; ++c) {
      if (!j[r][c].is_number()) throw std::invalid_argument("result: '" + name + "' has a non-number entry");
      M(Eigen::Index(r), Eigen::Index(c)) = j[r][c].get<double>();
    }
  }
  return M;
}

Matrix get_matrix(const json& j, const char* name) {
  if (!j.contains(name)) throw std::invalid_argument(std::string("result: matrix '") + name + "' missing");
  return matrix_from_json(j.at(name), name);
}

double get_number(const json& j, const char* name) {
  if (!j.contains(name) || !j.at(name).is_number()) throw std::invalid_argument(std::string("result: number '") + name + "' missing");
  return j.at(name).get<double>();
}

json certificates_json(const synthesis::Certificates& c) {
  json poles = json::array();
  for (Eigen::Index i = 0; i < c.poles_real.size(); ++i) poles.push_back({c.poles_real[i], c.poles_imag[i]});
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"passed", c.passed},
          {"closed_loop", {{"stable", c.stable}, {"slowest_pole", c.slowest_pole}, {"poles", poles}}},
          {"hinf", {{"norm", num(c.hinf.value)}, {"squared", num(c.hinf_squared)}, {"peak_frequency", c.hinf.peak_frequency},
                    {"within_gamma", c.hinf_within_gamma}, {"method", "Bruinsma-Steinbuch Hamiltonian bisection"}}},
          {"dissipativity", {{"min_eigenvalue", c.dissipativity.min_eigenvalue}, {"at_frequency", c.dissipativity.at_frequency},
                             {"frequencies", c.dissipativity.frequencies}, {"passed", c.dissipativity.passed}}},
          {"guaranteed_cost", {{"j2", num(c.j2)}, {"bound", c.cost_bound}, {"within_bound", c.j2_within_bound}}},
          {"settling_time", c.settling_time},
          {"gain_norm", c.gain_norm},
          {"lmi29", {{"max_eigenvalue_jacobi_scaled", c.lmi_max_eigenvalue}, {"condition", c.lmi_condition}}}};
}

synthesis::IpoptLogDetSolver make_solver(int verbosity, double time_limit) {
  synthesis::IpoptLogDetSolver::Options o;
  o.verbosity = verbosity;
  o.time_limit = time_limit;
  return synthesis::IpoptLogDetSolver(o);
}

// What the code generator needs from the problem file besides the matrices: the nonlinearities'
// expressions (with the constants they may use) and the state labels.
void add_problem_context(json& j, const synthesis::ProblemFile& pf) {
  json constants = json::object();
  for (const auto& [k, v] : pf.constants) constants[k] = v;
  j["nonlinearity"] = {{"g", pf.g_text}, {"h", pf.h_text}, {"constants", constants}};
  const auto& l = pf.labels;
  j["labels"] = {{"state", {{"block", l.state_block}, {"entries", l.state}}},
                 {"disturbance", {{"block", l.disturbance_block}, {"entries", l.disturbance}}},
                 {"fault", {{"block", l.fault_block}, {"entries", l.fault}}}};
}

}  // namespace

json design_to_json(const synthesis::Design& d, const synthesis::AugmentedSystem& s, const synthesis::DesignOptions& o,
                    const std::string& path, const std::string& sha) {
  json j;
  j["status"] = synthesis::to_string(d.status);
  j["message"] = d.message;
  j["feasible_point"] = d.feasible;
  j["usable"] = d.is_usable();
  j["problem"] = {{"path", path}, {"sha256", sha}};
  j["setting"] = {{"name", d.supply.setting}, {"theta", d.supply.theta}, {"Q", to_json(d.supply.Q)}, {"S", to_json(d.supply.S)},
                  {"R0", to_json(d.supply.R0)}, {"Rg", to_json(d.supply.Rg)}, {"R", "R0 + gamma Rg"}};
  j["alpha"] = o.alpha;
  j["lambda1"] = d.P1.size() ? d.lambda1 : o.lambda1;
  j["lambda2"] = d.P1.size() ? d.lambda2 : o.lambda2;
  j["decay_rate"] = o.decay_rate;
  j["objective_type"] = synthesis::to_string(o.objective);
  j["iterations"] = d.iterations;
  j["seconds"] = d.seconds;
  j["dimensions"] = {{"nx", s.nx}, {"nw", s.nw}, {"nf", s.nf}};
  if (o.units.state.size() || o.units.output.size())
    j["units"] = {{"state", vector_to_json(o.units.state)}, {"output", vector_to_json(o.units.output)}};
  json m = {{"Abar", to_json(s.Abar)}, {"Cbar", to_json(s.Cbar)}, {"Bbar1", to_json(s.Bbar1)}, {"Dbar1", to_json(s.Dbar1)},
            {"Gbar", to_json(s.Gbar)},  {"H", to_json(s.H)},      {"U1", to_json(s.U1)},       {"U2", to_json(s.U2)},
            {"Cd", to_json(s.Cd)},      {"C2", to_json(s.C2)}};
  if (s.X0) m["X0"] = vector_to_json(*s.X0);
  j["matrices"] = m;
  if (d.P1.size()) {
    j["gamma"] = d.gamma;
    j["objective"] = d.objective;
    j["Lbar"] = to_json(d.Lbar);
    j["L"] = to_json(d.L);
    j["K1"] = to_json(d.K1);
    j["K2"] = to_json(d.K2);
    j["P1"] = to_json(d.P1);
    j["P2"] = to_json(d.P2);
    j["R1"] = to_json(d.R1);
    j["certificates"] = certificates_json(d.certificates);
  }
  return j;
}

FilterData filter_data_from_result(const json& j) {
  if (!j.contains("Lbar")) throw std::invalid_argument("result: no gain 'Lbar' (the synthesis did not produce one)");
  if (!j.contains("matrices") || !j.contains("dimensions")) throw std::invalid_argument("result: 'matrices' or 'dimensions' missing");
  const json& m = j.at("matrices");
  const auto& dims = j.at("dimensions");
  const int nx = dims.at("nx").get<int>(), nw = dims.at("nw").get<int>(), nf = dims.at("nf").get<int>();
  const Matrix Abar = get_matrix(m, "Abar"), Cbar = get_matrix(m, "Cbar"), Gbar = get_matrix(m, "Gbar");
  const int N = nx + nw + nf;
  if (Abar.rows() != N || Abar.cols() != N || Cbar.cols() != N || Gbar.rows() != N)
    throw std::invalid_argument("result: Abar, Cbar, Gbar do not match the dimensions nx + nw + nf = " + std::to_string(N));
  FilterData f;
  synthesis::Plant& p = f.plant;
  p.A = Abar.block(0, 0, nx, nx), p.B = Abar.block(0, nx, nx, nw), p.Bf = Abar.block(0, nx + nw, nx, nf);
  p.W = Abar.block(nx, nx, nw, nw);
  p.C = Cbar.leftCols(nx), p.D = Cbar.middleCols(nx, nw), p.Df = Cbar.rightCols(nf);
  p.G = Gbar.topRows(nx), p.H = get_matrix(m, "H");
  p.E = Matrix(nw, 0), p.B1 = Matrix(nx, 0), p.D1 = Matrix(Cbar.rows(), 0);
  p.U1 = Matrix(p.G.cols(), nx), p.U2 = Matrix(p.H.cols(), nx);
  p.Cd = Matrix(0, N), p.C2 = Matrix(0, N);
  f.Lbar = get_matrix(j, "Lbar");
  if (j.contains("nonlinearity")) {
    const json& nl = j.at("nonlinearity");
    try {
      f.g_text = nl.value("g", std::vector<std::string>{});
      f.h_text = nl.value("h", std::vector<std::string>{});
      f.constants = nl.value("constants", std::map<std::string, double>{});
    } catch (const json::exception& e) {
      throw std::invalid_argument(std::string("result: 'nonlinearity' is malformed: ") + e.what());
    }
    if (Eigen::Index(f.g_text.size()) != p.G.cols() || Eigen::Index(f.h_text.size()) != p.H.cols())
      throw std::invalid_argument("result: 'nonlinearity' must give " + std::to_string(p.G.cols()) + " expressions g and " +
                                  std::to_string(p.H.cols()) + " expressions h (the columns of G and H), found " +
                                  std::to_string(f.g_text.size()) + " and " + std::to_string(f.h_text.size()));
    try {
      f.g = synthesis::compile_vector_function(f.g_text, nx, f.constants);
      f.h = synthesis::compile_vector_function(f.h_text, nx, f.constants);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("result: nonlinearity: ") + e.what());
    }
  }
  if (j.contains("labels")) {
    const json& l = j.at("labels");
    auto block = [&](const char* key, std::string* name, std::vector<std::string>* entries) {
      if (!l.contains(key)) return;
      try {
        *name = l.at(key).value("block", *name);
        *entries = l.at(key).value("entries", std::vector<std::string>{});
      } catch (const json::exception& e) {
        throw std::invalid_argument(std::string("result: 'labels.") + key + "' is malformed: " + e.what());
      }
    };
    block("state", &f.labels.state_block, &f.labels.state);
    block("disturbance", &f.labels.disturbance_block, &f.labels.disturbance);
    block("fault", &f.labels.fault_block, &f.labels.fault);
  }
  return f;
}

void add_synth_commands(CLI::App& app, int* exit_code) {
  struct Args {
    std::string problem, json, out, setting, result;
    double theta = -1, alpha = 0, lambda1 = 0, lambda2 = 0, time_limit = 600;
    int verbosity = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* synth = app.add_subcommand("synth", "Theorem 1: synthesise the ADFT filter gain for a YAML problem file");
  synth->add_option("problem", args->problem, "YAML problem file")->required()->check(CLI::ExistingFile);
  synth->add_option("--json", args->json, "Result JSON (written atomically)")->required();
  synth->add_option("--setting", args->setting, "Supply rate preset: hinf, passive or dissipative");
  synth->add_option("--theta", args->theta, "Parameter of the dissipative family, in [0, 1]");
  synth->add_option("--alpha", args->alpha, "Tuning scalar alpha (> 0)")->check(CLI::PositiveNumber);
  synth->add_option("--lambda1", args->lambda1, "lambda1 (> 0)")->check(CLI::PositiveNumber);
  synth->add_option("--lambda2", args->lambda2, "lambda2 (> 0)")->check(CLI::PositiveNumber);
  synth->add_option("--time-limit", args->time_limit, "Solver time limit, s")->check(CLI::PositiveNumber);
  synth->add_option("-v,--verbosity", args->verbosity, "Solver log level");
  synth->callback([args, exit_code] {
    synthesis::ProblemFile pf = synthesis::read_problem_file(args->problem);
    auto& o = pf.options;
    if (!args->setting.empty() || args->theta >= 0) {
      const auto sys0 = synthesis::augment(pf.plant);
      o.supply = synthesis::make_supply_rate(args->setting.empty() ? std::string("dissipative") : args->setting,
                                             args->theta >= 0 ? args->theta : 1.0, int(sys0.Cd.rows()), int(sys0.Bbar1.cols()));
    }
    if (args->alpha > 0) o.alpha = args->alpha;
    if (args->lambda1 > 0) o.lambda1 = args->lambda1;
    if (args->lambda2 > 0) o.lambda2 = args->lambda2;
    const synthesis::AugmentedSystem sys = synthesis::augment(pf.plant);
    synthesis::Design d = synthesis::synthesize(sys, o, make_solver(args->verbosity, args->time_limit));
    json j = design_to_json(d, sys, o, pf.path, pf.sha256);
    add_problem_context(j, pf);
    if (d.P1.size() && pf.g && pf.region_lower.size()) {
      const double rg = synthesis::lipschitz_ratio(pf.g, pf.plant.U1, pf.region_lower, pf.region_upper, 20000, 1);
      const double rh = synthesis::lipschitz_ratio(pf.h, pf.plant.U2, pf.region_lower, pf.region_upper, 20000, 1);
      j["certificates"]["lipschitz"] = {{"g_ratio", rg}, {"h_ratio", rh}, {"samples", 20000}, {"passed", rg <= 1.0 && rh <= 1.0}};
    }
    write_file_atomically(args->json, j.dump(2) + "\n");
    std::printf("status: %s%s\n", j["status"].get<std::string>().c_str(), d.feasible && !d.is_success() ? " (strictly feasible point, optimality uncertified)" : "");
    std::printf("message: %s\n", d.message.c_str());
    if (d.P1.size()) {
      std::printf("gamma: %.9e\nobjective: %.9e\ncertificates: %s\nslowest closed-loop pole: %.6e 1/s\n", d.gamma, d.objective,
                  d.certificates.passed ? "passed" : "FAILED", d.certificates.slowest_pole);
    }
    *exit_code = d.is_usable() ? 0 : (d.status == synthesis::SolutionStatus::kInfeasible ? 1 : 3);
  });

  struct SearchArgs {
    std::string problem, json, algorithm = "neldermead";
    int max_evaluations = 60;
    double alpha_min = 1e-2, alpha_max = 1e2, lambda_min = 1e-4, lambda_max = 10, time_limit = 600;
    bool separate_lambdas = false, warm = false;
  };
  auto sa = std::make_shared<SearchArgs>();
  CLI::App* search = app.add_subcommand("search", "NLopt search over alpha and lambda minimising the problem's objective");
  search->add_option("problem", sa->problem, "YAML problem file")->required()->check(CLI::ExistingFile);
  search->add_option("--json", sa->json, "Result JSON: the best design (as synth writes it) plus the evaluation log")->required();
  search->add_option("--algorithm", sa->algorithm, "neldermead (default), sbplx, bobyqa, cobyla; direct or crs for a global search");
  search->add_option("--max-evaluations", sa->max_evaluations, "Solves at most")->check(CLI::PositiveNumber);
  search->add_option("--alpha-min", sa->alpha_min)->check(CLI::PositiveNumber);
  search->add_option("--alpha-max", sa->alpha_max)->check(CLI::PositiveNumber);
  search->add_option("--lambda-min", sa->lambda_min)->check(CLI::PositiveNumber);
  search->add_option("--lambda-max", sa->lambda_max)->check(CLI::PositiveNumber);
  search->add_flag("--separate-lambdas", sa->separate_lambdas, "Search lambda1 and lambda2 separately (default: equal)");
  search->add_flag("--warm", sa->warm, "Start each solve from the last usable design's interior point (default: from scratch)");
  search->add_option("--time-limit", sa->time_limit, "Solver time limit per solve, s")->check(CLI::PositiveNumber);
  search->callback([sa, exit_code] {
    const synthesis::ProblemFile pf = synthesis::read_problem_file(sa->problem);
    synthesis::SearchOptions so;
    so.algorithm = sa->algorithm, so.max_evaluations = sa->max_evaluations;
    so.alpha_min = sa->alpha_min, so.alpha_max = sa->alpha_max, so.lambda_min = sa->lambda_min, so.lambda_max = sa->lambda_max;
    so.equal_lambdas = !sa->separate_lambdas;
    so.warm_start = sa->warm;
    const synthesis::AugmentedSystem sys = synthesis::augment(pf.plant);
    const synthesis::SearchResult r = synthesis::search_design(sys, pf.options, so, make_solver(0, sa->time_limit));
    synthesis::DesignOptions o = pf.options;
    o.alpha = r.alpha, o.lambda1 = r.lambda1, o.lambda2 = r.lambda2;
    json j = r.found ? design_to_json(r.best, sys, o, pf.path, pf.sha256) : json{{"status", "not-found"}};
    if (r.found) add_problem_context(j, pf);
    json log = json::array();
    for (const auto& e : r.log)
      log.push_back({{"alpha", e.alpha}, {"lambda1", e.lambda1}, {"lambda2", e.lambda2}, {"status", e.status}, {"usable", e.usable},
                     {"objective", e.objective}, {"seconds", e.seconds}, {"iterations", e.iterations}, {"warm_started", e.warm_started}});
    j["search"] = {{"algorithm", r.algorithm}, {"stop_reason", r.stop_reason}, {"evaluations", r.log.size()}, {"log", log}};
    write_file_atomically(sa->json, j.dump(2) + "\n");
    std::printf("search: %zu solves, %s\n", r.log.size(), r.stop_reason.c_str());
    if (r.found)
      std::printf("best: alpha %.6g lambda1 %.6g lambda2 %.6g objective %.9e (%s)\n", r.alpha, r.lambda1, r.lambda2, r.best.objective,
                  synthesis::to_string(r.best.status).c_str());
    else
      std::printf("no usable design in the box\n");
    *exit_code = r.found ? 0 : 1;
  });

  CLI::App* exp = app.add_subcommand("export-sdpa", "Write LMI (29) of a YAML problem as an SDPA sparse file (solver units)");
  exp->add_option("problem", args->problem, "YAML problem file")->required()->check(CLI::ExistingFile);
  exp->add_option("out", args->out, "Output .dat-s file")->required();
  exp->callback([args, exit_code] {
    const synthesis::ProblemFile pf = synthesis::read_problem_file(args->problem);
    const auto dp = synthesis::build_design_program(synthesis::augment(pf.plant), pf.options);
    synthesis::write_sdpa_file(dp.theorem->program.canonicalize(), args->out);
    std::printf("wrote %s\n", args->out.c_str());
    *exit_code = 0;
  });

  CLI::App* cert = app.add_subcommand("certify", "Re-check a result JSON from its own matrices (no solver involved)");
  cert->add_option("result", args->result, "Result JSON written by synth")->required()->check(CLI::ExistingFile);
  cert->callback([args, exit_code] {
    const json j = read_json_file(args->result);
    if (!j.contains("Lbar")) throw std::invalid_argument(args->result + ": no gain 'Lbar' (the synthesis did not produce one)");
    const json& m = j.at("matrices");
    synthesis::AugmentedSystem s;
    s.Abar = get_matrix(m, "Abar"), s.Cbar = get_matrix(m, "Cbar"), s.Bbar1 = get_matrix(m, "Bbar1");
    s.Dbar1 = get_matrix(m, "Dbar1"), s.Gbar = get_matrix(m, "Gbar"), s.H = get_matrix(m, "H");
    s.U1 = get_matrix(m, "U1"), s.U2 = get_matrix(m, "U2"), s.Cd = get_matrix(m, "Cd"), s.C2 = get_matrix(m, "C2");
    s.Ebar = Matrix::Zero(s.Abar.rows(), 0);  // the noise input does not enter (29) or the certificates
    if (m.contains("X0")) {
      const Matrix x = matrix_from_json(json::array({m.at("X0")}), "X0");
      s.X0 = synthesis::Vector(x.row(0).transpose());
    }
    const auto& dims = j.at("dimensions");
    s.nx = dims.at("nx").get<int>(), s.nw = dims.at("nw").get<int>(), s.nf = dims.at("nf").get<int>();
    synthesis::SupplyRate sr;
    sr.setting = j.at("setting").at("name").get<std::string>();
    sr.Q = get_matrix(j.at("setting"), "Q"), sr.S = get_matrix(j.at("setting"), "S");
    sr.R0 = get_matrix(j.at("setting"), "R0"), sr.Rg = get_matrix(j.at("setting"), "Rg");
    synthesis::DesignOptions o;
    o.alpha = get_number(j, "alpha");
    o.decay_rate = get_number(j, "decay_rate");
    const synthesis::Certificates c =
        synthesis::certify(s, o, sr, get_matrix(j, "Lbar"), get_matrix(j, "P1"), get_matrix(j, "P2"), get_matrix(j, "R1"),
                           get_number(j, "gamma"), get_number(j, "lambda1"), get_number(j, "lambda2"));
    std::printf("closed loop: %s (slowest pole %.6e 1/s)\n", c.stable ? "stable" : "NOT stable", c.slowest_pole);
    std::printf("LMI (29): Jacobi-scaled lambda_max %.3e (%s)\n", c.lmi_max_eigenvalue, c.lmi_max_eigenvalue < 0 ? "negative definite" : "NOT negative definite");
    std::printf("H-infinity norm^2 %.6e vs gamma %.6e (%s)\n", c.hinf_squared, get_number(j, "gamma"), c.hinf_within_gamma ? "within" : "above");
    std::printf("dissipativity: min eigenvalue %.3e over %d frequencies (%s)\n", c.dissipativity.min_eigenvalue, c.dissipativity.frequencies,
                c.dissipativity.passed ? "passed" : "FAILED");
    std::printf("guaranteed cost: J2 %.6e <= %.6e (%s)\n", c.j2, c.cost_bound, c.j2_within_bound ? "yes" : "NO");
    std::printf("certificates: %s\n", c.passed ? "passed" : "FAILED");
    *exit_code = c.passed ? 0 : 1;
  });
}

}  // namespace filtersynth::cli
