#pragma once
// `filtersynth codegen`: a synthesis result JSON to a self-contained C++17 filter header
// (filters/codegen.hpp, docs/codegen.md).

#include "filtersynth/codegen/codegen.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace filtersynth::cli {

/// Registers codegen; its callback stores the exit status (0 written) in *exit_code. Bad input
/// throws std::invalid_argument (exit status 2 from main, nothing written).
void add_codegen_command(CLI::App& app, int* exit_code);

/// The generator's input from a result JSON written by `filtersynth synth` or `search`.
/// @throws std::invalid_argument unless the result is usable (a certified gain) and complete:
/// every matrix, and one expression per column of G and H.
filters::CodegenInput codegen_input_from_result(const nlohmann::json& result,
                                                const std::string& source);

}  // namespace filtersynth::cli
