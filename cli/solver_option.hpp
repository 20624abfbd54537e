#pragma once
// `--solver csdp|ipopt-logdet` of the sdp, synth, search and sweep commands: the back-end by
// name (solvers/registry), with the limits every back-end has.

#include "filtersynth/solvers/registry.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace filtersynth::cli {

/// Adds `--solver NAME` to cmd, checked against synthesis::solver_names() (CLI::IsMember);
/// *name keeps its value (synthesis::kDefaultSolver) when the option is not given.
CLI::Option* add_solver_option(CLI::App* cmd, std::string* name);

/// The back-end `name` with `options`, after setting the limits both back-ends have: the time
/// limit (s) and the verbosity (the Ipopt back-end's level; CSDP's print_level 1 when
/// verbosity >= 1, which CSDP writes to stdout).
/// @throws std::invalid_argument for an unknown name (synthesis::make_solver).
std::unique_ptr<synthesis::SdpSolver> make_cli_solver(const std::string& name, double time_limit,
                                                      int verbosity,
                                                      synthesis::SolverOptions options = {});

}  // namespace filtersynth::cli
