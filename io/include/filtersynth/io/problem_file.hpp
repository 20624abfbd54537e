#pragma once
// Human-writable YAML problem files (docs/problem_files.md): the plant (14)-(15), the supply
// rate, the tuning parameters, the objective and the units, with numeric entries written as
// expressions ("0.01*pi/648000", "1e-5*g", "0.05*deg/h", "50*ug") and matrix helpers
// (diag, identity, zeros, blocks, scaled).

#include "filtersynth/io/scalar_expression.hpp"
#include "filtersynth/lmi/input_limits.hpp"
#include "filtersynth/theorem1/design.hpp"

#include <functional>
#include <map>
#include <string>

namespace filtersynth::synthesis {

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

/// Reads and validates a problem file (a regular file: see read_input_file).
/// @throws std::invalid_argument "FILE[:LINE]: key.path: what was expected, what was found"
/// ("paper.yaml:12: plant.A: row 2 has 2 entries, 3 expected"), also for a limit of `limits`
/// passed (nesting, aliases expanded, matrix sizes: checked before anything is allocated).
ProblemFile read_problem_file(const std::string& path, const InputLimits& limits = {});
/// Parses the text of a problem file; `source` names it in messages (and becomes `path`). Keys
/// must be known where they stand (`theta` only with setting dissipative, ...) and appear once.
/// @throws std::invalid_argument as read_problem_file.
ProblemFile parse_problem_file(const std::string& text, const std::string& source,
                               const InputLimits& limits = {});

}  // namespace filtersynth::synthesis
