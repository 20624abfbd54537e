#include "filtersynth/io/scalar_expression.hpp"

#include "filtersynth/lmi/input_limits.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

// ---------- Expressions: a small recursive-descent parser into an AST.
// Nesting is bounded (kMaxExpressionDepth levels of the tree, so parentheses, unary signs, powers
// and long chains of + - * / all count): the parser and the recursive evaluator and translator
// below never go deeper than that, whatever the input.
constexpr int kMaxExpressionDepth = 200;

struct Node {
  enum Kind { kNum, kVar, kNeg, kAdd, kSub, kMul, kDiv, kPow, kCall } kind = kNum;
  double value = 0.0;
  int var = -1;
  int depth = 1;  // of the subtree
  std::string fn;
  std::unique_ptr<Node> a, b;
};

class Parser {
 public:
  Parser(const std::string& text, const std::map<std::string, double>& symbols, int nvars)
      : s_(text), sym_(symbols), nvars_(nvars) {}

  std::unique_ptr<Node> parse() {
    skip();
    if (i_ == s_.size()) fail("an expression expected, nothing found");
    auto n = expr();
    skip();
    if (i_ != s_.size())
      fail("an operator or the end expected, '" + std::string(1, s_[i_]) + "' found");
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("expression " + quoted_token(s_) + ": " + what + " at position " +
                                std::to_string(i_ + 1));
  }
  // One level of recursion of the parser; refuses to go deeper than kMaxExpressionDepth.
  struct Level {
    explicit Level(Parser* p) : p_(p) {
      if (++p_->level_ > kMaxExpressionDepth)
        p_->fail("nesting deeper than " + std::to_string(kMaxExpressionDepth) +
                 " levels (the limit of the expression language)");
    }
    ~Level() { --p_->level_; }
    Parser* p_;
  };
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  std::unique_ptr<Node> node(Node::Kind k, std::unique_ptr<Node> a,
                             std::unique_ptr<Node> b = nullptr) {
    auto n = std::make_unique<Node>();
    n->kind = k, n->a = std::move(a), n->b = std::move(b);
    n->depth = 1 + std::max(n->a ? n->a->depth : 0, n->b ? n->b->depth : 0);
    if (n->depth > kMaxExpressionDepth)
      fail("nesting deeper than " + std::to_string(kMaxExpressionDepth) +
           " levels (the limit of the expression language)");
    return n;
  }
  std::unique_ptr<Node> expr() {
    Level level(this);
    auto n = term();
    for (;;) {
      if (eat('+'))
        n = node(Node::kAdd, std::move(n), term());
      else if (eat('-'))
        n = node(Node::kSub, std::move(n), term());
      else
        return n;
    }
  }
  std::unique_ptr<Node> term() {
    auto n = unary();
    for (;;) {
      if (eat('*'))
        n = node(Node::kMul, std::move(n), unary());
      else if (eat('/'))
        n = node(Node::kDiv, std::move(n), unary());
      else
        return n;
    }
  }
  std::unique_ptr<Node> unary() {
    Level level(this);
    if (eat('-')) return node(Node::kNeg, unary());
    if (eat('+')) return unary();
    return power();
  }
  std::unique_ptr<Node> power() {
    auto n = primary();
    if (eat('^')) return node(Node::kPow, std::move(n), unary());  // right-associative
    return n;
  }
  // A decimal number: digits with at most one '.', an optional exponent (no hex, inf or nan).
  std::unique_ptr<Node> number() {
    const size_t b = i_;
    auto digits = [&] {
      const size_t s = i_;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      return i_ - s;
    };
    size_t n = digits();
    if (i_ < s_.size() && s_[i_] == '.') ++i_, n += digits();
    if (n == 0) fail("a number expected, '.' found");
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      const size_t e = i_++;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (digits() == 0) i_ = e;  // no exponent digits: "2e" is refused just below
    }
    if (i_ < s_.size() &&
        (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '.'))
      fail("a number expected, " + quoted_token(s_.substr(b, i_ + 1 - b)) + " found");
    const std::string text = s_.substr(b, i_ - b);
    const double v = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(v)) fail("a finite number expected, " + quoted_token(text) + " found");
    auto out = std::make_unique<Node>();
    out->value = v;
    return out;
  }
  std::unique_ptr<Node> primary() {
    skip();
    if (i_ >= s_.size()) fail("a number, a name or '(' expected, the end found");
    if (eat('(')) {
      auto n = expr();
      if (!eat(')')) fail("')' expected");
      return n;
    }
    const char c = s_[i_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t b = i_;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
        ++i_;
      const std::string name = s_.substr(b, i_ - b);
      if (eat('(')) {
        static const char* fns[] = {"sin", "cos", "tan", "sqrt", "exp", "log", "abs"};
        bool known = false;
        for (const char* f : fns) known = known || name == f;
        if (!known)
          fail("a function (sin cos tan sqrt exp log abs) expected, " + quoted_token(name) +
               " found");
        auto arg = expr();
        if (!eat(')')) fail("')' expected");
        auto n = node(Node::kCall, std::move(arg));
        n->fn = name;
        return n;
      }
      if (nvars_ > 0 && name.size() > 1 && name[0] == 'x' &&
          name.find_first_not_of("0123456789", 1) == std::string::npos) {
        const long k = name.size() <= 10 ? std::stol(name.substr(1)) : 0;
        if (k < 1 || k > nvars_)
          fail("a variable x1..x" + std::to_string(nvars_) + " expected, " + quoted_token(name) +
               " found");
        auto n = std::make_unique<Node>();
        n->kind = Node::kVar, n->var = int(k - 1);
        return n;
      }
      auto n = std::make_unique<Node>();
      n->value = lookup(name);
      return n;
    }
    fail("a number, a name or '(' expected, '" + std::string(1, c) + "' found");
  }
  double lookup(const std::string& name) const {
    if (auto it = sym_.find(name); it != sym_.end()) return it->second;
    const double pi = 3.14159265358979323846;
    const double g = sym_.count("g") ? sym_.at("g") : 9.80665;
    const std::map<std::string, double> builtin = {
        {"pi", pi},        {"e", std::exp(1.0)},   {"rad", 1.0},
        {"deg", pi / 180}, {"arcmin", pi / 10800}, {"arcsec", pi / 648000},
        {"s", 1.0},        {"min", 60.0},          {"h", 3600.0},
        {"g0", 9.80665},   {"mg", 1e-3 * g},       {"ug", 1e-6 * g}};
    if (auto it = builtin.find(name); it != builtin.end()) return it->second;
    fail("a known name (a constant of the file, pi, e, deg, ...) expected, " + quoted_token(name) +
         " found");
  }

  const std::string& s_;
  const std::map<std::string, double>& sym_;
  int nvars_;
  size_t i_ = 0;
  int level_ = 0;
};

double eval(const Node& n, const Vector* x) {
  switch (n.kind) {
    case Node::kNum:
      return n.value;
    case Node::kVar:
      return (*x)[n.var];
    case Node::kNeg:
      return -eval(*n.a, x);
    case Node::kAdd:
      return eval(*n.a, x) + eval(*n.b, x);
    case Node::kSub:
      return eval(*n.a, x) - eval(*n.b, x);
    case Node::kMul:
      return eval(*n.a, x) * eval(*n.b, x);
    case Node::kDiv:
      return eval(*n.a, x) / eval(*n.b, x);
    case Node::kPow:
      return std::pow(eval(*n.a, x), eval(*n.b, x));
    case Node::kCall: {
      const double v = eval(*n.a, x);
      if (n.fn == "sin") return std::sin(v);
      if (n.fn == "cos") return std::cos(v);
      if (n.fn == "tan") return std::tan(v);
      if (n.fn == "sqrt") return std::sqrt(v);
      if (n.fn == "exp") return std::exp(v);
      if (n.fn == "log") return std::log(v);
      return std::abs(v);
    }
  }
  return 0.0;
}

bool has_variable(const Node& n) {
  if (n.kind == Node::kVar) return true;
  return (n.a && has_variable(*n.a)) || (n.b && has_variable(*n.b));
}

// C++ for n; every operand is parenthesised, so precedence never depends on C++'s rules.
std::string to_cpp(const Node& n) {
  if (!has_variable(n)) {
    const double v = eval(n, nullptr);
    return v < 0 ? "(" + cpp_scalar_literal(v) + ")" : cpp_scalar_literal(v);
  }
  switch (n.kind) {
    case Node::kVar:
      return "x[" + std::to_string(n.var) + "]";
    case Node::kNeg:
      return "(-" + to_cpp(*n.a) + ")";
    case Node::kAdd:
      return "(" + to_cpp(*n.a) + " + " + to_cpp(*n.b) + ")";
    case Node::kSub:
      return "(" + to_cpp(*n.a) + " - " + to_cpp(*n.b) + ")";
    case Node::kMul:
      return "(" + to_cpp(*n.a) + " * " + to_cpp(*n.b) + ")";
    case Node::kDiv:
      return "(" + to_cpp(*n.a) + " / " + to_cpp(*n.b) + ")";
    case Node::kPow: {
      if (!has_variable(*n.b)) {
        const double k = eval(*n.b, nullptr);
        if (k == std::floor(k) && std::abs(k) <= 64)
          return "power(" + to_cpp(*n.a) + ", " + std::to_string(int(k)) + ")";
      }
      return "std::pow(" + to_cpp(*n.a) + ", " + to_cpp(*n.b) + ")";
    }
    case Node::kCall:
      return "std::" + n.fn + "(" + to_cpp(*n.a) + ")";
    case Node::kNum:
      break;
  }
  return cpp_scalar_literal(n.value);
}

}  // namespace

double evaluate_expression(const std::string& text, const std::map<std::string, double>& symbols) {
  Parser p(text, symbols, 0);
  const auto ast = p.parse();
  return eval(*ast, nullptr);
}

VectorFunction compile_vector_function(const std::vector<std::string>& entries, int n,
                                       const std::map<std::string, double>& symbols) {
  auto asts = std::make_shared<std::vector<std::shared_ptr<Node>>>();
  for (const auto& e : entries) {
    Parser p(e, symbols, n);
    asts->push_back(std::shared_ptr<Node>(p.parse().release()));
  }
  return [asts, n](const Vector& x) {
    if (x.size() != n)
      throw std::invalid_argument("nonlinearity: x must have " + std::to_string(n) + " entries");
    Vector out(Eigen::Index(asts->size()));
    for (size_t i = 0; i < asts->size(); ++i) out[Eigen::Index(i)] = eval(*(*asts)[i], &x);
    return out;
  };
}

std::string cpp_scalar_literal(double v) {
  if (!std::isfinite(v))
    throw std::invalid_argument("a C++ literal for a non-finite value (" + std::to_string(v) +
                                ") was requested");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // a floating literal, never an int
  return "Scalar(" + s + ")";
}

CppExpression expression_to_cpp(const std::string& text, int n,
                                const std::map<std::string, double>& symbols) {
  Parser p(text, symbols, n);
  const auto ast = p.parse();
  CppExpression out;
  out.constant = !has_variable(*ast);
  if (out.constant) out.value = eval(*ast, nullptr);
  out.code = to_cpp(*ast);
  return out;
}

}  // namespace filtersynth::synthesis
