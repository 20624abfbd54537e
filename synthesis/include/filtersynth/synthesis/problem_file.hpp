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
};

/// Reads and validates a problem file. @throws std::invalid_argument with the file name and the
/// YAML key path of the offending entry ("plant.A: row 2 has 2 entries, 3 expected").
ProblemFile read_problem_file(const std::string& path);

}  // namespace filtersynth::synthesis
