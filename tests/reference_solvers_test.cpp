// filtersynth against independent SDP solvers (CSDP, SDPA, DSDP) on the shared set, exported
// through the SDPA writer. Closed-form optima are also checked against the references, which
// validates the export itself.
#include "filtersynth/testing/reference_solvers.hpp"
#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/matrix_compare.hpp"
#include "filtersynth/testing/scratch.hpp"
#include "filtersynth/testing/sdp_examples.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace filtersynth::synthesis {
namespace {

using filtersynth::testing::Expected;
using filtersynth::testing::ReferenceAnswer;
using filtersynth::testing::ScalarsNear;

class ReferenceSolvers : public ::testing::TestWithParam<int> {};

TEST_P(ReferenceSolvers, ObjectiveAgreesToOneInAMillion) {
  auto examples = filtersynth::testing::all_examples();
  const auto& ex = examples[GetParam()];
  if (ex.expected != Expected::kOptimal) GTEST_SKIP() << "no objective to compare";
  SCOPED_TRACE(ex.name);
  const SdpProblem p = ex.program->canonicalize();
  const std::string file = filtersynth::testing::scratch_path(ex.name + ".dat-s");
  write_sdpa_file(p, file);
  const SdpResult ours = IpoptLogDetSolver().solve(p);
  ASSERT_EQ(ours.status, SolutionStatus::kSolved) << ours.message;
  // CSDP must solve every problem of the set; SDPA and DSDP are compared where they report an
  // optimum (SDPA declares badly_scaled_hinf dual infeasible with its default parameters).
  for (const ReferenceAnswer& ref :
       {filtersynth::testing::run_csdp(file), filtersynth::testing::run_sdpa(file),
        filtersynth::testing::run_dsdp(file)}) {
    if (ref.solver != "csdp" && ref.status != ReferenceAnswer::Status::kOptimal) {
      std::printf("note: %s did not solve %s\n", ref.solver.c_str(), ex.name.c_str());
      continue;
    }
    ASSERT_EQ(ref.status, ReferenceAnswer::Status::kOptimal) << ref.solver << " output:\n"
                                                             << ref.raw;
    EXPECT_TRUE(ScalarsNear(ours.objective, ref.objective, 1e-8, 1e-6)) << "vs " << ref.solver;
    if (ex.optimum) {
      EXPECT_TRUE(ScalarsNear(ref.objective, *ex.optimum, 1e-7, 1e-6))
          << ref.solver << " vs closed form";
    }
  }
  std::filesystem::remove(file);
}

INSTANTIATE_TEST_SUITE_P(All, ReferenceSolvers,
                         ::testing::Range(0, int(filtersynth::testing::all_examples().size())),
                         [](const auto& param_info) {
                           return filtersynth::testing::all_examples()[param_info.param].name;
                         });

TEST(ReferenceSolvers, InfeasibleAgreesWithCsdp) {
  auto ex = filtersynth::testing::contradictory_bounds();
  const SdpProblem p = ex.program->canonicalize();
  const std::string file = filtersynth::testing::scratch_path("infeasible.dat-s");
  write_sdpa_file(p, file);
  EXPECT_EQ(filtersynth::testing::run_csdp(file).status, ReferenceAnswer::Status::kInfeasible);
  EXPECT_EQ(IpoptLogDetSolver().solve(p).status, SolutionStatus::kInfeasible);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace filtersynth::synthesis
