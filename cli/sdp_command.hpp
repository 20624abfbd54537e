#pragma once
// `filtersynth sdp FILE.dat-s [--json OUT.json]`: filtersynth as a stand-alone SDP solver.

#include <CLI/CLI.hpp>

namespace filtersynth::cli {

/// Registers the `sdp` subcommand; the callback stores its exit status in *exit_code.
void add_sdp_command(CLI::App& app, int* exit_code);

}  // namespace filtersynth::cli
