#pragma once
// `filtersynth synth`, `filtersynth export-sdpa` and `filtersynth certify`: Theorem 1 from a YAML
// problem file to a self-contained result JSON, and its independent re-check.

#include "filtersynth/synthesis/design.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace filtersynth::cli {

/// Registers synth, export-sdpa and certify; callbacks store their exit status in *exit_code.
void add_synth_commands(CLI::App& app, int* exit_code);

/// The self-contained result JSON of issue #3: status, gamma, objective, setting with Q, S, R,
/// alpha, lambdas, Lbar, L, K1, K2, P1, P2, R1, every matrix of LMI (29) and the certificates.
nlohmann::json design_to_json(const synthesis::Design& d, const synthesis::AugmentedSystem& sys,
                              const synthesis::DesignOptions& options, const std::string& problem_path,
                              const std::string& problem_sha256);

}  // namespace filtersynth::cli
