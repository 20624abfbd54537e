#pragma once
// Plant families (docs/sweeps.md, "Sweep files"): a sweep file is a YAML file whose only
// top-level key is `sweep`. It lists problem files (`plants`) and problem files with ranges of
// their constants (`families`, every combination). A plant with overridden constants is
// written as a problem file of its own, DIR/plants/p<k>.yaml (the source with those constants
// replaced), which its `synth` children read; every plant is read and checked before anything
// is written.

#include "sweep_plan.hpp"

#include <string>
#include <utility>
#include <vector>

namespace filtersynth::cli {

/// A plant as a sweep file names it, before it is read.
struct PlantSpec {
  std::string name;    ///< Tag in the results (default: the file's stem, with the values).
  std::string source;  ///< The problem file (absolute).
  std::vector<std::pair<std::string, std::string>> constants;  ///< Overrides (name, expression).
};

/// True when the file's first key (ignoring comments and blank lines) is `sweep:`.
bool is_sweep_file(const std::string& path);

/// The plants of a sweep file; relative problem paths are relative to the sweep file.
/// @throws std::invalid_argument naming the file and the key path
/// ("sweep.families[0].constants.a").
std::vector<PlantSpec> read_sweep_file(const std::string& path);

/// The one plant of a plain problem file, named after its stem.
PlantSpec plain_plant(const std::string& problem);

/// Reads and checks each plant (read_problem_file, and each setting's supply rate for its
/// sizes) without writing into `dir`; plants with overrides get problem = DIR/plants/p<k>.yaml
/// and their text in *texts (empty for plain files), to be written by write_plant_files.
/// @throws std::invalid_argument naming the plant and what is wrong.
std::vector<SweepPlant> check_plants(const std::vector<PlantSpec>& specs,
                                     const std::vector<SweepSetting>& settings,
                                     const std::string& dir, std::vector<std::string>* texts);

/// Writes the texts of check_plants into DIR/plants/ (atomically).
void write_plant_files(const std::vector<SweepPlant>& plants,
                       const std::vector<std::string>& texts);

/// Reads each plant's problem file again and checks it against the plan: same sha256 (the file
/// did not change since the sweep started) and valid for every setting.
/// @throws std::invalid_argument naming the plant and the two hashes.
void verify_plants(const SweepPlan& plan);

}  // namespace filtersynth::cli
