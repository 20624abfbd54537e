// filtersynth against independent SDP solvers (CSDP, SDPA, DSDP) on the shared set, exported
// through the SDPA writer. Closed-form optima are also checked against the references, which
// validates the export itself.
#include "filtersynth/testing/reference_solvers.hpp"
#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/solvers/csdp_solver.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/matrix_compare.hpp"
#include "filtersynth/testing/scratch.hpp"
#include "filtersynth/testing/sdp_examples.hpp"
#include "filtersynth/testing/thm1_shaped.hpp"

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

// Degenerate Theorem-1 LMIs (zero-cost recession directions, no dual interior; the benchmark family
// of benchmarks/sdp_benchmark.cpp, seeds 1000 + n + 97 k), against CSDP through its library (the
// csdp binary perturbs the objective by default, which moves its optimum by 1e-6 here). CSDP's
// returned point is strictly feasible (its back-end pulls it inside and checks the margins), so
// its objective bounds the optimum from above: our certified bound must not exceed it, our point
// must be no worse than it, and where CSDP reports `solved` the two must agree to the issue's
// 1e-6 (on thm1_n8_1 CSDP ends solved-inaccurate 1.3e-6 above our certified point). Before the main
// iteration solved its Newton system through the QR factor of the Gram factor (docs/solver.md,
// "Limits", stop 17), thm1_n8_1 and thm1_n16_2 ended numerical-error, certified to 2e-3 and 5e-4
// relative.
TEST(ReferenceSolvers, DegenerateTheorem1LmisAreCertifiedAtCsdpsOptimum) {
  for (const auto& [n, k] : {std::pair{8, 0}, std::pair{8, 1}, std::pair{16, 2}}) {
    const unsigned seed = 1000u + unsigned(n) + 97u * unsigned(k);
    SCOPED_TRACE("thm1_n" + std::to_string(n) + " plant " + std::to_string(k));
    auto t1 = build_theorem1(benchmarks::random_theorem1_plant(n, seed), 1.0, 1.0, 1.0);
    const Matrix x0 = Matrix::Ones(n, 1);
    t1->program.minimize(Expr(t1->gamma) + Matrix(x0.transpose()) * t1->P1 * x0);
    const SdpProblem p = t1->program.canonicalize();
    const SdpResult ref = CsdpSolver().solve(p);
    ASSERT_TRUE(ref.is_success()) << ref.message;
    const SdpResult ours = IpoptLogDetSolver().solve(p);
    ASSERT_TRUE(ours.is_success()) << to_string(ours.status) << ": " << ours.message;
    const double scale = std::abs(ref.objective);
    EXPECT_LE(ours.suboptimality, 1e-6 * std::abs(ours.objective)) << ours.message;
    EXPECT_LE(ours.dual_bound, ref.objective + 1e-9 * scale);
    EXPECT_LE(ours.objective, ref.objective + 1e-8 * scale);
    if (ref.status == SolutionStatus::kSolved) {
      EXPECT_TRUE(ScalarsNear(ours.objective, ref.objective, 1e-9, 1e-6)) << ours.objective;
    }
  }
}

}  // namespace
}  // namespace filtersynth::synthesis
