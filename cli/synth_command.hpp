#pragma once
// `filtersynth synth`, `search`, `export-sdpa` and `certify`: Theorem 1 from a YAML
// problem file to a self-contained result JSON, and its independent re-check.

#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/theorem1/design.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace filtersynth::cli {

/// Registers synth, search, export-sdpa and certify; callbacks store their exit status in
/// *exit_code.
void add_synth_commands(CLI::App& app, int* exit_code);

}  // namespace filtersynth::cli
