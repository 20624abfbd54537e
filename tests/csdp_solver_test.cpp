// The CSDP back-end's own tests; the shared set runs in solver_test.cpp over every back-end.
// Here: agreement with the csdp binary (an independent program on the same SDPA file),
// infeasible and unbounded problems with their certificates re-checked with Eigen, silence on
// stdout, param.csdp ignored, limits and variables that enter no LMI.
#include "filtersynth/solvers/csdp_solver.hpp"
#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/testing/matrix_compare.hpp"
#include "filtersynth/testing/reference_solvers.hpp"
#include "filtersynth/testing/scratch.hpp"
#include "filtersynth/testing/sdp_examples.hpp"
#include "filtersynth/testing/thm1_shaped.hpp"

#include <gmock/gmock.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

namespace filtersynth::synthesis {
namespace {

using filtersynth::testing::MaxEigenvalue;
using filtersynth::testing::ReferenceAnswer;
using filtersynth::testing::ScalarsNear;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

const CsdpSolverDetails& details_of(const SdpResult& r) {
  const auto* d = r.details_as<CsdpSolverDetails>();
  if (!d) throw std::logic_error("no CsdpSolverDetails in the result");
  return *d;
}

// Number of iterations the csdp binary reports: its last "Iter: k" line is iteration k, counted
// from 0 (csdp prints one line per iterate, the last one after its final step).
int binary_iterations(const std::string& output) {
  int last = -1;
  const std::regex re("Iter: *([0-9]+)");
  for (auto it = std::sregex_iterator(output.begin(), output.end(), re);
       it != std::sregex_iterator(); ++it)
    last = std::stoi((*it)[1].str());
  return last;
}

SdpProblem theorem1_instance(int n) {
  auto t1 =
      build_theorem1(benchmarks::random_theorem1_plant(n, 1000u + unsigned(n)), 1.0, 1.0, 1.0);
  const Matrix x0 = Matrix::Ones(n, 1);
  t1->program.minimize(Expr(t1->gamma) + Matrix(x0.transpose()) * t1->P1 * x0);
  return t1->program.canonicalize();
}

// The library and the binary are the same CSDP on the same data: the same optimum to the 8
// digits the binary prints, and the same number of iterations (which checks that the set-up
// this back-end does in place of easy_sdp() matches it).
TEST(CsdpSolver, AgreesWithTheCsdpBinaryOnSdpaFiles) {
  std::vector<std::pair<std::string, SdpProblem>> problems;
  problems.emplace_back("random_sdp",
                        filtersynth::testing::random_sdp(30, 12, 5u).program->canonicalize());
  problems.emplace_back("second_order_hinf",
                        filtersynth::testing::second_order_hinf(0.1, 2.0).program->canonicalize());
  problems.emplace_back("thm1_n6", theorem1_instance(6));
  for (const auto& [name, p] : problems) {
    SCOPED_TRACE(name);
    const std::string file = filtersynth::testing::scratch_path(name + ".dat-s");
    write_sdpa_file(p, file);
    CsdpSolver::Options o;
    o.perturbobj = 1.0;  // the binary's default
    const SdpResult ours = CsdpSolver(o).solve(read_sdpa_file(file));
    const ReferenceAnswer ref = filtersynth::testing::run_csdp(file);
    fs::remove(file);
    ASSERT_EQ(ref.status, ReferenceAnswer::Status::kOptimal) << ref.raw;
    EXPECT_TRUE(ours.is_success()) << ours.message;
    EXPECT_EQ(details_of(ours).return_code, 0);
    // CSDP's own dual objective as the binary prints it (%.7e); the returned point, moved into
    // the interior, within the 1e-6.
    EXPECT_TRUE(ScalarsNear(details_of(ours).dual_objective, ref.objective, 1e-9, 1e-7));
    EXPECT_TRUE(ScalarsNear(ours.objective, ref.objective, 1e-9, 1e-6));
    EXPECT_EQ(ours.iterations, binary_iterations(ref.raw)) << ref.raw;
  }
}

// The shared set's unstable_lyapunov with margins 1e-3: infeasible even as a non-strict SDP.
filtersynth::testing::SdpExample unstable_lyapunov_with_margin() {
  filtersynth::testing::SdpExample ex;
  ex.name = "unstable_lyapunov_with_margin";
  ex.program = std::make_unique<Program>();
  Matrix A(2, 2);
  A << 1, 2, 0, -3;
  auto P = ex.program->symmetric("P", 2);
  ex.program->add("P>0", Expr(P) > 0, 1e-3);
  ex.program->add("lyap", sym(P * A) < 0, 1e-3);
  return ex;
}

// Code 2: the Farkas matrix X re-checked here: X >= 0, tr(F_0 X) > 0 and tr(F_i X) = 0 up to a
// residual small enough to exclude every x with ||x|| < 1e7.
TEST(CsdpSolver, InfeasibleIsInfeasibleWithAVerifiedFarkasCertificate) {
  std::vector<filtersynth::testing::SdpExample> examples;
  examples.push_back(filtersynth::testing::contradictory_bounds());
  examples.push_back(unstable_lyapunov_with_margin());
  for (const auto& ex : examples) {
    SCOPED_TRACE(ex.name);
    const SdpProblem p = ex.program->canonicalize();
    const SdpResult r = CsdpSolver().solve(p);
    ASSERT_EQ(r.status, SolutionStatus::kInfeasible) << r.message;
    EXPECT_THAT(r.message, HasSubstr("infeasible"));
    EXPECT_FALSE(r.is_success());
    const CsdpSolverDetails& d = details_of(r);
    EXPECT_EQ(d.return_code, 2);
    ASSERT_EQ(d.X.size(), p.blocks.size());
    double f0x = 0.0;
    Eigen::VectorXd fix = Eigen::VectorXd::Zero(p.num_variables());
    for (size_t j = 0; j < p.blocks.size(); ++j) {
      EXPECT_GE(-MaxEigenvalue(-d.X[j]), -1e-12 * d.X[j].norm()) << "X not PSD in block " << j;
      f0x += (p.blocks[j].coefficient(p.num_variables()) * d.X[j]).trace();
      for (int i = 0; i < p.num_variables(); ++i)
        fix[i] += (p.blocks[j].coefficient(i) * d.X[j]).trace();
    }
    EXPECT_GT(f0x, 0.0);
    EXPECT_GT(f0x / fix.norm(), 1e7);
    EXPECT_TRUE(ScalarsNear(d.farkas_value, f0x, 1e-12, 1e-6));
  }
}

// Strict LMIs whose only non-strict solution is P = 0: CSDP solves the non-strict problem
// (code 0), the pull-back finds no interior iterate, and phase I shows no margin above 1e-8.
TEST(CsdpSolver, NoStrictlyFeasiblePointIsInfeasibleByPhaseOne) {
  auto ex = filtersynth::testing::unstable_lyapunov();
  const SdpResult r = CsdpSolver().solve(ex.program->canonicalize());
  EXPECT_EQ(r.status, SolutionStatus::kInfeasible) << r.message;
  EXPECT_THAT(r.message, HasSubstr("no strictly feasible point"));
  EXPECT_EQ(details_of(r).return_code, 0);
}

// Code 1 plus a feasible point: min -x s.t. x >= 0.
TEST(CsdpSolver, UnboundedIsUnboundedWithAFeasiblePoint) {
  auto ex = filtersynth::testing::unbounded_ray();
  const SdpProblem p = ex.program->canonicalize();
  const SdpResult r = CsdpSolver().solve(p);
  ASSERT_EQ(r.status, SolutionStatus::kUnbounded) << r.message;
  EXPECT_EQ(details_of(r).return_code, 1);
  ASSERT_EQ(r.x.size(), p.num_variables());
  for (const auto& b : p.blocks) EXPECT_LE(MaxEigenvalue(b.value(r.x)), 0.0) << b.name;
}

// easy_sdp() would print to stdout and read ./param.csdp; this back-end does neither. A
// param.csdp asking for output and one iteration is left in the working directory.
TEST(CsdpSolver, WritesNothingToStdoutAndIgnoresParamCsdp) {
  const fs::path dir = filtersynth::testing::scratch_path("param");
  fs::create_directories(dir);
  std::ofstream(dir / "param.csdp") << "printlevel=3\nmaxiter=1\n";
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  auto ex =
      filtersynth::testing::max_eigenvalue(Matrix{{2, -1, 0.5}, {-1, 3, 0.25}, {0.5, 0.25, -1}});
  ::testing::internal::CaptureStdout();
  const ProgramResult r = solve(*ex.program, CsdpSolver());
  const std::string out = ::testing::internal::GetCapturedStdout();
  fs::current_path(cwd);
  fs::remove_all(dir);
  EXPECT_EQ(out, "");
  EXPECT_EQ(r.sdp.status, SolutionStatus::kSolved) << r.sdp.message;
  EXPECT_TRUE(ScalarsNear(r.objective, *ex.optimum, 1e-8, 1e-7));
  EXPECT_GT(r.sdp.iterations, 1);
}

TEST(CsdpSolver, IterationAndTimeLimitsAreReportedAsSuch) {
  auto ex = filtersynth::testing::second_order_hinf(0.1, 2.0);
  const SdpProblem p = ex.program->canonicalize();
  CsdpSolver::Options o;
  o.max_iterations = 2;
  SdpResult r = CsdpSolver(o).solve(p);
  EXPECT_EQ(r.status, SolutionStatus::kIterationLimit) << r.message;
  EXPECT_THAT(r.message, HasSubstr("iteration limit"));
  EXPECT_EQ(details_of(r).return_code, 4);
  o = CsdpSolver::Options();
  o.time_limit = 1e-9;
  r = CsdpSolver(o).solve(p);
  EXPECT_EQ(r.status, SolutionStatus::kIterationLimit) << r.message;
  EXPECT_THAT(r.message, HasSubstr("time limit"));
  EXPECT_EQ(details_of(r).return_code, 10);
}

// x0 <= 1 as a 1x1 block; x1 enters no block (CSDP would stop the process on it).
SdpProblem one_bound_and_a_free_variable(double cost1) {
  SdpProblem p;
  p.c = Eigen::Vector2d(-1.0, cost1);
  SdpBlock b;
  b.name = "x0 <= 1";
  b.size = 1;
  b.data.resize(1, 3);
  b.data.insert(0, 0) = 1.0;
  b.data.insert(0, 2) = -1.0;
  p.blocks.push_back(b);
  return p;
}

// CSDP's test (gap below objtol (1 + |objectives|)) would accept t anywhere within 10 of 1 for
// eps = 1e-9 (the csdp program returns 1.3e-9); the cost is normalised for a second run
// (EveryBackend.ATinyObjectiveIsSolvedRelativeToItself checks the optimum on every back-end).
TEST(CsdpSolver, ATinyObjectiveIsSolvedRelativeToItselfNotToOne) {
  for (const double eps : {1.0, 1e-9}) {
    SCOPED_TRACE(eps);
    auto ex = filtersynth::testing::tiny_cost(eps);
    const SdpResult r = CsdpSolver().solve(ex.program->canonicalize());
    ASSERT_EQ(r.status, SolutionStatus::kSolved) << r.message;
    EXPECT_TRUE(ScalarsNear(r.objective, eps, 1e-6 * eps, 0.0)) << r.objective;
    if (eps == 1.0) {
      EXPECT_EQ(details_of(r).cost_scale, 1.0) << "CSDP's test is relative here";
    } else {
      EXPECT_NEAR(details_of(r).cost_scale * r.objective, 1.0, 0.5) << "normalised to O(1)";
      EXPECT_THAT(r.message, HasSubstr("cost normalised"));
    }
  }
}

TEST(CsdpSolver, VariablesInNoLmiAreLeftOutOfCsdp) {
  SdpResult r = CsdpSolver().solve(one_bound_and_a_free_variable(0.0));
  ASSERT_EQ(r.status, SolutionStatus::kSolved) << r.message;
  EXPECT_TRUE(ScalarsNear(r.objective, -1.0, 1e-8, 1e-8));
  EXPECT_EQ(r.x[1], 0.0);
  EXPECT_EQ(details_of(r).dropped_variables, std::vector<int>{1});
  r = CsdpSolver().solve(one_bound_and_a_free_variable(2.0));
  EXPECT_EQ(r.status, SolutionStatus::kUnbounded) << r.message;
  EXPECT_THAT(r.message, HasSubstr("x[1]"));
  ASSERT_EQ(r.x.size(), 2);
  EXPECT_LE(r.x[0], 1.0);
}

TEST(CsdpSolver, DetailsCarryCsdpsOwnFigures) {
  auto ex = filtersynth::testing::second_order_hinf(0.1, 2.0);
  const SdpResult r = CsdpSolver().solve(ex.program->canonicalize());
  ASSERT_EQ(r.status, SolutionStatus::kSolved) << r.message;
  const CsdpSolverDetails& d = details_of(r);
  EXPECT_EQ(int(d.iterates.size()), r.iterations);
  EXPECT_LT(d.relative_primal_infeasibility, 1e-7);
  EXPECT_LT(d.relative_dual_infeasibility, 1e-7);
  EXPECT_GT(d.min_eigenvalue_x, 0.0);
  EXPECT_GT(d.min_eigenvalue_z, 0.0);
  EXPECT_TRUE(ScalarsNear(d.dual_objective, r.objective, 1e-9, 1e-7));  // the pull-back
  EXPECT_TRUE(ScalarsNear(d.primal_objective, r.dual_bound, 1e-8, 1e-7));
  EXPECT_LE(r.dual_bound, *ex.optimum + 1e-9 * std::abs(*ex.optimum));
}

TEST(CsdpSolver, OptionsAreValidated) {
  CsdpSolver::Options o;
  std::string err;
  EXPECT_TRUE(o.is_valid(&err));
  o.objtol = 0.0;
  EXPECT_FALSE(o.is_valid(&err));
  EXPECT_THAT(err, HasSubstr("objtol"));
  auto ex = filtersynth::testing::affine_eigenvalue();
  const SdpResult r = CsdpSolver(o).solve(ex.program->canonicalize());
  EXPECT_EQ(r.status, SolutionStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("objtol"));
}

}  // namespace
}  // namespace filtersynth::synthesis
