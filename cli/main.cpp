// The filtersynth command line. Every error ends with one line on stderr and a non-zero status.

#include "codegen_command.hpp"
#include "sdp_command.hpp"
#include "sweep_command.hpp"
#include "synth_command.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"filtersynth: robust estimator synthesis by convex optimisation"};
  app.require_subcommand(1);
  int exit_code = 0;
  filtersynth::cli::add_sdp_command(app, &exit_code);
  filtersynth::cli::add_synth_commands(app, &exit_code);
  filtersynth::cli::add_sweep_command(app, &exit_code);
  filtersynth::cli::add_codegen_command(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "filtersynth: error: %s\n", e.what());
    return 2;
  }
  return exit_code;
}
