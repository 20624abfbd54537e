#pragma once
// Human-writable YAML problem files (docs/problem_files.md): the plant (14)-(15), the supply
// rate, the tuning parameters, the objective and the units, with numeric entries written as
// expressions ("0.01*pi/648000", "1e-5*g", "0.05*deg/h", "50*ug") and matrix helpers
// (diag, identity, zeros, blocks, scaled).

#include "filtersynth/io/scalar_expression.hpp"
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

/// Reads and validates a problem file. @throws std::invalid_argument with the file name and the
/// YAML key path of the offending entry ("plant.A: row 2 has 2 entries, 3 expected").
ProblemFile read_problem_file(const std::string& path);

}  // namespace filtersynth::synthesis
