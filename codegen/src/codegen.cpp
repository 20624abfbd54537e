#include "filtersynth/codegen/codegen.hpp"

#include "filtersynth/filters/adft_filter.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>

namespace filtersynth::filters {
namespace {

using Eigen::MatrixXd;

const std::set<std::string>& cpp_keywords() {
  static const std::set<std::string> k = {"alignas",       "alignof",     "and",
                                          "and_eq",        "asm",         "auto",
                                          "bitand",        "bitor",       "bool",
                                          "break",         "case",        "catch",
                                          "char",          "char8_t",     "char16_t",
                                          "char32_t",      "class",       "compl",
                                          "concept",       "const",       "consteval",
                                          "constexpr",     "constinit",   "const_cast",
                                          "continue",      "co_await",    "co_return",
                                          "co_yield",      "decltype",    "default",
                                          "delete",        "do",          "double",
                                          "dynamic_cast",  "else",        "enum",
                                          "explicit",      "export",      "extern",
                                          "false",         "float",       "for",
                                          "friend",        "goto",        "if",
                                          "inline",        "int",         "long",
                                          "mutable",       "namespace",   "new",
                                          "noexcept",      "not",         "not_eq",
                                          "nullptr",       "operator",    "or",
                                          "or_eq",         "private",     "protected",
                                          "public",        "register",    "reinterpret_cast",
                                          "requires",      "return",      "short",
                                          "signed",        "sizeof",      "static",
                                          "static_assert", "static_cast", "struct",
                                          "switch",        "template",    "this",
                                          "thread_local",  "throw",       "true",
                                          "try",           "typedef",     "typeid",
                                          "typename",      "union",       "unsigned",
                                          "using",         "virtual",     "void",
                                          "volatile",      "wchar_t",     "while",
                                          "xor",           "xor_eq",      "std",
                                          "Scalar"};
  return k;
}

using synthesis::cpp_scalar_literal;

// A row-major constant array, one matrix row per line.
void emit_array(std::ostream& o, const std::string& doc, const std::string& name, const MatrixXd& M,
                const std::string& size) {
  o << "  /// " << doc << "\n";
  o << "  static constexpr std::array<Scalar, " << size << "> " << name << "{{";
  if (M.size() == 0) {
    o << "}};\n";
    return;
  }
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    o << "\n      ";
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      const bool last = r + 1 == M.rows() && c + 1 == M.cols();
      o << cpp_scalar_literal(M(r, c)) << (last ? "" : c + 1 == M.cols() ? "," : ", ");
    }
  }
  o << "}};\n";
}

// One nonlinear term of u = [y; g(x^); h(x^)] that can change the state: its column of G (or H)
// is not zero and its expression is not identically 0.
struct Term {
  std::string name;     // "g3", "h1"
  Eigen::Index column;  // in the full Gc = [Lbar, Gbar, -Lbar H]
  std::string code;
};

std::vector<Term> active_terms(const CodegenInput& in) {
  const synthesis::Plant& p = in.plant;
  const int nx = p.nx();
  std::vector<Term> terms;
  auto scan = [&](const std::vector<std::string>& texts, const MatrixXd& Map, char which,
                  Eigen::Index offset) {
    if (Eigen::Index(texts.size()) != Map.cols())
      throw std::invalid_argument(std::string("codegen: nonlinearity '") + which + "' has " +
                                  std::to_string(texts.size()) + " expressions, " +
                                  std::to_string(Map.cols()) + " expected (the columns of " +
                                  (which == 'g' ? "G" : "H") + ")");
    for (size_t j = 0; j < texts.size(); ++j) {
      const std::string name = std::string(1, which) + std::to_string(j + 1);
      synthesis::CppExpression e;
      try {
        e = synthesis::expression_to_cpp(texts[j], nx, in.constants);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument("codegen: nonlinearity " + name + ": " + err.what());
      }
      if (e.constant && !std::isfinite(e.value))
        throw std::invalid_argument("codegen: nonlinearity " + name + " is not finite");
      const bool column_zero = Map.col(Eigen::Index(j)).cwiseAbs().maxCoeff() == 0.0;
      if (column_zero || (e.constant && e.value == 0.0)) continue;
      terms.push_back({name, offset + Eigen::Index(j), e.code});
    }
  };
  scan(in.g, p.G, 'g', p.p());
  scan(in.h, p.H, 'h', p.p() + p.G.cols());
  return terms;
}

// The columns of a matrix over u = [y; g; h] that the generated class keeps: y, then the active
// terms.
MatrixXd keep_columns(const MatrixXd& full, int p, const std::vector<Term>& terms) {
  MatrixXd out(full.rows(), p + Eigen::Index(terms.size()));
  out.leftCols(p) = full.leftCols(p);
  for (size_t k = 0; k < terms.size(); ++k)
    out.col(p + Eigen::Index(k)) = full.col(terms[k].column);
  return out;
}

void check_name(const std::string& name, const std::string& what) {
  if (!is_cpp_identifier(name))
    throw std::invalid_argument("codegen: " + what + " '" + name +
                                "' is not a C++ identifier (letters, digits, '_', not starting "
                                "with a digit, not a keyword or reserved)");
}

std::vector<std::string> split_namespace(const std::string& ns) {
  std::vector<std::string> parts;
  if (ns.empty()) return parts;
  size_t b = 0;
  for (;;) {
    const size_t e = ns.find("::", b);
    parts.push_back(ns.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 2;
  }
  for (const auto& part : parts) check_name(part, "namespace component of '" + ns + "'");
  return parts;
}

// The fixed part of the class: constructor, step, the discretisation for a step other than the
// nominal one, the helpers. Written once here; only sizes and constants vary between plants.
const char* kBody = R"(
  /// Starts from the zero state (no misalignment, no sensor error, no fault).
  constexpr @CLASS@() noexcept = default;

  /// Restarts from the filter state x0 = [x^; w^; wf^].
  void reset(const std::array<Scalar, kStates>& x0) noexcept {
    for (std::size_t i = 0; i < kStates; ++i) z_[i] = x0[i] * kInverseStateScale[i];
    carry_ = {};
    x_stale_ = true;
  }

  /// Advances the estimate by dt seconds with the measurement y sampled at the start of the step
  /// (zero-order hold): s <- Phi s + Gamma [y; g(x^); h(x^)] (the integration rule above). A step
  /// with dt <= 0, a non-finite dt or a non-finite y is skipped and counted in rejected_steps().
  /// A dt other than the last one recomputes Phi and Gamma (about (kStates)^3 * 20 operations).
  void step(const std::array<Scalar, kOutputs>& y, Scalar dt) noexcept {
    if (!(dt > Scalar(0)) || !std::isfinite(dt)) {
      ++rejected_steps_;
      return;
    }
    for (std::size_t i = 0; i < kOutputs; ++i) {
      if (!std::isfinite(y[i])) {
        ++rejected_steps_;
        return;
      }
    }
    if (dt < dt_ || dt > dt_) discretise(dt);  // dt != dt_, without -Wfloat-equal
    std::array<Scalar, kInputs> v{};
    for (std::size_t i = 0; i < kOutputs; ++i) v[i] = y[i];
    nonlinear_terms(z_, v);
@UPDATE@    x_stale_ = true;
  }

  /// The filter state [x^; w^; wf^] (the plant's units), refreshed from z on demand.
  const std::array<Scalar, kStates>& state() const noexcept {
    if (x_stale_) {
      for (std::size_t i = 0; i < kStates; ++i) x_[i] = z_[i] * kStateScale[i];
      x_stale_ = false;
    }
    return x_;
  }

  /// y^ = C x^ + H h(x^) + D w^ + Df wf^ at the current state (eq. (21)).
  std::array<Scalar, kOutputs> predicted_output() const noexcept {
    std::array<Scalar, kInputs> u{};
    nonlinear_terms(z_, u);
    const std::array<Scalar, kStates>& s = state();
    std::array<Scalar, kOutputs> out{};
    for (std::size_t i = 0; i < kOutputs; ++i) {
      Scalar acc = Scalar(0);
      for (std::size_t j = 0; j < kStates; ++j) acc += kCbar[i * kStates + j] * s[j];
      for (std::size_t j = 0; j < kInputs; ++j) acc += kHu[i * kInputs + j] * u[j];
      out[i] = acc;
    }
    return out;
  }

  /// The innovation y - y^ (the residual a fault monitor watches).
  std::array<Scalar, kOutputs> residual(const std::array<Scalar, kOutputs>& y) const noexcept {
    std::array<Scalar, kOutputs> r = predicted_output();
    for (std::size_t i = 0; i < kOutputs; ++i) r[i] = y[i] - r[i];
    return r;
  }

  /// Steps skipped because dt or y was not usable.
  std::size_t rejected_steps() const noexcept { return rejected_steps_; }

  /// The step length Phi and Gamma currently correspond to, s.
  Scalar discretisation_dt() const noexcept { return dt_; }
)";

const char* kPrivate = R"(
 private:
  static constexpr Scalar power(Scalar base, int k) noexcept {
    Scalar r = Scalar(1);
    for (int i = 0; i < (k < 0 ? -k : k); ++i) r *= base;
    return k < 0 ? Scalar(1) / r : r;
  }

  // The discretisation for a step dt, in the internal coordinates z = s / kStateScale (an exact
  // similarity, which also balances M): with X = Mz dt / 2^s, Mz = S^-1 M S, Gz = S^-1 Gc and
  // psi(X) = sum_k X^k / (k+1)!, the Van Loan exponential exp([X Gz h; 0 0]) = [I + X psi(X), psi(X) Gz h; 0 I].
  // ||X||_inf <= 1/2, where the degree-16 Taylor polynomial of psi is exact to 1e-21. Each squaring
  // maps (Phi - I, Gamma) to ((Phi - I)^2 + 2 (Phi - I), (Phi - I) Gamma + 2 Gamma): the delta form
  // keeps the slow poles (Phi - I = -2.8e-6 for a 3600 s time constant at 100 Hz) accurate in float.
  // The exponential is computed one precision up (Work: double for float, long double otherwise)
  // and rounded, as the runtime filter does.
  static double work_type(float);
  static long double work_type(double);
  static long double work_type(long double);
  using Work = decltype(work_type(Scalar()));

  // c = a (n x k) b (k x m), row-major.
  static void multiply(const Work* a, const Work* b, Work* c, std::size_t n, std::size_t k, std::size_t m) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < m; ++j) {
        Work acc = Work(0);
        for (std::size_t l = 0; l < k; ++l) acc += a[i * k + l] * b[l * m + j];
        c[i * m + j] = acc;
      }
    }
  }

  void discretise(Scalar dt) noexcept {
    constexpr std::size_t n = kStates, m = kInputs;
    std::array<Work, n * n> x{}, psi{}, tmp{}, d{};
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        x[i * n + j] = static_cast<Work>(kM[i * n + j]) * static_cast<Work>(kInverseStateScale[i]) * static_cast<Work>(kStateScale[j]);
    Work norm = Work(0);
    for (std::size_t i = 0; i < n; ++i) {
      Work row = Work(0);
      for (std::size_t j = 0; j < n; ++j) row += std::abs(x[i * n + j]);
      norm = row > norm ? row : norm;
    }
    Work h = static_cast<Work>(dt);
    norm *= h;
    int squarings = 0;
    while (norm > Work(0.5) && squarings < 1000) {
      norm *= Work(0.5);
      h *= Work(0.5);
      ++squarings;
    }
    for (std::size_t k = 0; k < n * n; ++k) x[k] *= h;
    constexpr int kDegree = 16;  // |remainder| < 0.5^17 / 18! = 1.2e-21 (long double resolution: 5e-20)
    Work coef[kDegree + 1];     // 1 / (k+1)!
    Work factorial = Work(1);
    for (int k = 0; k <= kDegree; ++k) {
      factorial *= static_cast<Work>(k + 1);
      coef[k] = Work(1) / factorial;
    }
    for (std::size_t i = 0; i < n; ++i) psi[i * n + i] = coef[kDegree];
    for (int k = kDegree - 1; k >= 0; --k) {
      multiply(x.data(), psi.data(), tmp.data(), n, n, n);
      for (std::size_t i = 0; i < n; ++i) tmp[i * n + i] += coef[k];
      psi = tmp;
    }
    multiply(x.data(), psi.data(), d.data(), n, n, n);
    std::array<Work, n * m> gamma{}, gs{}, g2{};
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < m; ++j) gs[i * m + j] = static_cast<Work>(kGc[i * m + j]) * static_cast<Work>(kInverseStateScale[i]) * h;
    multiply(psi.data(), gs.data(), gamma.data(), n, n, m);
    for (int s = 0; s < squarings; ++s) {
      multiply(d.data(), gamma.data(), g2.data(), n, n, m);
      for (std::size_t k = 0; k < n * m; ++k) gamma[k] = g2[k] + Work(2) * gamma[k];
      multiply(d.data(), d.data(), tmp.data(), n, n, n);
      for (std::size_t k = 0; k < n * n; ++k) d[k] = tmp[k] + Work(2) * d[k];
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) delta_z_[j * n + i] = flush(static_cast<Scalar>(d[i * n + j]));
      for (std::size_t j = 0; j < m; ++j) gamma_z_[j * n + i] = flush(static_cast<Scalar>(gamma[i * m + j]));
    }
    dt_ = dt;
  }

  // Single precision keeps away from subnormal numbers (20 to 100 times slower on most CPUs): an
  // internal coefficient or a state z below kTiny = 2^-60 is set to 0. Against z of order 1 that
  // is 2^-36 below float resolution, and products of numbers above 2^-60 stay normal (2^-126).
  // Double precision runs unchanged.
  static constexpr bool kSinglePrecision = sizeof(Scalar) < sizeof(double);
  static constexpr Scalar kTiny = Scalar(8.6736173798840355e-19);
  static constexpr Scalar flush(Scalar c) noexcept { return kSinglePrecision && (c < Scalar(0) ? -c : c) < kTiny ? Scalar(0) : c; }

  // Phi - I and Gamma (row-major, physical units) in the internal coordinates z = s / kStateScale
  // (entry (i, j) times kStateScale[j] / kStateScale[i], resp. 1 / kStateScale[i]; exact), stored
  // column by column.
  static constexpr std::array<Scalar, kStates * kStates> internal_delta(const std::array<Scalar, kStates * kStates>& d) noexcept {
    std::array<Scalar, kStates * kStates> t{};
    for (std::size_t i = 0; i < kStates; ++i)
      for (std::size_t j = 0; j < kStates; ++j) t[j * kStates + i] = flush(d[i * kStates + j] * kInverseStateScale[i] * kStateScale[j]);
    return t;
  }
  static constexpr std::array<Scalar, kStates * kInputs> internal_gamma(const std::array<Scalar, kStates * kInputs>& gamma) noexcept {
    std::array<Scalar, kStates * kInputs> t{};
    for (std::size_t i = 0; i < kStates; ++i)
      for (std::size_t j = 0; j < kInputs; ++j) t[j * kStates + i] = flush(gamma[i * kInputs + j] * kInverseStateScale[i]);
    return t;
  }
)";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size()))
    s.replace(i, from.size(), to);
  return s;
}

}  // namespace

bool is_cpp_identifier(const std::string& name) {
  if (name.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  if (name.find("__") != std::string::npos) return false;
  if (name[0] == '_' && name.size() > 1 && std::isupper(static_cast<unsigned char>(name[1])))
    return false;
  return cpp_keywords().count(name) == 0;
}

namespace {

// kName: the pattern of the class's constants (kStates, kLbar, ...).
bool looks_like_constant(const std::string& name) {
  return name.size() > 1 && name[0] == 'k' && std::isupper(static_cast<unsigned char>(name[1]));
}

// Text safe inside a // comment line: control characters (a newline would end the comment and
// let the rest be compiled) become \xNN, and a final backslash (which would splice the next line
// into the comment) gets a space after it.
std::string comment_text(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  if (!out.empty() && out.back() == '\\') out += ' ';
  return out;
}

// What the header is made of, checked and computed once: the continuous filter, its nominal
// discretisation, the active nonlinear terms and the accessor blocks.
struct HeaderParts {
  int nx = 0, nw = 0, nf = 0, N = 0, ny = 0, m = 0;
  std::vector<std::string> ns;
  AdftContinuous cont;
  AdftDiscretisation disc;
  std::vector<Term> terms;
  synthesis::AugmentedSystem sys;
  MatrixXd Hu;  // y^ = Cbar s + Hu u: the active h terms through H
};

// One block of the state and the names it is reached by.
struct Block {
  std::string name;
  int offset, size;
  const std::vector<std::string>* entries;
  const char* what;
};

// The generic block names (always accessors) of the state [x^; w^; wf^].
std::vector<std::string> generic_block_names() {
  const synthesis::StateLabels defaults;
  return {defaults.state_block, defaults.disturbance_block, defaults.fault_block};
}

HeaderParts prepare_parts(const CodegenInput& in, const CodegenOptions& opt) {
  HeaderParts hp;
  check_name(opt.class_name, "class name");
  hp.ns = split_namespace(opt.name_space);
  if (!(opt.nominal_dt > 0.0) || !std::isfinite(opt.nominal_dt))
    throw std::invalid_argument("codegen: the nominal step must be a finite number > 0 s, found " +
                                std::to_string(opt.nominal_dt));
  const synthesis::Plant& p = in.plant;
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("codegen: plant: ") + e.what());
  }
  const int N = p.n_aug(), ny = p.p();
  hp.nx = p.nx(), hp.nw = p.nw(), hp.nf = p.nf(), hp.N = N, hp.ny = ny;
  if (in.state_scale.size() && in.state_scale.size() != N)
    throw std::invalid_argument("codegen: units must have " + std::to_string(N) +
                                " state entries, found " + std::to_string(in.state_scale.size()));
  if (in.state_scale.size() &&
      (!(in.state_scale.array() > 0.0).all() || !in.state_scale.allFinite()))
    throw std::invalid_argument("codegen: units must be finite and > 0");
  try {
    hp.cont = adft_continuous(p, in.Lbar);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("codegen: ") + e.what());
  }
  hp.terms = active_terms(in);
  hp.disc = discretise(hp.cont, opt.nominal_dt);
  hp.m = ny + int(hp.terms.size());
  hp.sys = synthesis::augment(p);
  hp.Hu = MatrixXd::Zero(ny, hp.m);
  for (size_t k = 0; k < hp.terms.size(); ++k)
    if (hp.terms[k].name[0] == 'h')
      hp.Hu.col(ny + Eigen::Index(k)) = p.H.col(hp.terms[k].column - ny - p.G.cols());
  return hp;
}

// The accessor blocks, with every name checked against the class's members and each other.
std::vector<Block> accessor_blocks(const CodegenInput& in, const CodegenOptions& opt,
                                   const HeaderParts& hp) {
  const int nx = hp.nx, nw = hp.nw, nf = hp.nf;

  // Accessor names: the blocks always under their generic names, plus the problem's labels.
  const synthesis::StateLabels& lb = in.labels;
  std::vector<Block> blocks = {
      {lb.state_block, 0, nx, &lb.state, "plant state x^"},
      {lb.disturbance_block, nx, nw, &lb.disturbance, "disturbance (sensor error) estimate w^"},
      {lb.fault_block, nx + nw, nf, &lb.fault, "fault estimate wf^"}};
  const std::vector<std::string> generic = generic_block_names();
  std::set<std::string> used = {"reset",
                                "step",
                                "state",
                                "predicted_output",
                                "residual",
                                "rejected_steps",
                                "discretisation_dt",
                                "power",
                                "multiply",
                                "discretise",
                                "nonlinear_terms",
                                "internal_delta",
                                "internal_gamma",
                                "flush",
                                "work_type",
                                "Work",
                                "kSinglePrecision",
                                "kTiny",
                                "x_",
                                "z_",
                                "carry_",
                                "dz",
                                "sum",
                                "delta_z_",
                                "gamma_z_",
                                "dt_",
                                "rejected_steps_",
                                "x_stale_",
                                "x",
                                "s",
                                "u",
                                "v",
                                "z",
                                "y",
                                "dt",
                                "out",
                                "r"};
  for (const auto& g : generic) used.insert(g);
  // A member named like the class would be taken for its constructor: the header would not
  // compile. The constants are all kName.
  if (used.count(opt.class_name) || looks_like_constant(opt.class_name))
    throw std::invalid_argument("codegen: class name " + opt.class_name +
                                ": a name that is none of the class's members (step, reset, "
                                "state, kStates, ...) expected, a member's name found");
  used.insert(opt.class_name);
  auto claim = [&](const std::string& name, const std::string& what) {
    check_name(name, what);
    if (looks_like_constant(name))
      throw std::invalid_argument("codegen: " + what + " '" + name +
                                  "' looks like a class constant (kName); choose another");
    if (!used.insert(name).second)
      throw std::invalid_argument("codegen: " + what + " '" + name +
                                  "' is used twice or clashes with the class API");
  };
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].name != generic[b])
      claim(blocks[b].name, std::string("label of the ") + blocks[b].what);
    if (!blocks[b].entries->empty() && int(blocks[b].entries->size()) != blocks[b].size)
      throw std::invalid_argument("codegen: labels of the " + std::string(blocks[b].what) + ": " +
                                  std::to_string(blocks[b].size) + " names expected, found " +
                                  std::to_string(blocks[b].entries->size()));
    for (const auto& e : *blocks[b].entries)
      claim(e, std::string("label in the ") + blocks[b].what);
  }

  return blocks;
}

// The header comment (provenance) up to the class's public constants.
void emit_preamble(std::ostringstream& o, const CodegenInput& in, const CodegenOptions& opt,
                   const HeaderParts& hp) {
  const int nx = hp.nx, nw = hp.nw, nf = hp.nf, N = hp.N, ny = hp.ny, m = hp.m;
  const auto& terms = hp.terms;
  const auto& ns = hp.ns;
  const auto& cont = hp.cont;
  const auto& disc = hp.disc;
  double largest = 0.0;
  for (const MatrixXd* M :
       std::initializer_list<const MatrixXd*>{&in.Lbar, &cont.M, &cont.Gc, &disc.Phi, &disc.Gamma})
    largest = std::max(largest, M->cwiseAbs().maxCoeff());

  o << "// " << opt.class_name
    << ".hpp: an anti-disturbance fault-tolerant filter (eq. (21) of Cao, Guo & Chen) generated "
       "by\n"
    << "// filtersynth " << comment_text(opt.generator_version)
    << " (`filtersynth codegen`). Do not edit: regenerate from the result JSON.\n//\n";
  for (const auto& line : in.provenance) o << "// " << comment_text(line) << "\n";
  o << "//\n// Dimensions: " << nx << " plant states, " << nw << " disturbance states, " << nf
    << " fault state" << (nf == 1 ? "" : "s") << ", " << ny << " outputs; " << terms.size()
    << " nonlinear terms";
  if (!terms.empty()) {
    o << " (";
    for (size_t k = 0; k < terms.size(); ++k) o << (k ? ", " : "") << terms[k].name;
    o << ")";
  }
  char dt_text[40];
  std::snprintf(dt_text, sizeof dt_text, "%.17g", opt.nominal_dt);
  o << ".\n// Nominal step " << dt_text
    << " s (Phi, Gamma precomputed; another dt recomputes them).\n";
  o << "// Self-contained: no heap allocation, no exceptions, no RTTI, no I/O; C++17.\n";
  o << "#pragma once\n\n#include <array>\n#include <cmath>\n#include <cstddef>\n\n";
  for (const auto& part : ns) o << "namespace " << part << " {\n";
  if (!ns.empty()) o << "\n";
  o << "/// The filter (21): with s = [x^; w^; wf^] and u = [y; g(x^); h(x^)],\n"
    << "///   s' = M s + Gc u,   M = Abar - Lbar Cbar,   Gc = [Lbar, Gbar, -Lbar H],   Lbar = "
       "P2^-1 R1 (Theorem 1).\n"
    << "/// Integration rule (the runtime filtersynth::filters::AdftFilter's): over each step y "
       "and the\n"
    << "/// nonlinear terms are held and the linear part is exact, s_{k+1} = Phi s_k + Gamma u_k "
       "with\n"
    << "/// [Phi Gamma; 0 I] = exp([M Gc; 0 0] dt) (exponential Euler), run as s + (Phi - I) s + "
       "Gamma u so\n"
    << "/// that slow poles survive single precision. u keeps only the terms that can\n"
    << "/// change s (a nonzero column of G or H and an expression not identically zero).\n"
    << "/// Scalar = float runs the same rule in single precision (docs/codegen.md gives the "
       "measured error).\n"
    << "/// Internally it runs in z = s / kStateScale (powers of two: exact in double, and no "
       "subnormal\n"
    << "/// float arithmetic on small states). An instance is not thread-safe; it holds\n"
    << "/// kStates * (kStates + kInputs + 2) + 1 Scalars and uses about 7 kStates^2 on the stack "
       "when dt changes.\n"
    << "template <typename Scalar = double>\n"
    << "class " << opt.class_name << " {\n public:\n";
  if (largest > 3.0e38)
    o << "  static_assert(sizeof(Scalar) >= sizeof(double), \"a constant of this filter exceeds "
         "the float range\");\n";
  o << "  /// Size of the filter state [x^; w^; wf^].\n  static constexpr std::size_t kStates = "
    << N << ";\n"
    << "  /// Size of the measurement y.\n  static constexpr std::size_t kOutputs = " << ny << ";\n"
    << "  /// Sizes of the blocks x^, w^, wf^.\n  static constexpr std::size_t kPlantStates = "
    << nx << ", kDisturbances = " << nw << ", kFaults = " << nf << ";\n"
    << "  /// Size of u = [y; active nonlinear terms].\n  static constexpr std::size_t kInputs = "
    << m << ";\n"
    << "  /// The step Phi and Gamma below belong to, s.\n  static constexpr Scalar kNominalDt = "
    << cpp_scalar_literal(opt.nominal_dt) << ";\n";
}

// The gains and model constants as static constexpr arrays.
void emit_constants(std::ostringstream& o, const CodegenInput& in, const HeaderParts& hp) {
  const int N = hp.N, ny = hp.ny;
  const auto& terms = hp.terms;
  const auto& cont = hp.cont;
  const auto& disc = hp.disc;
  const auto& sys = hp.sys;
  const MatrixXd& Hu = hp.Hu;
  emit_array(o, "Lbar = [L; K1; K2] = P2^-1 R1 (Theorem 1), kStates x kOutputs, row-major.",
             "kLbar", in.Lbar, "kStates * kOutputs");
  emit_array(o, "M = Abar - Lbar Cbar (1/s), kStates x kStates.", "kM", cont.M,
             "kStates * kStates");
  emit_array(o, "Gc: the columns of [Lbar, Gbar, -Lbar H] for u, kStates x kInputs.", "kGc",
             keep_columns(cont.Gc, ny, terms), "kStates * kInputs");
  emit_array(o, "Cbar = [C, D, Df], kOutputs x kStates.", "kCbar", sys.Cbar, "kOutputs * kStates");
  emit_array(o, "y^ = Cbar s + Hu u: the columns of H for u, kOutputs x kInputs.", "kHu", Hu,
             "kOutputs * kInputs");
  emit_array(
      o,
      "Phi - I with Phi = exp(M kNominalDt), kStates x kStates (the delta form: see discretise()).",
      "kPhiMinusIdentity", disc.Phi - MatrixXd::Identity(N, N), "kStates * kStates");
  emit_array(o, "Gamma = (int_0^kNominalDt exp(M t) dt) Gc, kStates x kInputs.", "kGamma",
             keep_columns(disc.Gamma, ny, terms), "kStates * kInputs");
  auto power_of_two = [](double scale) {
    return std::ldexp(1.0, std::max(-60, std::min(60, int(std::lround(std::log2(scale))))));
  };
  MatrixXd Ss(N, 1);
  for (int i = 0; i < N; ++i)
    Ss(i, 0) = in.state_scale.size() ? power_of_two(in.state_scale[i]) : 1.0;
  emit_array(
      o, "Powers of two nearest the problem's state units: the class runs in z = s / kStateScale.",
      "kStateScale", Ss.transpose(), "kStates");
  emit_array(o, "1 / kStateScale.", "kInverseStateScale", Ss.cwiseInverse().transpose(), "kStates");
}

// The body of step()'s state update (straight-line for small filters, loops otherwise).
std::string update_code(int N, int m) {
  // dz = (Phi_z - I) z + Gamma_z v, then z <- z + dz with the rounding error of that addition
  // carried into the next step (compensated summation: the per-step change of a slow state is far
  // below its size, and in float each plain addition would drop part of it). Small filters get
  // straight-line code (fast at -O2 as well as -O3; the loops need the vectoriser); every sum runs
  // in the same order either way.
  std::ostringstream update;
  if (N * (N + m) <= 2048) {
    update << "    // dz = carry + (Phi_z - I) z + Gamma_z v, unrolled.\n    std::array<Scalar, "
              "kStates> dz;\n";
    for (int i = 0; i < N; ++i) {
      update << "    dz[" << i << "] = carry_[" << i << "]";
      int count = 1;
      auto term = [&](const char* coefficient, int index, const char* vector, int k) {
        update << (count++ % 4 == 0 ? "\n            + " : " + ") << coefficient << "[" << index
               << "] * " << vector << "[" << k << "]";
      };
      for (int j = 0; j < N; ++j) term("delta_z_", j * N + i, "z_", j);
      for (int j = 0; j < m; ++j) term("gamma_z_", j * N + i, "v", j);
      update << ";\n";
    }
  } else {
    update << "    // dz = carry + (Phi_z - I) z + Gamma_z v, column by column (contiguous inner "
              "loops).\n"
           << "    std::array<Scalar, kStates> dz = carry_;\n"
           << "    for (std::size_t j = 0; j < kStates; ++j)\n"
           << "      for (std::size_t i = 0; i < kStates; ++i) dz[i] += delta_z_[j * kStates + i] "
              "* z_[j];\n"
           << "    for (std::size_t j = 0; j < kInputs; ++j)\n"
           << "      for (std::size_t i = 0; i < kStates; ++i) dz[i] += gamma_z_[j * kStates + i] "
              "* v[j];\n";
  }
  update << "    for (std::size_t i = 0; i < kStates; ++i) {  // z += dz, compensated (Kahan)\n"
         << "      Scalar sum = z_[i] + dz[i];\n"
         << "      carry_[i] = dz[i] - (sum - z_[i]);\n"
         << "      if (kSinglePrecision && (sum < Scalar(0) ? -sum : sum) < kTiny) sum = carry_[i] "
            "= Scalar(0);\n"
         << "      z_[i] = sum;\n"
         << "    }\n";
  return update.str();
}

// The block accessors (generic names, problem labels, per-entry labels).
void emit_accessors(std::ostringstream& o, const std::vector<Block>& blocks) {
  const std::vector<std::string> generic = generic_block_names();
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Block& bl = blocks[b];
    std::vector<std::string> names = {generic[b]};
    if (bl.name != generic[b]) names.push_back(bl.name);
    for (const auto& name : names) {
      if (name != generic[b]) {
        o << "  /// Same as " << generic[b] << "(), under the problem file's label.\n"
          << "  std::array<Scalar, " << bl.size << "> " << name << "() const noexcept { return "
          << generic[b] << "(); }\n";
        continue;
      }
      o << "\n  /// The " << bl.what;
      if (bl.size == 0) {
        o << " (empty: this plant has none).\n  std::array<Scalar, 0> " << name
          << "() const noexcept { return {}; }\n";
        continue;
      }
      o << " (state entries " << bl.offset << ".." << bl.offset + bl.size - 1 << ").\n"
        << "  std::array<Scalar, " << bl.size << "> " << name << "() const noexcept {\n"
        << "    std::array<Scalar, " << bl.size << "> out{};\n"
        << "    for (std::size_t i = 0; i < out.size(); ++i) out[i] = state()[" << bl.offset
        << " + i];\n"
        << "    return out;\n  }\n";
    }
    for (size_t i = 0; i < bl.entries->size(); ++i)
      o << "  /// State entry " << bl.offset + int(i) << " (" << bl.what << ").\n"
        << "  Scalar " << (*bl.entries)[i] << "() const noexcept { return state()["
        << bl.offset + int(i) << "]; }\n";
  }
}

// The private part: the nonlinear terms and the state members.
void emit_private(std::ostringstream& o, const HeaderParts& hp) {
  const int ny = hp.ny;
  const auto& terms = hp.terms;
  const auto& ns = hp.ns;
  o << kPrivate;
  o << "\n  // u[kOutputs..] = the active nonlinear terms at x^ = the first kPlantStates entries "
       "of z * kStateScale.\n"
    << "  static void nonlinear_terms(const std::array<Scalar, kStates>& z, std::array<Scalar, "
       "kInputs>& u) noexcept {\n";
  if (terms.empty()) {
    o << "    static_cast<void>(z);\n    static_cast<void>(u);\n";
  } else {
    o << "    std::array<Scalar, kPlantStates> x{};\n"
      << "    for (std::size_t i = 0; i < kPlantStates; ++i) x[i] = z[i] * kStateScale[i];\n"
      << "    static_cast<void>(x);  // unused when every term is constant\n";
    for (size_t k = 0; k < terms.size(); ++k)
      o << "    u[" << ny + int(k) << "] = " << terms[k].code << ";  // " << terms[k].name << "\n";
  }
  o << "  }\n\n"
    << "  std::array<Scalar, kStates> z_{};  // s / kStateScale\n"
    << "  std::array<Scalar, kStates> carry_{};  // rounding error of the last z update "
       "(compensated summation)\n"
    << "  mutable std::array<Scalar, kStates> x_{};  // s, physical units, valid unless x_stale_\n"
    << "  mutable bool x_stale_ = false;\n"
    << "  std::array<Scalar, kStates * kStates> delta_z_ = internal_delta(kPhiMinusIdentity);\n"
    << "  std::array<Scalar, kStates * kInputs> gamma_z_ = internal_gamma(kGamma);\n"
    << "  Scalar dt_ = kNominalDt;\n"
    << "  std::size_t rejected_steps_ = 0;\n"
    << "};\n";
  if (!ns.empty()) o << "\n";
  for (auto it = ns.rbegin(); it != ns.rend(); ++it) o << "}  // namespace " << *it << "\n";
}

}  // namespace

std::string generate_filter_header(const CodegenInput& in, const CodegenOptions& opt) {
  const HeaderParts hp = prepare_parts(in, opt);
  const std::vector<Block> blocks = accessor_blocks(in, opt, hp);
  std::ostringstream o;
  emit_preamble(o, in, opt, hp);
  emit_constants(o, in, hp);
  o << replace_all(replace_all(kBody, "@CLASS@", opt.class_name), "@UPDATE@",
                   update_code(hp.N, hp.m));
  emit_accessors(o, blocks);
  emit_private(o, hp);
  return o.str();
}

}  // namespace filtersynth::filters
