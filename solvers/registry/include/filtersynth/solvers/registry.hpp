#pragma once
// Back-ends by name. The lmi layer knows no back-end, so the one place that sees every
// SdpSolver implementation is this small target (filtersynth::solver_registry), used by the
// command line (--solver) and by the shared conformance tests, which run over solver_names():
// a new back-end is one entry in registry.cpp and gets the whole shared set.

#include "filtersynth/solvers/csdp_solver.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"

#include <memory>
#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// Name of the default back-end, filtersynth's own.
inline constexpr const char* kDefaultSolver = "ipopt-logdet";

/// Options of every back-end; make_solver() hands the chosen back-end its own struct.
struct SolverOptions {
  IpoptLogDetSolver::Options ipopt_logdet;  ///< For "ipopt-logdet".
  CsdpSolver::Options csdp;                 ///< For "csdp".
};

/// The names make_solver() accepts, the default first: {"ipopt-logdet", "csdp"}.
std::vector<std::string> solver_names();

/// The back-end called `name`, with its options from `options`.
/// @throws std::invalid_argument naming `name` and the accepted names when it is unknown.
std::unique_ptr<SdpSolver> make_solver(const std::string& name, const SolverOptions& options = {});

}  // namespace filtersynth::synthesis
