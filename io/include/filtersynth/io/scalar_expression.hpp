#pragma once
// The scalar expression language of problem files (docs/problem_files.md): numbers, + - * / ^,
// parentheses, functions and unit constants ("0.05*deg/h", "50*ug"), evaluated to doubles,
// compiled to vector functions of x1..xn (the nonlinearities g, h) or translated to C++ for the
// code generator. Needs no YAML: the code generator uses it on its own.

#include "filtersynth/lmi/expression.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// Evaluates a scalar expression: numbers, + - * / ^, parentheses, unary minus, functions
/// sin cos tan sqrt exp log abs, the built-in constants pi, e, rad (1), deg, arcmin, arcsec,
/// s (1), min (60), h (3600), g0 (9.80665), mg and ug (1e-3 and 1e-6 times g when the file
/// defines g, else times g0), and the names in `symbols` (which take precedence). Numbers are
/// decimal (no hex, inf or nan); an expression nests at most 200 levels (parentheses, signs,
/// powers and chains of operators all count), which bounds the recursion of the parser and of
/// every evaluation whatever the input.
/// @throws std::invalid_argument naming the expression (cut to 80 characters), the position and
/// what was expected.
double evaluate_expression(const std::string& text,
                           const std::map<std::string, double>& symbols = {});

/// A parsed vector expression f(x) in the variables x1..xn (for the nonlinearities g, h).
using VectorFunction = std::function<Vector(const Vector&)>;
/// Compiles one expression per output entry. @throws std::invalid_argument as above.
VectorFunction compile_vector_function(const std::vector<std::string>& entries, int n,
                                       const std::map<std::string, double>& symbols);

/// One expression of the nonlinearity language translated to C++17, for the code generator.
struct CppExpression {
  /// In the template parameter `Scalar` and an array `x` (x1 is x[0]); numbers are written
  /// `Scalar(...)` with 17 significant digits, functions as std::sin etc., integer powers as
  /// `power(base, k)` (defined by the generated class), other powers as std::pow.
  std::string code;
  bool constant = true;  ///< No variable occurs (sub-expressions without variables are folded).
  double value = 0.0;    ///< The value when constant.
};
/// @throws std::invalid_argument as evaluate_expression, and on a variable outside x1..xn.
/// `Scalar(<v with 17 significant digits>)`: a C++ literal that round-trips a double and never
/// promotes a float Scalar to double.
std::string cpp_scalar_literal(double v);
CppExpression expression_to_cpp(const std::string& text, int n,
                                const std::map<std::string, double>& symbols);

}  // namespace filtersynth::synthesis
