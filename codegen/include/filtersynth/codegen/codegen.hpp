#pragma once
// The code generator: a synthesised ADFT filter (21) as one self-contained C++17 header with a
// `template <typename Scalar = double> class`, for deployment without the framework
// (docs/codegen.md). The generated class runs the same integration rule as the runtime
// AdftFilter (adft_filter.hpp) with the same Phi and Gamma at the nominal step.

#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/theorem1/plant.hpp"

#include <map>
#include <string>
#include <vector>

namespace filtersynth::filters {

/// Everything the generated class is made of.
struct CodegenInput {
  synthesis::Plant plant;  ///< A, G, B, C, H, D, W, Bf, Df are used (validated).
  Eigen::MatrixXd Lbar;    ///< (nx + nw + nf) x p gain of Theorem 1.
  /// The nonlinearities g, h of (14) as expressions in x1..xnx (problem_file.hpp's language), one
  /// per column of G and H.
  std::vector<std::string> g, h;
  std::map<std::string, double> constants;  ///< Names the expressions may use.
  synthesis::StateLabels labels;            ///< Accessor names.
  std::vector<std::string> provenance;  ///< Lines for the header comment (control bytes escaped).
  /// Typical sizes of the filter states (the problem's units; empty: all 1). The class
  /// runs internally in z = s / 2^round(log2 size): a power-of-two scaling is exact, so double
  /// results do not change, and in float it keeps small states (rad/s drifts of 1e-7) away from
  /// subnormal numbers, which are slow and inaccurate.
  Eigen::VectorXd state_scale;
};

/// How to emit it.
struct CodegenOptions {
  std::string class_name;    ///< A C++ identifier.
  std::string name_space;    ///< Identifiers separated by "::" (may be empty: global namespace).
  double nominal_dt = 0.01;  ///< s; Phi and Gamma for this step are constants of the class.
  std::string generator_version;  ///< Written into the header comment.
};

/// The header text. @throws std::invalid_argument naming the input that is wrong: a class or
/// namespace that is not a C++ identifier (or is a keyword or reserved), sizes that do not match,
/// non-finite numbers, a missing or malformed nonlinearity, clashing accessor names, a class name
/// that is one of the class's members (step, reset, state, kStates, ...), dt <= 0.
std::string generate_filter_header(const CodegenInput& input, const CodegenOptions& options);

/// True for a C++ identifier that is neither a keyword nor reserved (leading underscore + capital,
/// or a double underscore).
bool is_cpp_identifier(const std::string& name);

}  // namespace filtersynth::filters
