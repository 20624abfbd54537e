#pragma once
// `filtersynth synth`, `filtersynth export-sdpa` and `filtersynth certify`: Theorem 1 from a YAML
// problem file to a self-contained result JSON, and its independent re-check.

#include "filtersynth/synthesis/design.hpp"
#include "filtersynth/synthesis/problem_file.hpp"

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

/// The plant matrices the filter (21) needs (A, G, B, C, H, D, W, Bf, Df), the gain Lbar, the
/// nonlinearities and the state labels, read back from a result JSON (from its augmented matrices
/// and dimensions). Used to build the runtime ADFT filter and the generated one from a synthesis
/// result. @throws std::invalid_argument naming what is missing or malformed.
struct FilterData {
  synthesis::Plant plant;
  synthesis::Matrix Lbar;
  std::vector<std::string> g_text, h_text;   ///< Expressions in x1..xnx (empty without nonlinearity).
  std::map<std::string, double> constants;   ///< Names they use.
  synthesis::VectorFunction g, h;            ///< Compiled from g_text, h_text.
  synthesis::StateLabels labels;
};
FilterData filter_data_from_result(const nlohmann::json& result);

}  // namespace filtersynth::cli
