#include "filtersynth/io/result_json.hpp"

#include "filtersynth/io/regions_h2_json.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace filtersynth::io {
namespace {
// JSON has no infinity: unbounded values are written as null.
nlohmann::json number(double v) {
  return std::isfinite(v) && std::abs(v) < 1e299 ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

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
  j["objective"] = number(r.objective);
  j["dual_bound"] = number(r.dual_bound);
  j["suboptimality"] = number(r.suboptimality);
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
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& h : r.history) {
    hist.push_back({{"phase", h.phase},
                    {"t", h.t},
                    {"objective", h.objective},
                    {"gap_bound", number(h.gap_bound)},
                    {"inner_iterations", h.inner_iterations}});
  }
  j["history"] = hist;
  return j;
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
}

using nlohmann::json;
using synthesis::Matrix;

Matrix matrix_from_json(const json& j, const std::string& name) {
  if (!j.is_array())
    throw std::invalid_argument("result: '" + name + "' must be a matrix (list of rows)");
  if (j.empty()) return Matrix(0, 0);
  const size_t cols = j[0].is_array() ? j[0].size() : 0;
  Matrix M(Eigen::Index(j.size()), Eigen::Index(cols));
  for (size_t r = 0; r < j.size(); ++r) {
    if (!j[r].is_array() || j[r].size() != cols)
      throw std::invalid_argument("result: '" + name + "' row " + std::to_string(r + 1) +
                                  " must have " + std::to_string(cols) + " numbers");
    for (size_t c = 0; c < cols; ++c) {
      if (!j[r][c].is_number())
        throw std::invalid_argument("result: '" + name + "' has a non-number entry");
      M(Eigen::Index(r), Eigen::Index(c)) = j[r][c].get<double>();
    }
  }
  return M;
}

Matrix get_matrix(const json& j, const char* name) {
  if (!j.contains(name))
    throw std::invalid_argument(std::string("result: matrix '") + name + "' missing");
  return matrix_from_json(j.at(name), name);
}

double get_number(const json& j, const char* name) {
  if (!j.contains(name) || !j.at(name).is_number())
    throw std::invalid_argument(std::string("result: number '") + name + "' missing");
  return j.at(name).get<double>();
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
        {"peak_frequency", c.hinf.peak_frequency},
        {"within_gamma", c.hinf_within_gamma},
        {"method", "Bruinsma-Steinbuch Hamiltonian bisection"}}},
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
  if (o.units.state.size() || o.units.output.size())
    j["units"] = {{"state", vector_to_json(o.units.state)},
                  {"output", vector_to_json(o.units.output)}};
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
    j["P2"] = to_json(d.P2);
    j["R1"] = to_json(d.R1);
    j["certificates"] = certificates_json(d.certificates);
    if (d.certificates.h2.enabled) j["h2_bound"] = d.h2_bound;
  }
  add_regions_h2_json(j, d, o);
  return j;
}

FilterData filter_data_from_result(const json& j) {
  if (!j.contains("Lbar"))
    throw std::invalid_argument("result: no gain 'Lbar' (the synthesis did not produce one)");
  if (!j.contains("matrices") || !j.contains("dimensions"))
    throw std::invalid_argument("result: 'matrices' or 'dimensions' missing");
  const json& m = j.at("matrices");
  const auto& dims = j.at("dimensions");
  const int nx = dims.at("nx").get<int>(), nw = dims.at("nw").get<int>(),
            nf = dims.at("nf").get<int>();
  const Matrix Abar = get_matrix(m, "Abar"), Cbar = get_matrix(m, "Cbar"),
               Gbar = get_matrix(m, "Gbar");
  const int N = nx + nw + nf;
  if (Abar.rows() != N || Abar.cols() != N || Cbar.cols() != N || Gbar.rows() != N)
    throw std::invalid_argument(
        "result: Abar, Cbar, Gbar do not match the dimensions nx + nw + nf = " + std::to_string(N));
  FilterData f;
  synthesis::Plant& p = f.plant;
  p.A = Abar.block(0, 0, nx, nx), p.B = Abar.block(0, nx, nx, nw),
  p.Bf = Abar.block(0, nx + nw, nx, nf);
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
      throw std::invalid_argument(
          "result: 'nonlinearity' must give " + std::to_string(p.G.cols()) + " expressions g and " +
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
        throw std::invalid_argument(std::string("result: 'labels.") + key +
                                    "' is malformed: " + e.what());
      }
    };
    block("state", &f.labels.state_block, &f.labels.state);
    block("disturbance", &f.labels.disturbance_block, &f.labels.disturbance);
    block("fault", &f.labels.fault_block, &f.labels.fault);
  }
  return f;
}

}  // namespace filtersynth::io
