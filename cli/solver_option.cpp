#include "solver_option.hpp"

namespace filtersynth::cli {

CLI::Option* add_solver_option(CLI::App* cmd, std::string* name) {
  std::string names;
  for (const auto& n : synthesis::solver_names()) names += (names.empty() ? "" : ", ") + n;
  return cmd
      ->add_option("--solver", *name,
                   "SDP back-end: " + names + " (default " + synthesis::kDefaultSolver + ")")
      ->check(CLI::IsMember(synthesis::solver_names()));
}

std::unique_ptr<synthesis::SdpSolver> make_cli_solver(const std::string& name, double time_limit,
                                                      int verbosity,
                                                      synthesis::SolverOptions options) {
  options.ipopt_logdet.time_limit = time_limit;
  options.ipopt_logdet.verbosity = verbosity;
  options.csdp.time_limit = time_limit;
  options.csdp.print_level = verbosity >= 1 ? 1 : 0;
  return synthesis::make_solver(name, options);
}

}  // namespace filtersynth::cli
