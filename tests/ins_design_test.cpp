// The Theorem 1 design of the INS example (a few seconds in Release; label slow).

#include "ins_experiment.hpp"

#include "filtersynth/solvers/ipopt_logdet_solver.hpp"

#include <gtest/gtest.h>

using namespace filtersynth;

// Issue #4/#3: the INS design of the example gives a useful filter. Started from the paper's
// initial misalignment, the angle part of the linear error system falls below 5 % of its
// initial size, and stays there, within the 150 s before the faults (exact matrix exponential).
TEST(InsDesign, TheoremOneDesignSettlesBeforeTheFaults) {
  models::InsModelConfig m;
  const auto sys = synthesis::augment(models::ins_plant(m));
  synthesis::IpoptLogDetSolver::Options so;
  so.time_limit = 100;
  const auto d = synthesis::synthesize(sys, examples::paper_design_options(),
                                       synthesis::IpoptLogDetSolver(so));
  ASSERT_TRUE(d.is_usable()) << synthesis::to_string(d.status) << ": " << d.message;
  const double ts =
      synthesis::settling_time(sys.Abar - d.Lbar * sys.Cbar, *sys.X0, {0, 1, 2}, 0.05, 1800.0);
  EXPECT_GT(ts, 0.0);
  EXPECT_LT(ts, 150.0);
  EXPECT_LE(d.certificates.j2, d.certificates.cost_bound);
}
