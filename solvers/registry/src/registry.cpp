#include "filtersynth/solvers/registry.hpp"

#include <functional>
#include <stdexcept>
#include <utility>

namespace filtersynth::synthesis {
namespace {

using Factory = std::function<std::unique_ptr<SdpSolver>(const SolverOptions&)>;

// One line per back-end, the default first.
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> table{
      {"ipopt-logdet",
       [](const SolverOptions& o) { return std::make_unique<IpoptLogDetSolver>(o.ipopt_logdet); }},
      {"csdp", [](const SolverOptions& o) { return std::make_unique<CsdpSolver>(o.csdp); }},
  };
  return table;
}

}  // namespace

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<SdpSolver> make_solver(const std::string& name, const SolverOptions& options) {
  for (const auto& [known, factory] : registry())
    if (known == name) return factory(options);
  std::string list;
  for (const auto& known : solver_names()) list += (list.empty() ? "" : ", ") + known;
  throw std::invalid_argument("solver '" + name + "': unknown back-end; one of " + list +
                              " expected");
}

}  // namespace filtersynth::synthesis
