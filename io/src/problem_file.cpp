#include "filtersynth/io/problem_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

// ---------- YAML helpers.
struct Ctx {
  std::string file;
  const std::map<std::string, double>* symbols;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(file + ": " + key + ": " + what);
  }
};

double scalar(const YAML::Node& n, const std::string& key, const Ctx& c) {
  if (!n.IsScalar()) c.fail(key, "a number or an expression expected");
  double v = 0.0;
  try {
    v = evaluate_expression(n.as<std::string>(), *c.symbols);
  } catch (const std::invalid_argument& e) {
    c.fail(key, e.what());
  }
  if (!std::isfinite(v)) c.fail(key, "the value is not finite (" + n.as<std::string>() + ")");
  return v;
}

Matrix matrix(const YAML::Node& n, const std::string& key, const Ctx& c);

Vector vector_of(const YAML::Node& n, const std::string& key, const Ctx& c) {
  if (!n.IsSequence()) c.fail(key, "a list expected");
  Vector v(Eigen::Index(n.size()));
  for (size_t i = 0; i < n.size(); ++i)
    v[Eigen::Index(i)] = scalar(n[i], key + "[" + std::to_string(i) + "]", c);
  return v;
}

int count(const YAML::Node& n, const std::string& key, const Ctx& c) {
  const double v = scalar(n, key, c);
  if (v < 0 || v != std::floor(v) || v > 100000) c.fail(key, "a non-negative integer expected");
  return int(v);
}

Matrix matrix(const YAML::Node& n, const std::string& key, const Ctx& c) {
  if (n.IsScalar()) return Matrix::Constant(1, 1, scalar(n, key, c));
  if (n.IsMap()) {
    if (n.size() != 1)
      c.fail(key, "a matrix helper has exactly one key (diag, identity, zeros, blocks, scaled)");
    const std::string h = n.begin()->first.as<std::string>();
    const YAML::Node a = n.begin()->second;  // a copy: the iterator yields a temporary
    if (h == "diag") return vector_of(a, key + ".diag", c).asDiagonal();
    if (h == "identity") {
      const int k = count(a, key + ".identity", c);
      return Matrix::Identity(k, k);
    }
    if (h == "zeros") {
      if (!a.IsSequence() || a.size() != 2) c.fail(key + ".zeros", "[rows, cols] expected");
      return Matrix::Zero(count(a[0], key + ".zeros[0]", c), count(a[1], key + ".zeros[1]", c));
    }
    if (h == "scaled") {
      if (!a.IsSequence() || a.size() != 2) c.fail(key + ".scaled", "[factor, matrix] expected");
      return scalar(a[0], key + ".scaled[0]", c) * matrix(a[1], key + ".scaled[1]", c);
    }
    if (h == "blocks") {
      if (!a.IsSequence() || a.size() == 0)
        c.fail(key + ".blocks", "a list of block rows expected");
      std::vector<Matrix> rows;
      for (size_t r = 0; r < a.size(); ++r) {
        const std::string kr = key + ".blocks[" + std::to_string(r) + "]";
        if (!a[r].IsSequence() || a[r].size() == 0) c.fail(kr, "a list of blocks expected");
        std::vector<Matrix> parts;
        for (size_t q = 0; q < a[r].size(); ++q)
          parts.push_back(matrix(a[r][q], kr + "[" + std::to_string(q) + "]", c));
        Eigen::Index cols = 0;
        for (const auto& m : parts) {
          if (m.rows() != parts[0].rows())
            c.fail(kr, "blocks in one row must have equal heights (" +
                           std::to_string(parts[0].rows()) + " and " + std::to_string(m.rows()) +
                           " found)");
          cols += m.cols();
        }
        Matrix row(parts[0].rows(), cols);
        Eigen::Index off = 0;
        for (const auto& m : parts) row.middleCols(off, m.cols()) = m, off += m.cols();
        rows.push_back(row);
      }
      Eigen::Index total = 0;
      for (const auto& m : rows) {
        if (m.cols() != rows[0].cols())
          c.fail(key + ".blocks", "block rows must have equal widths (" +
                                      std::to_string(rows[0].cols()) + " and " +
                                      std::to_string(m.cols()) + " found)");
        total += m.rows();
      }
      Matrix out(total, rows[0].cols());
      Eigen::Index off = 0;
      for (const auto& m : rows) out.middleRows(off, m.rows()) = m, off += m.rows();
      return out;
    }
    c.fail(key, "unknown matrix helper '" + h + "' (diag, identity, zeros, blocks, scaled)");
  }
  if (!n.IsSequence()) c.fail(key, "a matrix (list of rows) expected");
  if (n.size() == 0) return Matrix(0, 0);
  // A flat list is a column vector; a list of lists is a list of rows.
  if (!n[0].IsSequence()) return vector_of(n, key, c);
  const size_t cols = n[0].size();
  Matrix M(Eigen::Index(n.size()), Eigen::Index(cols));
  for (size_t r = 0; r < n.size(); ++r) {
    const std::string kr = key + " row " + std::to_string(r + 1);
    if (!n[r].IsSequence() || n[r].size() != cols)
      c.fail(key, "row " + std::to_string(r + 1) + " has " +
                      std::to_string(n[r].IsSequence() ? n[r].size() : 0) + " entries, " +
                      std::to_string(cols) + " expected");
    for (size_t q = 0; q < cols; ++q) M(Eigen::Index(r), Eigen::Index(q)) = scalar(n[r][q], kr, c);
  }
  return M;
}

// One LMI region from a mapping {type: ..., ...} (docs/problem_files.md, `region`).
LmiRegion region_of(const YAML::Node& n, const std::string& key, const Ctx& c) {
  if (!n.IsMap() || !n["type"])
    c.fail(key, "a mapping with `type: half_plane | disk | sector | strip | custom` expected");
  const std::string type = n["type"].as<std::string>();
  auto num = [&](const char* k) {
    if (!n[k]) c.fail(key + "." + k, std::string("required for type ") + type);
    return scalar(n[k], key + "." + k, c);
  };
  static const std::map<std::string, std::vector<std::string>> keys = {
      {"half_plane", {"h"}},
      {"disk", {"center", "radius"}},
      {"sector", {"angle"}},
      {"strip", {"h1", "h2"}},
      {"custom", {"L", "M", "interior"}}};
  const auto it = keys.find(type);
  if (it == keys.end())
    c.fail(key + ".type",
           "'" + type + "' is not a region type (half_plane, disk, sector, strip, custom)");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (k != "type" && k != "epsilon" &&
        std::find(it->second.begin(), it->second.end(), k) == it->second.end())
      c.fail(key + "." + k, "unknown key for type " + type);
  }
  LmiRegion r;
  try {
    if (type == "half_plane")
      r = half_plane_region(num("h"));
    else if (type == "disk")
      r = disk_region(num("center"), num("radius"));
    else if (type == "sector")
      r = sector_region(num("angle"));
    else if (type == "strip")
      r = strip_region(num("h1"), num("h2"));
    else
      r = custom_region(matrix(n["L"], key + ".L", c), matrix(n["M"], key + ".M", c),
                        num("interior"));
  } catch (const std::invalid_argument& e) {
    c.fail(key, e.what());
  }
  if (n["epsilon"]) r.epsilon = scalar(n["epsilon"], key + ".epsilon", c);
  return r;
}

// The `h2` mapping: output (Cz), noise inputs (E with e_intensity, plus state_noise), the
// measurement noise intensity, bound, lyapunov, epsilon.
H2Channel h2_of(const YAML::Node& n, const Plant& p, const Ctx& c) {
  if (!n.IsMap() || !n["output"])
    c.fail("h2", "a mapping with at least `output` (the rows of Cz) expected");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    static const char* known[] = {"output", "e_intensity", "state_noise", "measurement_noise",
                                  "bound",  "lyapunov",    "epsilon"};
    if (std::find(std::begin(known), std::end(known), k) == std::end(known))
      c.fail("h2." + k,
             "unknown key (output, e_intensity, state_noise, measurement_noise, bound, lyapunov, "
             "epsilon)");
  }
  const AugmentedSystem s = augment(p);
  const Eigen::Index N = s.Abar.rows(), ne = s.Ebar.cols();
  H2Channel h;
  h.output = matrix(n["output"], "h2.output", c);
  Vector we = Vector::Ones(ne), ws = Vector::Zero(N);
  if (n["e_intensity"]) {
    we = vector_of(n["e_intensity"], "h2.e_intensity", c);
    if (we.size() == 1 && ne != 1) we = Vector::Constant(ne, we[0]);
    if (we.size() != ne)
      c.fail("h2.e_intensity", std::to_string(ne) + " entries (columns of E) or one expected");
  }
  if (n["state_noise"]) {
    ws = vector_of(n["state_noise"], "h2.state_noise", c);
    if (ws.size() != N)
      c.fail("h2.state_noise",
             std::to_string(N) + " intensities expected (one per augmented state)");
  }
  std::vector<Eigen::Index> extra;
  for (Eigen::Index i = 0; i < N; ++i)
    if (ws[i] != 0.0) extra.push_back(i);
  h.noise_input = Matrix::Zero(N, ne + Eigen::Index(extra.size()));
  h.noise_input.leftCols(ne) = s.Ebar;
  Vector w(ne + Eigen::Index(extra.size()));
  w.head(ne) = we;
  for (size_t k = 0; k < extra.size(); ++k)
    h.noise_input(extra[k], ne + Eigen::Index(k)) = 1.0, w[ne + Eigen::Index(k)] = ws[extra[k]];
  h.noise_intensity = w.asDiagonal();
  if (n["measurement_noise"]) {
    const Matrix v = matrix(n["measurement_noise"], "h2.measurement_noise", c);
    h.measurement_intensity =
        (v.cols() == 1 && v.rows() == p.p()) ? Matrix(v.col(0).asDiagonal()) : v;
  }
  if (n["bound"]) h.bound = scalar(n["bound"], "h2.bound", c);
  if (n["epsilon"]) h.epsilon = scalar(n["epsilon"], "h2.epsilon", c);
  if (n["lyapunov"]) {
    const std::string l = n["lyapunov"].as<std::string>();
    if (l != "separate" && l != "common")
      c.fail("h2.lyapunov", "separate or common expected, found '" + l + "'");
    h.common_lyapunov = l == "common";
  }
  try {
    resolve_h2(h, s);
  } catch (const std::invalid_argument& e) {
    c.fail("h2", e.what());
  }
  return h;
}

std::string sha256_hex(const std::string& data);

}  // namespace

ProblemFile read_problem_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the problem file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": not valid YAML: " + std::string(e.what()));
  }
  if (!root.IsMap())
    throw std::invalid_argument(path +
                                ": a YAML mapping with keys plant, supply, tuning, ... expected");
  ProblemFile pf;
  pf.path = path;
  pf.sha256 = sha256_hex(text);
  Ctx c{path, &pf.constants};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    static const char* known[] = {"constants",    "plant",        "supply",     "tuning",
                                  "objective",    "decay_rate",   "gain_bound", "units",
                                  "nonlinearity", "description",  "labels",     "region",
                                  "h2",           "observability"};
    bool ok = false;
    for (const char* q : known) ok = ok || k == q;
    if (!ok)
      c.fail(k,
             "unknown key (known: constants, plant, supply, tuning, objective, decay_rate, "
             "gain_bound, units, nonlinearity, labels, region, h2, observability)");
  }
  // Constants are evaluated in file order, each may use the earlier ones.
  if (root["constants"]) {
    if (!root["constants"].IsMap()) c.fail("constants", "a mapping name: expression expected");
    for (const auto& kv : root["constants"]) {
      const std::string name = kv.first.as<std::string>();
      pf.constants[name] = scalar(kv.second, "constants." + name, c);
    }
  }
  const YAML::Node pl = root["plant"];
  if (!pl || !pl.IsMap()) c.fail("plant", "missing (a mapping with A, C, ... expected)");
  Plant& p = pf.plant;
  auto get = [&](const char* name, bool required) -> Matrix {
    if (!pl[name]) {
      if (required) c.fail(std::string("plant.") + name, "missing");
      return Matrix();
    }
    return matrix(pl[name], std::string("plant.") + name, c);
  };
  p.A = get("A", true);
  p.C = get("C", true);
  const Eigen::Index nx = p.A.rows(), ny = p.C.rows();
  auto or_empty = [&](const char* name, Eigen::Index rows) {
    Matrix M = get(name, false);
    return M.size() || pl[name] ? M : Matrix(rows, 0);
  };
  p.G = or_empty("G", nx);
  p.H = or_empty("H", ny);
  p.B = or_empty("B", nx);
  p.D = or_empty("D", ny);
  p.W = get("W", false);
  if (!pl["W"]) p.W = Matrix(p.B.cols(), p.B.cols());
  p.E = get("E", false);
  if (!pl["E"]) p.E = Matrix(p.W.rows(), 0);
  p.B1 = or_empty("B1", nx);
  p.D1 = or_empty("D1", ny);
  p.Bf = or_empty("Bf", nx);
  p.Df = or_empty("Df", ny);
  p.U1 = get("U1", false);
  if (!pl["U1"]) p.U1 = Matrix(p.G.cols(), nx);
  p.U2 = get("U2", false);
  if (!pl["U2"]) p.U2 = Matrix(p.H.cols(), nx);
  p.Cd = get("Cd", true);
  p.C2 = get("C2", false);
  if (!pl["C2"]) p.C2 = Matrix(0, nx + p.W.rows() + p.Bf.cols());
  if (pl["X0"]) p.X0 = vector_of(pl["X0"], "plant.X0", c);
  for (const auto& kv : pl) {
    const std::string k = kv.first.as<std::string>();
    static const char* known[] = {"A",  "G",  "B",  "C",  "H",  "D",  "W",  "E", "B1",
                                  "D1", "Bf", "Df", "U1", "U2", "Cd", "C2", "X0"};
    bool ok = false;
    for (const char* q : known) ok = ok || k == q;
    if (!ok)
      c.fail("plant." + k,
             "unknown matrix (A, G, B, C, H, D, W, E, B1, D1, Bf, Df, U1, U2, Cd, C2, X0)");
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  const int N = p.n_aug(), nz = int(p.Cd.rows()), nd = int(p.B1.cols() + p.Bf.cols());

  DesignOptions& o = pf.options;
  if (const YAML::Node t = root["tuning"]) {
    if (t["alpha"]) o.alpha = scalar(t["alpha"], "tuning.alpha", c);
    if (t["lambda1"]) o.lambda1 = scalar(t["lambda1"], "tuning.lambda1", c);
    if (t["lambda2"]) o.lambda2 = scalar(t["lambda2"], "tuning.lambda2", c);
    if (t["lambdas_free"]) o.theorem.lambdas_free = t["lambdas_free"].as<bool>();
  }
  std::string setting = "hinf";
  double theta = 1.0;
  Matrix S0;
  if (const YAML::Node s = root["supply"]) {
    if (s["Q"] || s["S"] || s["R0"] || s["Rg"]) {
      o.supply.setting = "custom";
      o.supply.Q = s["Q"] ? matrix(s["Q"], "supply.Q", c) : Matrix::Zero(nz, nz);
      o.supply.S = s["S"] ? matrix(s["S"], "supply.S", c) : Matrix::Zero(nz, nd);
      o.supply.R0 = s["R0"] ? matrix(s["R0"], "supply.R0", c) : Matrix::Zero(nd, nd);
      o.supply.Rg = s["Rg"] ? matrix(s["Rg"], "supply.Rg", c) : Matrix::Zero(nd, nd);
      setting = "";
    } else {
      if (s["setting"]) setting = s["setting"].as<std::string>();
      if (s["theta"]) theta = scalar(s["theta"], "supply.theta", c);
      if (s["S0"]) S0 = matrix(s["S0"], "supply.S0", c);
    }
  }
  if (!setting.empty()) {
    try {
      o.supply = make_supply_rate(setting, theta, nz, nd, S0);
    } catch (const std::invalid_argument& e) {
      c.fail("supply", e.what());
    }
  }
  if (const YAML::Node ob = root["objective"]) {
    try {
      o.objective =
          parse_objective(ob["type"] ? ob["type"].as<std::string>() : std::string("gamma"));
    } catch (const std::invalid_argument& e) {
      c.fail("objective.type", e.what());
    }
    if (ob["weight_gamma"])
      o.weight_gamma = scalar(ob["weight_gamma"], "objective.weight_gamma", c);
    if (ob["weight_cost"]) o.weight_cost = scalar(ob["weight_cost"], "objective.weight_cost", c);
    if (ob["weight_h2"]) o.weight_h2 = scalar(ob["weight_h2"], "objective.weight_h2", c);
  }
  if (const YAML::Node rg = root["region"]) {
    if (rg.IsSequence())
      for (size_t i = 0; i < rg.size(); ++i)
        o.regions.push_back(region_of(rg[i], "region[" + std::to_string(i) + "]", c));
    else
      o.regions.push_back(region_of(rg, "region", c));
  }
  if (const YAML::Node h = root["h2"]) o.h2 = h2_of(h, p, c);
  if (const YAML::Node ob = root["observability"]) {
    if (!ob.IsMap())
      c.fail("observability", "a mapping {unobservable, weak, observable_part_only} expected");
    for (const auto& kv : ob) {
      const std::string k = kv.first.as<std::string>();
      if (k == "unobservable")
        o.observability.unobservable = scalar(kv.second, "observability.unobservable", c);
      else if (k == "weak")
        o.observability.weak = scalar(kv.second, "observability.weak", c);
      else if (k == "observable_part_only")
        o.observable_part_only = kv.second.as<bool>();
      else
        c.fail("observability." + k, "unknown key (unobservable, weak, observable_part_only)");
    }
  }
  if (root["decay_rate"]) o.decay_rate = scalar(root["decay_rate"], "decay_rate", c);
  if (root["gain_bound"]) o.theorem.gain_bound = scalar(root["gain_bound"], "gain_bound", c);
  if (const YAML::Node u = root["units"]) {
    o.units.state = u["state"] ? vector_of(u["state"], "units.state", c) : Vector::Ones(N);
    o.units.output = u["output"] ? vector_of(u["output"], "units.output", c) : Vector::Ones(p.p());
    try {
      o.units.validate(augment(p));
    } catch (const std::invalid_argument& e) {
      c.fail("units", e.what());
    }
    if (u["settle_states"]) {
      for (size_t i = 0; i < u["settle_states"].size(); ++i)
        o.settle_states.push_back(u["settle_states"][i].as<int>());
    }
  }
  if (const YAML::Node nl = root["nonlinearity"]) {
    auto texts = [&](const char* k) {
      std::vector<std::string> v;
      if (nl[k])
        for (size_t i = 0; i < nl[k].size(); ++i) v.push_back(nl[k][i].as<std::string>());
      return v;
    };
    pf.g_text = texts("g"), pf.h_text = texts("h");
    if (Eigen::Index(pf.g_text.size()) != p.G.cols())
      c.fail("nonlinearity.g", std::to_string(p.G.cols()) + " entries expected (columns of G)");
    if (Eigen::Index(pf.h_text.size()) != p.H.cols())
      c.fail("nonlinearity.h", std::to_string(p.H.cols()) + " entries expected (columns of H)");
    try {
      pf.g = compile_vector_function(pf.g_text, int(nx), pf.constants);
      pf.h = compile_vector_function(pf.h_text, int(nx), pf.constants);
    } catch (const std::invalid_argument& e) {
      c.fail("nonlinearity", e.what());
    }
    if (nl["region"]) {
      const Vector r = vector_of(nl["region"], "nonlinearity.region", c);
      if (r.size() != nx)
        c.fail("nonlinearity.region", std::to_string(nx) + " half-widths expected (|x_i| <= r_i)");
      pf.region_lower = -r, pf.region_upper = r;
    }
  }
  if (const YAML::Node lb = root["labels"]) {
    if (!lb.IsMap()) c.fail("labels", "a mapping with state, disturbance, fault expected");
    auto block = [&](const char* key, int size, std::string* name,
                     std::vector<std::string>* entries) {
      const YAML::Node b = lb[key];
      if (!b) return;
      const std::string k = std::string("labels.") + key;
      if (!b.IsMap()) c.fail(k, "a mapping {block: NAME, entries: [NAMES]} expected");
      if (b["block"]) *name = b["block"].as<std::string>();
      if (const YAML::Node e = b["entries"]) {
        if (!e.IsSequence() || int(e.size()) != size)
          c.fail(k + ".entries", std::to_string(size) + " names expected, found " +
                                     std::to_string(e.IsSequence() ? e.size() : 0));
        for (size_t i = 0; i < e.size(); ++i) entries->push_back(e[i].as<std::string>());
      }
    };
    for (const auto& kv : lb) {
      const std::string k = kv.first.as<std::string>();
      if (k != "state" && k != "disturbance" && k != "fault")
        c.fail("labels." + k, "unknown key (state, disturbance, fault)");
    }
    block("state", p.nx(), &pf.labels.state_block, &pf.labels.state);
    block("disturbance", p.nw(), &pf.labels.disturbance_block, &pf.labels.disturbance);
    block("fault", p.nf(), &pf.labels.fault_block, &pf.labels.fault);
  }
  o.state_labels = augmented_state_labels(pf.labels, p.nx(), p.nw(), p.nf());
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return pf;
}

namespace {

// SHA-256 (FIPS 180-4), for the provenance of results.
std::string sha256_hex(const std::string& data) {
  static const uint32_t k[64] = {
      0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
      0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
      0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
      0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
      0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
      0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
      0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
      0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
      0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
      0xc67178f2};
  uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                   0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::string m = data;
  const uint64_t bits = uint64_t(data.size()) * 8;
  m.push_back(char(0x80));
  while (m.size() % 64 != 56) m.push_back('\0');
  for (int i = 7; i >= 0; --i) m.push_back(char((bits >> (8 * i)) & 0xff));
  auto rotr = [](uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
  for (size_t off = 0; off < m.size(); off += 64) {
    uint32_t w[64];
    for (int i = 0; i < 16; ++i)
      w[i] = uint32_t(uint8_t(m[off + 4 * i])) << 24 | uint32_t(uint8_t(m[off + 4 * i + 1])) << 16 |
             uint32_t(uint8_t(m[off + 4 * i + 2])) << 8 | uint32_t(uint8_t(m[off + 4 * i + 3]));
    for (int i = 16; i < 64; ++i) {
      const uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    uint32_t a = h[0], b = h[1], cc = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    for (int i = 0; i < 64; ++i) {
      const uint32_t S1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25), ch = (e & f) ^ (~e & g);
      const uint32_t t1 = hh + S1 + ch + k[i] + w[i];
      const uint32_t S0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22),
                     maj = (a & b) ^ (a & cc) ^ (b & cc);
      const uint32_t t2 = S0 + maj;
      hh = g, g = f, f = e, e = d + t1, d = cc, cc = b, b = a, a = t1 + t2;
    }
    h[0] += a, h[1] += b, h[2] += cc, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += hh;
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (uint32_t v : h)
    for (int i = 7; i >= 0; --i) out.push_back(hex[(v >> (4 * i)) & 0xf]);
  return out;
}

}  // namespace

}  // namespace filtersynth::synthesis
