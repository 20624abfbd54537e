#include "filtersynth/io/result_json.hpp"

#include "filtersynth/io/regions_h2_json.hpp"
#include "filtersynth/theorem1/conditioning.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace filtersynth::io {
nlohmann::json json_number(double v) {
  return std::isfinite(v) && std::abs(v) < 1e299 ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json vector_to_json(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json to_json(const synthesis::SdpResult& r) {
  nlohmann::json j;
  j["status"] = synthesis::to_string(r.status);
  j["message"] = r.message;
  j["objective"] = json_number(r.objective);
  j["dual_bound"] = json_number(r.dual_bound);
  j["suboptimality"] = json_number(r.suboptimality);
  j["x"] = vector_to_json(r.x);
  j["iterations"] = r.iterations;
  j["seconds"] = r.seconds;
  nlohmann::json margins = nlohmann::json::array();
  for (const auto& m : r.margins) {
    margins.push_back({{"name", m.name},
                       {"max_eigenvalue", m.max_eigenvalue},
                       {"rounding", m.rounding},
                       {"binding_block", m.binding_block}});
  }
  j["margins"] = margins;
  j["presolve"] = r.presolve;
  if (!r.farkas.empty()) {
    nlohmann::json blocks = nlohmann::json::array();
    for (const auto& y : r.farkas) blocks.push_back(to_json(y));
    const auto& f = r.farkas_check;
    j["farkas"] = {{"passed", f.passed},
                   {"trace_Y_F0", f.value},
                   {"residual", f.residual},
                   {"proven_radius", json_number(f.proven_radius)},
                   {"min_eigenvalue_before_clipping", f.min_eigenvalue},
                   {"Y", blocks}};
  }
  return j;
}

using nlohmann::json;
using synthesis::InputLimits;
using synthesis::Matrix;
using synthesis::quoted_token;

namespace {

// What a JSON value is, for "..., X found".
std::string kind_of(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_object()) return "an object";
  if (j.is_array()) return "a list of " + std::to_string(j.size());
  if (j.is_string()) return "the string " + quoted_token(j.get_ref<const std::string&>());
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  return "the number " + quoted_token(j.dump());
}

std::string shape(long rows, long cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// A library message without its "[json.exception.type_error.302] " prefix.
std::string json_message(const json::exception& e) {
  const std::string w = e.what();
  const size_t b = w.find("] ");
  return w.rfind("[json.exception", 0) == 0 && b != std::string::npos ? w.substr(b + 2) : w;
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& source,
                     const InputLimits& limits) {
  // Depth, size and duplicate keys are checked while parsing, before the values are kept.
  long values = 0;
  std::vector<std::vector<std::string>> keys;  // keys of each open object
  const json::parser_callback_t check = [&](int depth, json::parse_event_t event, json& parsed) {
    if (depth > limits.max_nesting_depth)
      throw std::invalid_argument(source + ": " +
                                  InputLimits::exceeded("max_nesting_depth",
                                                        limits.max_nesting_depth, "nesting depth",
                                                        depth));
    if (++values > limits.max_nodes)
      throw std::invalid_argument(source + ": " +
                                  InputLimits::exceeded("max_nodes", limits.max_nodes,
                                                        "the JSON values number more than",
                                                        limits.max_nodes));
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.empty()) {
      const std::string& k = parsed.get_ref<const std::string&>();
      for (const auto& seen : keys.back())
        if (seen == k)
          throw std::invalid_argument(source + ": " + quoted_token(k) +
                                      ": each key once expected, a duplicate key found");
      keys.back().push_back(k);
    }
    return true;
  };
  try {
    return json::parse(text, check);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const json::out_of_range& e) {
    // A number beyond double's range ("1e400"): found by tests/fuzz/result_json.
    throw std::invalid_argument(source + ": a finite number expected, " +
                                quoted_token(json_message(e)) + " found");
  } catch (const json::parse_error& e) {
    const size_t at = std::min(text.size(), size_t(e.byte > 0 ? e.byte - 1 : 0));
    const long line = 1 + std::count(text.begin(), text.begin() + long(at), '\n');
    std::string what = e.what();
    const size_t colon = what.find(": ", what.find("parse error"));
    what = colon == std::string::npos ? what : what.substr(colon + 2);
    const size_t last = what.find("; last read");
    if (last != std::string::npos) what = what.substr(0, last);
    throw std::invalid_argument(
        source + ":" + std::to_string(line) + ": valid JSON expected, " +
        (text.empty() ? std::string("an empty file found")
                      : what.substr(0, 160) + " (near " + quoted_token(text.substr(at, 20)) + ")"));
  } catch (const json::exception& e) {
    throw std::invalid_argument(source + ": valid JSON expected, " + quoted_token(json_message(e)) +
                                " found");
  }
}

json read_json_file(const std::string& path, const InputLimits& limits) {
  return parse_json_text(synthesis::read_input_file(path, limits), path, limits);
}

Matrix matrix_from_json(const json& j, const std::string& name, const InputLimits& limits) {
  if (!j.is_array())
    throw std::invalid_argument(name + ": a matrix (list of rows) expected, " + kind_of(j) +
                                " found");
  if (j.empty()) return Matrix(0, 0);
  const size_t cols = j[0].is_array() ? j[0].size() : 0;
  const long big = long(std::max(j.size(), cols));
  if (big > limits.max_matrix_size)
    throw std::invalid_argument(
        name + ": " +
        InputLimits::exceeded("max_matrix_size", limits.max_matrix_size, "a dimension", big));
  Matrix M(Eigen::Index(j.size()), Eigen::Index(cols));
  for (size_t r = 0; r < j.size(); ++r) {
    if (!j[r].is_array() || j[r].size() != cols)
      throw std::invalid_argument(name + ": row " + std::to_string(r + 1) + ": " +
                                  std::to_string(cols) + " numbers expected, " + kind_of(j[r]) +
                                  " found");
    for (size_t c = 0; c < cols; ++c) {
      if (!j[r][c].is_number() || !std::isfinite(j[r][c].get<double>()))
        throw std::invalid_argument(name + ": row " + std::to_string(r + 1) + ", column " +
                                    std::to_string(c + 1) + ": a finite number expected, " +
                                    kind_of(j[r][c]) + " found");
      M(Eigen::Index(r), Eigen::Index(c)) = j[r][c].get<double>();
    }
  }
  return M;
}

Matrix get_matrix(const json& j, const char* name, long rows, long cols) {
  if (!j.is_object() || !j.contains(name))
    throw std::invalid_argument(std::string(name) + ": a matrix expected, nothing found");
  Matrix M = matrix_from_json(j.at(name), name);
  // [] reads as 0 x 0; it stands for any empty shape (also "no rows of the expected width").
  if (M.size() == 0 && (rows <= 0 || cols <= 0))
    return Matrix(rows < 0 ? 0 : rows, cols < 0 ? 0 : cols);
  if ((rows >= 0 && M.rows() != rows) || (cols >= 0 && M.cols() != cols))
    throw std::invalid_argument(std::string(name) + ": a " +
                                shape(rows < 0 ? M.rows() : rows, cols < 0 ? M.cols() : cols) +
                                " matrix expected, " + shape(M.rows(), M.cols()) + " found");
  return M;
}

double get_number(const json& j, const char* name) {
  if (!j.is_object() || !j.contains(name) || !j.at(name).is_number() ||
      !std::isfinite(j.at(name).get<double>()))
    throw std::invalid_argument(
        std::string(name) + ": a finite number expected, " +
        (j.is_object() && j.contains(name) ? kind_of(j.at(name)) : std::string("nothing")) +
        " found");
  return j.at(name).get<double>();
}

namespace {

// A dimension count: an integer in 0..limits.max_matrix_size.
int dimension(const json& dims, const char* name, const InputLimits& limits) {
  const std::string key = std::string("dimensions.") + name;
  if (!dims.is_object() || !dims.contains(name) || !dims.at(name).is_number_integer())
    throw std::invalid_argument(key + ": an integer expected, " +
                                (dims.is_object() && dims.contains(name) ? kind_of(dims.at(name))
                                                                         : std::string("nothing")) +
                                " found");
  const long v = dims.at(name).get<long>();
  if (v < 0 || v > limits.max_matrix_size)
    throw std::invalid_argument(key + ": an integer in 0.." +
                                std::to_string(limits.max_matrix_size) + " expected, " +
                                std::to_string(v) + " found");
  return int(v);
}

const json& member(const json& j, const char* name, const char* what) {
  if (!j.is_object() || !j.contains(name))
    throw std::invalid_argument(std::string(name) + ": " + what + " expected, nothing found");
  return j.at(name);
}

}  // namespace

CertifyInput certify_input_from_result(const json& j, const InputLimits& limits) {
  if (!j.is_object())
    throw std::invalid_argument("a result object expected, " + kind_of(j) + " found");
  if (!j.contains("Lbar"))
    throw std::invalid_argument(
        "Lbar: a gain expected, nothing found (the synthesis did not "
        "produce one)");
  const json& m = member(j, "matrices", "an object of matrices");
  const json& dims = member(j, "dimensions", "an object {nx, nw, nf}");
  CertifyInput in;
  synthesis::AugmentedSystem& s = in.system;
  s.nx = dimension(dims, "nx", limits), s.nw = dimension(dims, "nw", limits),
  s.nf = dimension(dims, "nf", limits);
  if (s.nx < 1) throw std::invalid_argument("dimensions.nx: at least 1 expected, 0 found");
  const long N = long(s.nx) + s.nw + s.nf;
  s.Abar = get_matrix(m, "Abar", N, N);
  s.Cbar = get_matrix(m, "Cbar", -1, N);
  const long p = s.Cbar.rows();
  if (p < 1) throw std::invalid_argument("Cbar: at least one row (an output) expected, 0 found");
  s.Bbar1 = get_matrix(m, "Bbar1", N, -1);
  const long nd = s.Bbar1.cols();
  s.Dbar1 = get_matrix(m, "Dbar1", p, nd);
  s.Gbar = get_matrix(m, "Gbar", N, -1);
  s.H = get_matrix(m, "H", p, -1);
  s.U1 = get_matrix(m, "U1", s.Gbar.cols(), N);
  s.U2 = get_matrix(m, "U2", s.H.cols(), N);
  s.Cd = get_matrix(m, "Cd", -1, N);
  s.C2 = get_matrix(m, "C2", -1, N);
  s.Ebar = Matrix::Zero(N, 0);  // the noise input does not enter (29) or the certificates
  if (m.contains("X0")) {
    const Matrix x = matrix_from_json(json::array({m.at("X0")}), "X0", limits);
    if (x.cols() != N)
      throw std::invalid_argument("X0: " + std::to_string(N) + " entries expected, " +
                                  std::to_string(x.cols()) + " found");
    s.X0 = synthesis::Vector(x.row(0).transpose());
  }
  const json& setting = member(j, "setting", "an object {name, Q, S, R0, Rg}");
  const json& name = member(setting, "name", "a setting name");
  if (!name.is_string())
    throw std::invalid_argument("setting.name: a string expected, " + kind_of(name) + " found");
  in.supply.setting = name.get<std::string>();
  const long nz = s.Cd.rows();
  in.supply.Q = get_matrix(setting, "Q", nz, nz), in.supply.S = get_matrix(setting, "S", nz, nd);
  in.supply.R0 = get_matrix(setting, "R0", nd, nd),
  in.supply.Rg = get_matrix(setting, "Rg", nd, nd);
  in.options.alpha = get_number(j, "alpha");
  in.options.decay_rate = get_number(j, "decay_rate");
  in.Lbar = get_matrix(j, "Lbar", N, p);
  in.P1 = get_matrix(j, "P1", N, N), in.P2 = get_matrix(j, "P2", N, N);
  in.R1 = get_matrix(j, "R1", N, p);
  in.gamma = get_number(j, "gamma");
  in.lambda1 = get_number(j, "lambda1"), in.lambda2 = get_number(j, "lambda2");
  if (!(in.options.alpha > 0) || !(in.lambda1 > 0) || !(in.lambda2 > 0) || !(in.gamma >= 0) ||
      !(in.options.decay_rate >= 0))
    throw std::invalid_argument(
        "alpha, lambda1, lambda2 > 0 and gamma, decay_rate >= 0 expected, alpha " +
        std::to_string(in.options.alpha) + ", lambda1 " + std::to_string(in.lambda1) +
        ", lambda2 " + std::to_string(in.lambda2) + ", gamma " + std::to_string(in.gamma) +
        ", decay_rate " + std::to_string(in.options.decay_rate) + " found");
  return in;
}

json certificates_json(const synthesis::Certificates& c) {
  json poles = json::array();
  for (Eigen::Index i = 0; i < c.poles_real.size(); ++i)
    poles.push_back({c.poles_real[i], c.poles_imag[i]});
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {
      {"passed", c.passed},
      {"closed_loop", {{"stable", c.stable}, {"slowest_pole", c.slowest_pole}, {"poles", poles}}},
      {"hinf",
       {{"norm", num(c.hinf.value)},
        {"squared", num(c.hinf_squared)},
        {"peak_frequency", num(c.hinf.peak_frequency)},
        {"within_gamma", c.hinf_within_gamma},
        {"method", "SLICOT AB13DD (Bruinsma-Steinbuch)"}}},
      {"dissipativity",
       {{"min_eigenvalue", c.dissipativity.min_eigenvalue},
        {"at_frequency", c.dissipativity.at_frequency},
        {"frequencies", c.dissipativity.frequencies},
        {"passed", c.dissipativity.passed}}},
      {"guaranteed_cost",
       {{"j2", num(c.j2)}, {"bound", c.cost_bound}, {"within_bound", c.j2_within_bound}}},
      {"settling_time", c.settling_time},
      {"gain_norm", c.gain_norm},
      {"lmi29",
       {{"max_eigenvalue_jacobi_scaled", c.lmi_max_eigenvalue}, {"condition", c.lmi_condition}}}};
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

json design_to_json(const synthesis::Design& d, const synthesis::AugmentedSystem& s,
                    const synthesis::DesignOptions& o, const std::string& path,
                    const std::string& sha) {
  json j;
  j["status"] = synthesis::to_string(d.status);
  j["message"] = d.message;
  j["presolve"] = d.presolve;
  j["feasible_point"] = d.feasible;
  j["usable"] = d.is_usable();
  j["problem"] = {{"path", path}, {"sha256", sha}};
  j["setting"] = {{"name", d.supply.setting},   {"theta", d.supply.theta},
                  {"Q", to_json(d.supply.Q)},   {"S", to_json(d.supply.S)},
                  {"R0", to_json(d.supply.R0)}, {"Rg", to_json(d.supply.Rg)},
                  {"R", "R0 + gamma Rg"}};
  j["alpha"] = o.alpha;
  j["lambda1"] = d.P1.size() ? d.lambda1 : o.lambda1;
  j["lambda2"] = d.P1.size() ? d.lambda2 : o.lambda2;
  j["decay_rate"] = o.decay_rate;
  j["objective_type"] = synthesis::to_string(o.objective);
  j["iterations"] = d.iterations;
  j["seconds"] = d.seconds;
  j["dimensions"] = {{"nx", s.nx}, {"nw", s.nw}, {"nf", s.nf}};
  // The solver's units (balanced, docs/theorem1.md), which certify then uses as they are.
  const synthesis::Units& u = d.units.state.size() ? d.units : o.units;
  if (u.state.size() || u.output.size())
    j["units"] = {{"state", vector_to_json(u.state)}, {"output", vector_to_json(u.output)}};
  json m = {{"Abar", to_json(s.Abar)},   {"Cbar", to_json(s.Cbar)}, {"Bbar1", to_json(s.Bbar1)},
            {"Dbar1", to_json(s.Dbar1)}, {"Gbar", to_json(s.Gbar)}, {"H", to_json(s.H)},
            {"U1", to_json(s.U1)},       {"U2", to_json(s.U2)},     {"Cd", to_json(s.Cd)},
            {"C2", to_json(s.C2)}};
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
    // lambda_max / lambda_min of P1 in the user's units; null when a double-precision eigensolver
    // finds it indefinite (docs/theorem1.md, "A well-conditioned P1").
    const double cond = synthesis::condition_number(d.P1);
    j["P1_condition"] = std::isfinite(cond) ? json(cond) : json(nullptr);
    j["P2"] = to_json(d.P2);
    j["R1"] = to_json(d.R1);
    j["certificates"] = certificates_json(d.certificates);
    if (d.certificates.h2.enabled) j["h2_bound"] = d.h2_bound;
  }
  add_regions_h2_json(j, d, o);
  return j;
}

FilterData filter_data_from_result(const json& j, const InputLimits& limits) {
  if (!j.is_object())
    throw std::invalid_argument("a result object expected, " + kind_of(j) + " found");
  if (!j.contains("Lbar"))
    throw std::invalid_argument(
        "Lbar: a gain expected, nothing found (the synthesis did not produce one)");
  const json& m = member(j, "matrices", "an object of matrices");
  const json& dims = member(j, "dimensions", "an object {nx, nw, nf}");
  const int nx = dimension(dims, "nx", limits), nw = dimension(dims, "nw", limits),
            nf = dimension(dims, "nf", limits);
  if (nx < 1) throw std::invalid_argument("dimensions.nx: at least 1 expected, 0 found");
  const int N = nx + nw + nf;
  const Matrix Abar = get_matrix(m, "Abar", N, N), Cbar = get_matrix(m, "Cbar", -1, N),
               Gbar = get_matrix(m, "Gbar", N, -1);
  if (Cbar.rows() < 1)
    throw std::invalid_argument("Cbar: at least one row (an output) expected, 0 found");
  FilterData f;
  synthesis::Plant& p = f.plant;
  p.A = Abar.block(0, 0, nx, nx), p.B = Abar.block(0, nx, nx, nw),
  p.Bf = Abar.block(0, nx + nw, nx, nf);
  p.W = Abar.block(nx, nx, nw, nw);
  p.C = Cbar.leftCols(nx), p.D = Cbar.middleCols(nx, nw), p.Df = Cbar.rightCols(nf);
  p.G = Gbar.topRows(nx), p.H = get_matrix(m, "H", Cbar.rows(), -1);
  p.E = Matrix(nw, 0), p.B1 = Matrix(nx, 0), p.D1 = Matrix(Cbar.rows(), 0);
  p.U1 = Matrix::Zero(p.G.cols(), nx), p.U2 = Matrix::Zero(p.H.cols(), nx);  // unused by filters
  p.Cd = Matrix(0, N), p.C2 = Matrix(0, N);
  f.Lbar = get_matrix(j, "Lbar", N, Cbar.rows());
  if (j.contains("nonlinearity")) {
    const json& nl = j.at("nonlinearity");
    try {
      f.g_text = nl.value("g", std::vector<std::string>{});
      f.h_text = nl.value("h", std::vector<std::string>{});
      f.constants = nl.value("constants", std::map<std::string, double>{});
    } catch (const json::exception& e) {
      throw std::invalid_argument(
          std::string("nonlinearity: lists of expressions g, h and numeric constants expected: ") +
          json_message(e));
    }
    if (Eigen::Index(f.g_text.size()) != p.G.cols() || Eigen::Index(f.h_text.size()) != p.H.cols())
      throw std::invalid_argument(
          "nonlinearity: " + std::to_string(p.G.cols()) + " expressions g and " +
          std::to_string(p.H.cols()) + " expressions h (the columns of G and H), found " +
          std::to_string(f.g_text.size()) + " and " + std::to_string(f.h_text.size()));
    try {
      f.g = synthesis::compile_vector_function(f.g_text, nx, f.constants);
      f.h = synthesis::compile_vector_function(f.h_text, nx, f.constants);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("nonlinearity: ") + e.what());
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
        throw std::invalid_argument(
            std::string("labels.") + key +
            ": {block: NAME, entries: [NAMES]} expected: " + json_message(e));
      }
    };
    block("state", &f.labels.state_block, &f.labels.state);
    block("disturbance", &f.labels.disturbance_block, &f.labels.disturbance);
    block("fault", &f.labels.fault_block, &f.labels.fault);
  }
  return f;
}

}  // namespace filtersynth::io
