// The filtersynth command line. Every error ends with one line on stderr naming the input and a
// non-zero status (2 for bad input); exceptions of the libraries underneath (out of memory,
// YAML, JSON, conversions) are caught here and reported the same way.

#include "codegen_command.hpp"
#include "option_checks.hpp"
#include "sdp_command.hpp"
#include "sweep_command.hpp"
#include "synth_command.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <new>

namespace {

int report(const std::string& what) {
  std::fprintf(stderr, "%s\n", filtersynth::cli::error_line(what).c_str());
  return 2;
}

}  // namespace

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
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return report(e.what());
  } catch (const std::bad_alloc&) {
    return report("out of memory (an input asks for more than this machine has; see --limit)");
  } catch (const std::exception& e) {
    return report(e.what());
  }
  return exit_code;
}
