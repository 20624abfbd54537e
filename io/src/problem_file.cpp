#include "filtersynth/io/problem_file.hpp"

#include "filtersynth/lmi/input_limits.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace filtersynth::synthesis {
namespace {

// ---------- YAML helpers.
// The 1-based line of a node, 0 when it has none (a key that is absent).
int line_of(const YAML::Node& n) {
  try {
    return n.IsDefined() ? n.Mark().line + 1 : 0;
  } catch (const YAML::Exception&) {
    return 0;
  }
}

// What a node is, for "..., X found".
std::string kind_of(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return quoted_token(n.Scalar());
}

// Characters of a key path quoted in a message, at most.
constexpr std::size_t kKeyChars = 120;

struct Ctx {
  std::string file;
  const std::map<std::string, double>* symbols;
  const InputLimits* limits = nullptr;
  long* numbers = nullptr;  // numbers held by the matrices built so far (limits->max_entries)
  /// "FILE: key: what".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(file + ": " + printable_text(key, kKeyChars) + ": " + what);
  }
  /// "FILE:LINE: key: what", with the line of `n` when it has one.
  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& key,
                            const std::string& what) const {
    const int line = line_of(n);
    throw std::invalid_argument(file + (line > 0 ? ":" + std::to_string(line) : "") + ": " +
                                printable_text(key, kKeyChars) + ": " + what);
  }
  /// Counts a rows x cols matrix against the limits before it is allocated.
  void reserve(const YAML::Node& n, const std::string& key, long rows, long cols) const {
    const long big = std::max(rows, cols);
    if (big > limits->max_matrix_size)
      fail_at(
          n, key,
          InputLimits::exceeded("max_matrix_size", limits->max_matrix_size, "a dimension", big));
    *numbers += rows * cols;
    if (*numbers > limits->max_entries)
      fail_at(n, key,
              InputLimits::exceeded("max_entries", limits->max_entries,
                                    "the numbers in the file's matrices, so far,", *numbers));
  }
};

// The text of a scalar node. @throws naming the key when the node is a list, a mapping or empty.
std::string text_of(const YAML::Node& n, const std::string& key, const Ctx& c,
                    const char* expected = "a name") {
  if (!n.IsScalar())
    c.fail_at(n, key, std::string(expected) + " expected, " + kind_of(n) + " found");
  return n.Scalar();
}

double scalar(const YAML::Node& n, const std::string& key, const Ctx& c) {
  const std::string text = text_of(n, key, c, "a number or an expression");
  double v = 0.0;
  try {
    v = evaluate_expression(text, *c.symbols);
  } catch (const std::invalid_argument& e) {
    c.fail_at(n, key, e.what());
  }
  if (!std::isfinite(v))
    c.fail_at(
        n, key,
        "a finite value expected, " + quoted_token(text) + " = " + std::to_string(v) + " found");
  return v;
}

// true or false (also yes/no, on/off as YAML 1.1 reads them).
bool boolean(const YAML::Node& n, const std::string& key, const Ctx& c) {
  const std::string t = text_of(n, key, c, "true or false");
  bool b = false;
  if (!YAML::convert<bool>::decode(n, b))
    c.fail_at(n, key, "true or false expected, " + quoted_token(t) + " found");
  return b;
}

// Refuses keys of the mapping `n` outside `known`; `n` must be a mapping.
void allowed_keys(const YAML::Node& n, const std::string& key, const Ctx& c,
                  std::initializer_list<const char*> known) {
  std::string list;
  for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
  if (!n.IsMap())
    c.fail_at(n, key, "a mapping with " + list + " expected, " + kind_of(n) + " found");
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    bool ok = false;
    for (const char* q : known) ok = ok || k == q;
    if (!ok)
      c.fail_at(kv.first, key + "." + k, "a key among " + list + " expected, an unknown key found");
  }
}

// Counts document starts, stopping at 2. (YAML::LoadAll loops forever on some inputs, such as a
// file that starts with ',': found by tests/fuzz/problem_yaml; each call here is bounded.)
int count_documents(const std::string& text) {
  struct Counter : YAML::EventHandler {
    int documents = 0;
    void OnDocumentStart(const YAML::Mark&) override { ++documents; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } counter;
  std::istringstream in(text);
  YAML::Parser parser(in);
  for (int k = 0; k < 3 && counter.documents < 2 && parser.HandleNextDocument(counter); ++k) {
  }
  return counter.documents;
}

// The offset of the first byte that is not part of valid UTF-8 (npos when the text is valid).
size_t invalid_utf8_at(const std::string& t) {
  for (size_t i = 0; i < t.size();) {
    const auto c = static_cast<unsigned char>(t[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > t.size() || (n == 2 && c < 0xc2)) return i;
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(t[i + k]) >> 6) != 2) return i;
    i += n;
  }
  return std::string::npos;
}

// Before anything is interpreted: the tree's depth, its size with every alias expanded (a YAML
// "billion laughs" file of a few hundred bytes expands to 10^9 nodes), keys that are not plain
// scalars and keys given twice (YAML forbids them; yaml-cpp would keep the first silently). The
// walk stops at the first limit passed, so it costs at most limits->max_nodes steps.
void check_tree(const YAML::Node& n, const Ctx& c, const std::string& path, long depth,
                long* nodes) {
  if (++*nodes > c.limits->max_nodes)
    c.fail_at(n, path.empty() ? "(document)" : path,
              InputLimits::exceeded("max_nodes", c.limits->max_nodes,
                                    "the YAML nodes with aliases expanded number more than",
                                    c.limits->max_nodes));
  if (depth > c.limits->max_nesting_depth)
    c.fail_at(n, path.empty() ? "(document)" : path,
              InputLimits::exceeded("max_nesting_depth", c.limits->max_nesting_depth,
                                    "nesting depth", depth));
  const std::string& tag = n.Tag();
  if (!tag.empty() && tag != "?" && tag != "!" && tag.rfind("tag:yaml.org,2002:", 0) != 0)
    c.fail_at(n, path.empty() ? "(document)" : path,
              "a plain value expected, the tag " + quoted_token(tag) + " found");
  if (n.IsSequence()) {
    long i = 0;
    for (const auto& e : n)
      check_tree(e, c, path + "[" + std::to_string(i++) + "]", depth + 1, nodes);
  } else if (n.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        c.fail_at(kv.first, path.empty() ? "(document)" : path,
                  "a plain key expected, " + kind_of(kv.first) + " found");
      const std::string k = kv.first.Scalar();
      const std::string sub = path.empty() ? k : path + "." + k;
      if (!keys.insert(k).second)
        c.fail_at(kv.first, sub, "each key once expected, a duplicate key found");
      check_tree(kv.second, c, sub, depth + 1, nodes);
    }
  }
}

Matrix matrix(const YAML::Node& n, const std::string& key, const Ctx& c);

Vector vector_of(const YAML::Node& n, const std::string& key, const Ctx& c) {
  if (!n.IsSequence()) c.fail_at(n, key, "a list of numbers expected, " + kind_of(n) + " found");
  c.reserve(n, key, long(n.size()), 1);
  Vector v(Eigen::Index(n.size()));
  for (size_t i = 0; i < n.size(); ++i)
    v[Eigen::Index(i)] = scalar(n[i], key + "[" + std::to_string(i) + "]", c);
  return v;
}

int count(const YAML::Node& n, const std::string& key, const Ctx& c) {
  const double v = scalar(n, key, c);
  if (v < 0 || v != std::floor(v))
    c.fail_at(n, key, "a non-negative integer expected, " + quoted_token(n.Scalar()) + " found");
  if (v > double(c.limits->max_matrix_size))
    c.fail_at(n, key,
              InputLimits::exceeded("max_matrix_size", c.limits->max_matrix_size, "a dimension",
                                    v > 1e18 ? long(1e18) : long(v)));
  return int(v);
}

// The keys of `supply`: a custom Q, S, R0, Rg alone, or a preset `setting` with what it uses:
// theta for dissipative only, S0 for passive and dissipative (hinf fixes theta = 1 and S = 0).
void supply_keys(const YAML::Node& s, const Ctx& c) {
  if (s.IsMap() && (s["Q"] || s["S"] || s["R0"] || s["Rg"]))
    return allowed_keys(s, "supply", c, {"Q", "S", "R0", "Rg"});
  allowed_keys(s, "supply", c, {"setting", "theta", "S0"});
  const std::string setting =
      s["setting"] ? text_of(s["setting"], "supply.setting", c, "a setting name") : "hinf";
  if (s["theta"] && setting != "dissipative")
    c.fail_at(s["theta"], "supply.theta",
              "no theta with setting " + setting + " expected (its theta is " +
                  (setting == "passive" ? "0" : "1") + "; theta needs setting: dissipative), " +
                  kind_of(s["theta"]) + " found");
  if (s["S0"] && setting == "hinf")
    c.fail_at(s["S0"], "supply.S0", "no S0 with setting hinf expected (its S is 0), S0 found");
}

// A name of the expression language: [A-Za-z_][A-Za-z0-9_]*.
bool is_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (const char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  return true;
}

// An index into 0..n-1 (settle_states).
int index_of(const YAML::Node& n, const std::string& key, int size, const Ctx& c) {
  const double v = scalar(n, key, c);
  if (!(v >= 0 && v < size && v == std::floor(v)))
    c.fail_at(n, key,
              "an index in 0.." + std::to_string(size - 1) + " expected, " +
                  quoted_token(n.Scalar()) + " found");
  return int(v);
}

// The blocks of `blocks`, side by side (one block row) or stacked (the block rows): the other
// dimension must agree, `mismatch` says which; counted against the limits at `n` before the
// result is allocated.
Matrix concatenate(const std::vector<Matrix>& parts, bool side_by_side, const YAML::Node& n,
                   const std::string& key, const char* mismatch, const Ctx& c) {
  const Eigen::Index fixed = side_by_side ? parts[0].rows() : parts[0].cols();
  Eigen::Index total = 0;
  for (const auto& m : parts) {
    const Eigen::Index d = side_by_side ? m.rows() : m.cols();
    if (d != fixed)
      c.fail(key, std::string(mismatch) + " (" + std::to_string(fixed) + " and " +
                      std::to_string(d) + " found)");
    total += side_by_side ? m.cols() : m.rows();
  }
  const Eigen::Index rows = side_by_side ? fixed : total, cols = side_by_side ? total : fixed;
  c.reserve(n, key, rows, cols);
  Matrix out(rows, cols);
  Eigen::Index off = 0;
  for (const auto& m : parts) {
    if (side_by_side)
      out.middleCols(off, m.cols()) = m, off += m.cols();
    else
      out.middleRows(off, m.rows()) = m, off += m.rows();
  }
  return out;
}

// The `blocks` helper: a list of block rows, each a list of matrices.
Matrix blocks_matrix(const YAML::Node& a, const std::string& key, const Ctx& c) {
  if (!a.IsSequence() || a.size() == 0) c.fail(key + ".blocks", "a list of block rows expected");
  std::vector<Matrix> rows;
  for (size_t r = 0; r < a.size(); ++r) {
    const std::string kr = key + ".blocks[" + std::to_string(r) + "]";
    if (!a[r].IsSequence() || a[r].size() == 0) c.fail(kr, "a list of blocks expected");
    std::vector<Matrix> parts;
    for (size_t q = 0; q < a[r].size(); ++q)
      parts.push_back(matrix(a[r][q], kr + "[" + std::to_string(q) + "]", c));
    rows.push_back(
        concatenate(parts, true, a[r], kr, "blocks in one row must have equal heights", c));
  }
  return concatenate(rows, false, a, key + ".blocks", "block rows must have equal widths", c);
}

// A mapping with one helper key: diag, identity, zeros, scaled or blocks.
Matrix helper_matrix(const YAML::Node& n, const std::string& key, const Ctx& c) {
  if (n.size() != 1)
    c.fail_at(n, key,
              "one helper key (diag, identity, zeros, blocks, scaled) expected, " +
                  std::to_string(n.size()) + " keys found");
  const std::string h = n.begin()->first.Scalar();
  const YAML::Node a = n.begin()->second;  // a copy: the iterator yields a temporary
  if (h == "diag") return vector_of(a, key + ".diag", c).asDiagonal();
  if (h == "identity") {
    const int k = count(a, key + ".identity", c);
    c.reserve(a, key + ".identity", k, k);
    return Matrix::Identity(k, k);
  }
  if (h == "zeros") {
    if (!a.IsSequence() || a.size() != 2)
      c.fail_at(a, key + ".zeros", "[rows, cols] expected, " + kind_of(a) + " found");
    const int r = count(a[0], key + ".zeros[0]", c), q = count(a[1], key + ".zeros[1]", c);
    c.reserve(a, key + ".zeros", r, q);
    return Matrix::Zero(r, q);
  }
  if (h == "scaled") {
    if (!a.IsSequence() || a.size() != 2)
      c.fail_at(a, key + ".scaled", "[factor, matrix] expected, " + kind_of(a) + " found");
    return scalar(a[0], key + ".scaled[0]", c) * matrix(a[1], key + ".scaled[1]", c);
  }
  if (h == "blocks") return blocks_matrix(a, key, c);
  c.fail_at(n.begin()->first, key,
            "a matrix helper (diag, identity, zeros, blocks, scaled) expected, " + quoted_token(h) +
                " found");
}

Matrix matrix(const YAML::Node& n, const std::string& key, const Ctx& c) {
  if (n.IsScalar()) return Matrix::Constant(1, 1, scalar(n, key, c));
  if (n.IsMap()) return helper_matrix(n, key, c);
  if (!n.IsSequence())
    c.fail_at(n, key, "a matrix (list of rows) expected, " + kind_of(n) + " found");
  if (n.size() == 0) return Matrix(0, 0);
  // A flat list is a column vector; a list of lists is a list of rows.
  if (!n[0].IsSequence()) return vector_of(n, key, c);
  const size_t cols = n[0].size();
  c.reserve(n, key, long(n.size()), long(cols));
  Matrix M(Eigen::Index(n.size()), Eigen::Index(cols));
  for (size_t r = 0; r < n.size(); ++r) {
    const std::string kr = key + " row " + std::to_string(r + 1);
    if (!n[r].IsSequence() || n[r].size() != cols)
      c.fail_at(n[r], key,
                "row " + std::to_string(r + 1) + " has " +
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

ProblemFile read_problem_file(const std::string& path, const InputLimits& limits) {
  return parse_problem_file(read_input_file(path, limits), path, limits);
}

namespace {

// The document of a problem file, checked by check_tree. @throws std::invalid_argument.
YAML::Node load_document(const std::string& text, const Ctx& c) {
  const std::string& path = c.file;
  const size_t nul = text.find('\0');
  if (nul != std::string::npos)
    throw std::invalid_argument(
        path + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + long(nul), '\n')) +
        ": a text file expected, a NUL byte found");
  const size_t bad = invalid_utf8_at(text);
  if (bad != std::string::npos)
    throw std::invalid_argument(
        path + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + long(bad), '\n')) +
        ": UTF-8 text expected, the byte " + quoted_token(text.substr(bad, 1)) + " found");
  YAML::Node root;
  try {
    if (count_documents(text) > 1)
      throw std::invalid_argument(path +
                                  ": one YAML document expected, more found (a second '---')");
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw std::invalid_argument(path + ":" + std::to_string(e.mark.line + 1) + ": " +
                                InputLimits::exceeded("max_nesting_depth",
                                                      c.limits->max_nesting_depth, "nesting depth",
                                                      e.depth()));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path +
                                (e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "") +
                                ": valid YAML expected: " + e.msg);
  }
  if (!root.IsMap()) {
    const bool blank = text.find_first_not_of(" \t\r\n") == std::string::npos;
    throw std::invalid_argument(path +
                                ": a YAML mapping with keys plant, supply, tuning, ... expected, " +
                                (text.empty() ? "an empty file"
                                 : blank      ? "only blanks and line breaks"
                                              : kind_of(root)) +
                                " found");
  }
  long nodes = 0;
  check_tree(root, c, "", 1, &nodes);
  return root;
}

ProblemFile parse_problem_document(const std::string& text, const std::string& path,
                                   const InputLimits& limits);

}  // namespace

ProblemFile parse_problem_file(const std::string& text, const std::string& path,
                               const InputLimits& limits) {
  try {
    return parse_problem_document(text, path, limits);
  } catch (const YAML::Exception& e) {
    // A conversion that a check above missed: still one line naming the file and the line.
    throw std::invalid_argument(
        path + (e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "") + ": " + e.msg);
  }
}

namespace {

// ---------- The sections of a problem file, each read by one function, in the order
// parse_problem_document calls them (the first error found is the one reported).

// `description` is a line of text; no key outside the known sections.
void check_top_level(const YAML::Node& root, const Ctx& c) {
  if (root["description"] && !root["description"].IsScalar())
    c.fail_at(root["description"], "description",
              "a line of text expected, " + kind_of(root["description"]) + " found");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    static const char* known[] = {"constants",    "plant",        "supply",     "tuning",
                                  "objective",    "decay_rate",   "gain_bound", "units",
                                  "nonlinearity", "description",  "labels",     "region",
                                  "h2",           "observability"};
    bool ok = false;
    for (const char* q : known) ok = ok || k == q;
    if (!ok)
      c.fail_at(kv.first, k,
                "unknown key (known: constants, plant, supply, tuning, objective, decay_rate, "
                "gain_bound, units, nonlinearity, labels, region, h2, observability)");
  }
}

// `constants`: evaluated in file order, each may use the earlier ones (c.symbols is *constants).
void read_constants(const YAML::Node& root, const Ctx& c,
                    std::map<std::string, double>* constants) {
  if (!root["constants"]) return;
  if (!root["constants"].IsMap())
    c.fail_at(root["constants"], "constants",
              "a mapping name: expression expected, " + kind_of(root["constants"]) + " found");
  for (const auto& kv : root["constants"]) {
    const std::string name = kv.first.Scalar();
    const bool variable = name.size() > 1 && name[0] == 'x' &&
                          name.find_first_not_of("0123456789", 1) == std::string::npos;
    if (!is_name(name) || variable)
      c.fail_at(kv.first, "constants." + name,
                "a name (a letter or '_', then letters, digits, '_'; not x1, x2, ...) "
                "expected, " +
                    quoted_token(name) + " found");
    (*constants)[name] = scalar(kv.second, "constants." + name, c);
  }
}

// plant.NAME, or an empty matrix when the key is absent (an error when it is required).
Matrix plant_matrix(const YAML::Node& pl, const char* name, bool required, const Ctx& c) {
  if (!pl[name]) {
    if (required) c.fail(std::string("plant.") + name, "missing");
    return Matrix();
  }
  return matrix(pl[name], std::string("plant.") + name, c);
}

// An optional input or output matrix: absent, it has `rows` rows and no columns.
Matrix plant_matrix_or_empty(const YAML::Node& pl, const char* name, Eigen::Index rows,
                             const Ctx& c) {
  Matrix M = plant_matrix(pl, name, false, c);
  return M.size() || pl[name] ? M : Matrix(rows, 0);
}

void check_plant_keys(const YAML::Node& pl, const Ctx& c) {
  for (const auto& kv : pl) {
    const std::string k = kv.first.as<std::string>();
    static const char* known[] = {"A",  "G",  "B",  "C",  "H",  "D",  "W",  "E",  "B1",
                                  "D1", "Bf", "Df", "Ff", "U1", "U2", "Cd", "C2", "X0"};
    bool ok = false;
    for (const char* q : known) ok = ok || k == q;
    if (!ok)
      c.fail_at(kv.first, "plant." + k,
                "unknown matrix (A, G, B, C, H, D, W, E, B1, D1, Bf, Df, Ff, U1, U2, Cd, C2, X0)");
  }
}

// `plant`: the matrices of the model (docs/problem_files.md), absent ones sized from the others
// in this order, then Plant::validate.
Plant read_plant(const YAML::Node& root, const Ctx& c) {
  const YAML::Node pl = root["plant"];
  if (!pl || !pl.IsMap())
    c.fail_at(pl, "plant", "a mapping with A, C, Cd, ... expected, " + kind_of(pl) + " found");
  Plant p;
  p.A = plant_matrix(pl, "A", true, c);
  p.C = plant_matrix(pl, "C", true, c);
  const Eigen::Index nx = p.A.rows(), ny = p.C.rows();
  p.G = plant_matrix_or_empty(pl, "G", nx, c);
  p.H = plant_matrix_or_empty(pl, "H", ny, c);
  p.B = plant_matrix_or_empty(pl, "B", nx, c);
  p.D = plant_matrix_or_empty(pl, "D", ny, c);
  p.W = plant_matrix(pl, "W", false, c);
  if (!pl["W"]) p.W = Matrix::Zero(p.B.cols(), p.B.cols());
  p.E = plant_matrix(pl, "E", false, c);
  if (!pl["E"]) p.E = Matrix(p.W.rows(), 0);
  p.B1 = plant_matrix_or_empty(pl, "B1", nx, c);
  p.D1 = plant_matrix_or_empty(pl, "D1", ny, c);
  p.Bf = plant_matrix_or_empty(pl, "Bf", nx, c);
  p.Df = plant_matrix_or_empty(pl, "Df", ny, c);
  p.Ff = plant_matrix(pl, "Ff", false, c);
  if (pl["Ff"] && p.Ff.size() == 0 && p.Bf.cols() > 0)
    c.fail("plant.Ff", "an nf x nf matrix expected (nf = Bf's columns), an empty one found");
  p.U1 = plant_matrix(pl, "U1", false, c);
  if (!pl["U1"]) p.U1 = Matrix::Zero(p.G.cols(), nx);
  p.U2 = plant_matrix(pl, "U2", false, c);
  if (!pl["U2"]) p.U2 = Matrix::Zero(p.H.cols(), nx);
  p.Cd = plant_matrix(pl, "Cd", true, c);
  p.C2 = plant_matrix(pl, "C2", false, c);
  if (!pl["C2"]) p.C2 = Matrix(0, nx + p.W.rows() + p.Bf.cols());
  if (pl["X0"]) p.X0 = vector_of(pl["X0"], "plant.X0", c);
  check_plant_keys(pl, c);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(c.file + ": " + e.what());
  }
  return p;
}

// `tuning`: alpha, lambda1, lambda2 and whether the lambdas are decision variables.
void read_tuning(const YAML::Node& root, const Ctx& c, DesignOptions* o) {
  const YAML::Node t = root["tuning"];
  if (!t) return;
  allowed_keys(t, "tuning", c, {"alpha", "lambda1", "lambda2", "lambdas_free"});
  if (t["alpha"]) o->alpha = scalar(t["alpha"], "tuning.alpha", c);
  if (t["lambda1"]) o->lambda1 = scalar(t["lambda1"], "tuning.lambda1", c);
  if (t["lambda2"]) o->lambda2 = scalar(t["lambda2"], "tuning.lambda2", c);
  if (t["lambdas_free"])
    o->theorem.lambdas_free = boolean(t["lambdas_free"], "tuning.lambdas_free", c);
}

// `supply`: a custom Q, S, R0, Rg (zero where absent), or a preset (hinf when the section is
// absent) made by make_supply_rate for nz performance outputs and nd disturbance inputs.
void read_supply(const YAML::Node& root, const Ctx& c, int nz, int nd, DesignOptions* o) {
  std::string setting = "hinf";
  double theta = 1.0;
  Matrix S0;
  if (const YAML::Node s = root["supply"]) {
    supply_keys(s, c);
    if (s["Q"] || s["S"] || s["R0"] || s["Rg"]) {
      o->supply.setting = "custom";
      o->supply.Q = s["Q"] ? matrix(s["Q"], "supply.Q", c) : Matrix::Zero(nz, nz);
      o->supply.S = s["S"] ? matrix(s["S"], "supply.S", c) : Matrix::Zero(nz, nd);
      o->supply.R0 = s["R0"] ? matrix(s["R0"], "supply.R0", c) : Matrix::Zero(nd, nd);
      o->supply.Rg = s["Rg"] ? matrix(s["Rg"], "supply.Rg", c) : Matrix::Zero(nd, nd);
      return;
    }
    if (s["setting"]) setting = text_of(s["setting"], "supply.setting", c, "a setting name");
    if (s["theta"]) theta = scalar(s["theta"], "supply.theta", c);
    if (s["S0"]) S0 = matrix(s["S0"], "supply.S0", c);
  }
  try {
    o->supply = make_supply_rate(setting, theta, nz, nd, S0);
  } catch (const std::invalid_argument& e) {
    c.fail_at(root["supply"], "supply", e.what());
  }
}

// `objective`: its type (gamma when absent) and the weights of the weighted objective.
void read_objective(const YAML::Node& root, const Ctx& c, DesignOptions* o) {
  const YAML::Node ob = root["objective"];
  if (!ob) return;
  allowed_keys(ob, "objective", c, {"type", "weight_gamma", "weight_cost", "weight_h2"});
  try {
    o->objective = parse_objective(
        ob["type"] ? text_of(ob["type"], "objective.type", c, "gamma, cost or weighted")
                   : std::string("gamma"));
  } catch (const std::invalid_argument& e) {
    c.fail_at(ob["type"], "objective.type", e.what());
  }
  if (ob["weight_gamma"]) o->weight_gamma = scalar(ob["weight_gamma"], "objective.weight_gamma", c);
  if (ob["weight_cost"]) o->weight_cost = scalar(ob["weight_cost"], "objective.weight_cost", c);
  if (ob["weight_h2"]) o->weight_h2 = scalar(ob["weight_h2"], "objective.weight_h2", c);
}

// `region`: one region mapping or a list of them.
void read_regions(const YAML::Node& root, const Ctx& c, DesignOptions* o) {
  const YAML::Node rg = root["region"];
  if (!rg) return;
  if (rg.IsSequence())
    for (size_t i = 0; i < rg.size(); ++i)
      o->regions.push_back(region_of(rg[i], "region[" + std::to_string(i) + "]", c));
  else
    o->regions.push_back(region_of(rg, "region", c));
}

// `observability`: the PBH thresholds and whether only the observable part is designed.
void read_observability(const YAML::Node& root, const Ctx& c, DesignOptions* o) {
  const YAML::Node ob = root["observability"];
  if (!ob) return;
  if (!ob.IsMap())
    c.fail("observability", "a mapping {unobservable, weak, observable_part_only} expected");
  for (const auto& kv : ob) {
    const std::string k = kv.first.as<std::string>();
    if (k == "unobservable")
      o->observability.unobservable = scalar(kv.second, "observability.unobservable", c);
    else if (k == "weak")
      o->observability.weak = scalar(kv.second, "observability.weak", c);
    else if (k == "observable_part_only")
      o->observable_part_only = boolean(kv.second, "observability.observable_part_only", c);
    else
      c.fail("observability." + k, "unknown key (unobservable, weak, observable_part_only)");
  }
}

// `units`: the physical unit of each augmented state and output (ones when absent), checked
// against the plant, and the states whose settling time is reported (indices into 0..N-1).
void read_units(const YAML::Node& root, const Ctx& c, const Plant& p, DesignOptions* o) {
  const YAML::Node u = root["units"];
  if (!u) return;
  const int N = p.n_aug();
  allowed_keys(u, "units", c, {"state", "output", "settle_states", "balance"});
  if (const YAML::Node bal = u["balance"]) o->balance_units = boolean(bal, "units.balance", c);
  o->units.state = u["state"] ? vector_of(u["state"], "units.state", c) : Vector::Ones(N);
  o->units.output = u["output"] ? vector_of(u["output"], "units.output", c) : Vector::Ones(p.p());
  try {
    o->units.validate(augment(p));
  } catch (const std::invalid_argument& e) {
    c.fail_at(u, "units", e.what());
  }
  if (const YAML::Node st = u["settle_states"]) {
    if (!st.IsSequence())
      c.fail_at(st, "units.settle_states",
                "a list of state indices expected, " + kind_of(st) + " found");
    for (size_t i = 0; i < st.size(); ++i)
      o->settle_states.push_back(
          index_of(st[i], "units.settle_states[" + std::to_string(i) + "]", N, c));
  }
}

// nonlinearity.KEY: a list of expression texts (empty when the key is absent).
std::vector<std::string> expression_texts(const YAML::Node& nl, const char* k, const Ctx& c) {
  std::vector<std::string> v;
  const std::string key = std::string("nonlinearity.") + k;
  if (nl[k] && !nl[k].IsSequence())
    c.fail_at(nl[k], key, "a list of expressions expected, " + kind_of(nl[k]) + " found");
  if (nl[k])
    for (size_t i = 0; i < nl[k].size(); ++i)
      v.push_back(text_of(nl[k][i], key + "[" + std::to_string(i) + "]", c, "an expression"));
  return v;
}

// `nonlinearity`: g and h as expressions of x1..xn (one per column of G and of H), compiled, and
// the box |x_i| <= r_i over which their Lipschitz ratios are sampled.
void read_nonlinearity(const YAML::Node& root, const Ctx& c, ProblemFile* pf) {
  const YAML::Node nl = root["nonlinearity"];
  if (!nl) return;
  const Plant& p = pf->plant;
  const Eigen::Index nx = p.A.rows();
  allowed_keys(nl, "nonlinearity", c, {"g", "h", "region"});
  pf->g_text = expression_texts(nl, "g", c), pf->h_text = expression_texts(nl, "h", c);
  if (Eigen::Index(pf->g_text.size()) != p.G.cols())
    c.fail("nonlinearity.g", std::to_string(p.G.cols()) + " entries expected (columns of G)");
  if (Eigen::Index(pf->h_text.size()) != p.H.cols())
    c.fail("nonlinearity.h", std::to_string(p.H.cols()) + " entries expected (columns of H)");
  try {
    pf->g = compile_vector_function(pf->g_text, int(nx), pf->constants);
    pf->h = compile_vector_function(pf->h_text, int(nx), pf->constants);
  } catch (const std::invalid_argument& e) {
    c.fail("nonlinearity", e.what());
  }
  if (nl["region"]) {
    const Vector r = vector_of(nl["region"], "nonlinearity.region", c);
    if (r.size() != nx)
      c.fail_at(nl["region"], "nonlinearity.region",
                std::to_string(nx) + " half-widths expected (|x_i| <= r_i), " +
                    std::to_string(r.size()) + " found");
    if (!(r.array() > 0.0).all())
      c.fail_at(nl["region"], "nonlinearity.region", "half-widths > 0 expected");
    pf->region_lower = -r, pf->region_upper = r;
  }
}

// labels.KEY: the block's name and one name per entry (`size` of them), both optional.
void read_label_block(const YAML::Node& lb, const char* key, int size, const Ctx& c,
                      std::string* name, std::vector<std::string>* entries) {
  const YAML::Node b = lb[key];
  if (!b) return;
  const std::string k = std::string("labels.") + key;
  allowed_keys(b, k, c, {"block", "entries"});
  if (b["block"]) *name = text_of(b["block"], k + ".block", c);
  if (const YAML::Node e = b["entries"]) {
    if (!e.IsSequence() || int(e.size()) != size)
      c.fail(k + ".entries", std::to_string(size) + " names expected, found " +
                                 std::to_string(e.IsSequence() ? e.size() : 0));
    for (size_t i = 0; i < e.size(); ++i)
      entries->push_back(text_of(e[i], k + ".entries[" + std::to_string(i) + "]", c));
  }
}

// `labels`: names of the state, disturbance and fault blocks and of their entries (codegen).
void read_labels(const YAML::Node& root, const Ctx& c, const Plant& p, StateLabels* labels) {
  const YAML::Node lb = root["labels"];
  if (!lb) return;
  if (!lb.IsMap()) c.fail("labels", "a mapping with state, disturbance, fault expected");
  allowed_keys(lb, "labels", c, {"state", "disturbance", "fault"});
  read_label_block(lb, "state", p.nx(), c, &labels->state_block, &labels->state);
  read_label_block(lb, "disturbance", p.nw(), c, &labels->disturbance_block, &labels->disturbance);
  read_label_block(lb, "fault", p.nf(), c, &labels->fault_block, &labels->fault);
}

ProblemFile parse_problem_document(const std::string& text, const std::string& path,
                                   const InputLimits& limits) {
  ProblemFile pf;
  pf.path = path;
  pf.sha256 = sha256_hex(text);
  long numbers = 0;
  Ctx c{path, &pf.constants, &limits, &numbers};
  const YAML::Node root = load_document(text, c);
  check_top_level(root, c);
  read_constants(root, c, &pf.constants);
  pf.plant = read_plant(root, c);
  const Plant& p = pf.plant;
  const int nz = int(p.Cd.rows()), nd = int(p.B1.cols() + p.Bf.cols());
  DesignOptions& o = pf.options;
  read_tuning(root, c, &o);
  read_supply(root, c, nz, nd, &o);
  read_objective(root, c, &o);
  read_regions(root, c, &o);
  if (const YAML::Node h = root["h2"]) o.h2 = h2_of(h, p, c);
  read_observability(root, c, &o);
  if (root["decay_rate"]) o.decay_rate = scalar(root["decay_rate"], "decay_rate", c);
  if (root["gain_bound"]) o.theorem.gain_bound = scalar(root["gain_bound"], "gain_bound", c);
  read_units(root, c, p, &o);
  read_nonlinearity(root, c, &pf);
  read_labels(root, c, p, &pf.labels);
  o.state_labels = augmented_state_labels(pf.labels, p.nx(), p.nw(), p.nf());
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return pf;
}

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
