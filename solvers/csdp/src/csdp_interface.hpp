#pragma once
// Internal adapter between filtersynth's canonical form and CSDP's C data structures (never
// included by users; CSDP's headers stay inside csdp_interface.cpp). See csdp_solver.hpp for
// the mapping.

#include "filtersynth/solvers/csdp_solver.hpp"

#include <Eigen/Dense>

#include <vector>

namespace filtersynth::synthesis::internal {

/// What one call of CSDP's sdp() returned, copied out of CSDP's memory (which is freed).
struct CsdpRun {
  int return_code = -1;               ///< sdp()'s return code.
  double primal_objective = 0.0;      ///< pobj (c0 included).
  double dual_objective = 0.0;        ///< dobj (c0 included).
  Eigen::VectorXd y;                  ///< One entry per kept variable.
  std::vector<Eigen::MatrixXd> X, Z;  ///< One dense matrix per block of the problem.
  int iterations = 0;                 ///< user_exit calls on the iterate (one per iteration).
  bool timed_out = false;             ///< user_exit stopped CSDP at the time limit.
  std::vector<CsdpIterate> iterates;
  std::vector<Eigen::VectorXd> iterate_y;  ///< y of every iterate (kept variables), in order.
};

/// Solves p restricted to the variables `kept` (0-based, each with a non-zero coefficient in
/// some block, at least one) with CSDP, with `options` passed to sdp() directly and the time
/// limit counted from now. Allocates CSDP's problem and workspace and frees all of it on
/// every path.
/// @throws std::bad_alloc when CSDP's storage cannot be allocated.
CsdpRun run_csdp(const SdpProblem& p, const std::vector<int>& kept,
                 const CsdpSolver::Options& options, double time_limit);

}  // namespace filtersynth::synthesis::internal
