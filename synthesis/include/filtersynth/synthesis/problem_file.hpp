#pragma once
// Human-writable YAML problem files (docs/problem_files.md): the plant (14)-(15), the supply
// rate, the tuning parameters, the objective and the units, with numeric entries written as
// expressions ("0.01*pi/648000", "1e-5*g", "0.05*deg/h", "50*ug") and matrix helpers
// (diag, identity, zeros, blocks, scaled).

#include "filtersynth/synthesis/design.hpp"

#include <functional>
#include <map>
#include <string>

namespace filtersynth::synthesis {

/// Evaluates a scalar expression: numbers, + - * / ^, parentheses, unary minus, functions
/// sin cos tan sqrt exp log abs, the built-in constants pi, e, rad (1), deg, arcmin, arcsec,
/// s (1), min (60), h (3600), g0 (9.80665), mg and ug (1e-3 and 1e-6 times g when the file
/// defines g, else times g0), and the names in `symbols` (which take precedence).
/// @throws std::invalid_argument naming the expression, the position and what was expected.
double evaluate_expression(const std::string& text, const std::map<std::string, double>& symbols = {});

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
CppExpression expression_to_cpp(const std::string& text, int n, const std::map<std::string, double>& symbols);

/// Names for the filter state blocks [x^; w^; wf^], used by the code generator's accessors.
/// Empty entry lists mean "no per-entry accessors".
struct StateLabels {
  std::string state_block = "plant_state", disturbance_block = "disturbance", fault_block = "fault";
  std::vector<std::string> state, disturbance, fault;
};

/// Everything a problem file describes.
struct ProblemFile {
  std::string path;
  std::string sha256;  ///< Of the file's bytes (provenance of results).
  std::map<std::string, double> constants;
  Plant plant;
  DesignOptions options;
  /// Optional nonlinearities for the Lipschitz sampling certificate, with the box region of x.
  std::vector<std::string> g_text, h_text;
  Vector region_lower, region_upper;
  VectorFunction g, h;
  StateLabels labels;  ///< From the optional `labels` key.
};

/// Reads and validates a problem file. @throws std::invalid_argument with the file name and the
/// YAML key path of the offending entry ("plant.A: row 2 has 2 entries, 3 expected").
ProblemFile read_problem_file(const std::string& path);

}  // namespace filtersynth::synthesis
