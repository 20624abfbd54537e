#pragma once
// `filtersynth sweep PROBLEM.yaml --out DIR`: a grid over supply-rate settings x alpha x lambda,
// each point solved by a `filtersynth synth` child process (Ipopt with MUMPS is not thread-safe,
// processes are), --jobs at a time, with a progress bar; writes DIR/sweep.csv, DIR/sweep.json,
// DIR/runs/*.json and DIR/gamma_vs_alpha.png (gnuplot).

#include <CLI/CLI.hpp>

namespace filtersynth::cli {

/// Registers `sweep`; the callback stores its exit status in *exit_code.
void add_sweep_command(CLI::App& app, int* exit_code);

}  // namespace filtersynth::cli
