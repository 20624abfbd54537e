// The shared conformance set: every problem of testing/sdp_examples.hpp, and the generic input
// and re-solve checks, through every back-end of the registry (solver_names(); a new back-end
// registered in solvers/registry gets the whole set). Closed-form optima are checked here;
// reference-solver optima in reference_solvers_test.cpp. Back-end specific tests follow
// (IpoptLogDet.*) or live in their own file (csdp_solver_test.cpp).
#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/solvers/registry.hpp"
#include "filtersynth/testing/matrix_compare.hpp"
#include "filtersynth/testing/sdp_examples.hpp"

#include <gmock/gmock.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace filtersynth::synthesis {
namespace {

using filtersynth::testing::Expected;
using filtersynth::testing::MaxEigenvalue;
using filtersynth::testing::ScalarsNear;
using ::testing::HasSubstr;

// "ipopt-logdet" -> "ipopt_logdet": test names allow letters, digits and '_' only.
std::string test_name(std::string backend) {
  for (char& ch : backend)
    if (ch == '-') ch = '_';
  return backend;
}

class SharedExamples : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(SharedExamples, SolvesOrClassifies) {
  const auto& [backend, index] = GetParam();
  auto examples = filtersynth::testing::all_examples();
  const auto& ex = examples[size_t(index)];
  SCOPED_TRACE(backend + ": " + ex.name + " (" + ex.source + ")");
  const auto t0 = std::chrono::steady_clock::now();
  const ProgramResult r = solve(*ex.program, *make_solver(backend));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  switch (ex.expected) {
    case Expected::kOptimal:
    case Expected::kFeasible:
      ASSERT_TRUE(r.is_success()) << to_string(r.sdp.status) << ": " << r.sdp.message;
      EXPECT_EQ(r.sdp.status, SolutionStatus::kSolved) << r.sdp.message;
      // Every LMI holds at the returned point, re-checked here with Eigen from the expressions.
      for (size_t k = 0; k < ex.program->lmis().size(); ++k) {
        const Lmi& l = ex.program->lmis()[k];
        Matrix E = ex.program->evaluate_lmi(int(k), r.sdp.x);
        const bool negative =
            l.sense == Sense::kNegativeDefinite || l.sense == Sense::kNegativeSemidefinite;
        EXPECT_LT(MaxEigenvalue(negative ? E : Matrix(-E)), 0.0) << l.name;
      }
      if (ex.optimum) {
        EXPECT_TRUE(ScalarsNear(r.objective, *ex.optimum, 1e-8, 1e-7));
        // The certified lower bound may not exceed the true optimum (beyond rounding).
        EXPECT_LE(r.sdp.dual_bound, *ex.optimum + 1e-9 * std::max(1.0, std::abs(*ex.optimum)));
        EXPECT_LE(r.sdp.suboptimality, 1e-7 * std::max(1.0, std::abs(*ex.optimum)));
      }
      break;
    case Expected::kInfeasible:
      EXPECT_EQ(r.sdp.status, SolutionStatus::kInfeasible) << r.sdp.message;
      EXPECT_THAT(r.sdp.message, HasSubstr("infeasible"));
      EXPECT_FALSE(r.is_success());
      break;
    case Expected::kUnbounded:
      EXPECT_EQ(r.sdp.status, SolutionStatus::kUnbounded) << r.sdp.message;
      break;
  }
  // The reported time is the back-end's own wall time: positive, and within the call's.
  EXPECT_GT(r.sdp.seconds, 0.0);
  EXPECT_LE(r.sdp.seconds, wall);
}

INSTANTIATE_TEST_SUITE_P(
    EveryBackend, SharedExamples,
    ::testing::Combine(::testing::ValuesIn(solver_names()),
                       ::testing::Range(0, int(filtersynth::testing::all_examples().size()))),
    [](const auto& info) {
      return test_name(std::get<0>(info.param)) + "_" +
             filtersynth::testing::all_examples()[size_t(std::get<1>(info.param))].name;
    });

class EveryBackend : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Registry, EveryBackend, ::testing::ValuesIn(solver_names()),
                         [](const auto& info) { return test_name(info.param); });

// The relative gap is relative to the objective, whatever its units (an H2 bound in rad^2 is
// 1e-10): solved means within rel_gap_tol of the closed form eps, not within 1e-12 of it.
TEST_P(EveryBackend, ATinyObjectiveIsSolvedRelativeToItself) {
  for (const double eps : {1.0, 1e-3, 1e-9}) {
    SCOPED_TRACE(eps);
    auto ex = filtersynth::testing::tiny_cost(eps);
    const ProgramResult r = solve(*ex.program, *make_solver(GetParam()));
    ASSERT_EQ(r.sdp.status, SolutionStatus::kSolved) << r.sdp.message;
    EXPECT_TRUE(ScalarsNear(r.objective, eps, 1e-6 * eps, 0.0)) << r.objective;
    EXPECT_LE(r.sdp.suboptimality, 1e-6 * eps);
  }
}

TEST_P(EveryBackend, BadInputIsInvalidInputNotACrash) {
  const auto solver = make_solver(GetParam());
  EXPECT_EQ(solver->name(), GetParam());
  SdpProblem p;
  p.c = Vector::Ones(1);
  SdpResult r = solver->solve(p);  // no blocks
  EXPECT_EQ(r.status, SolutionStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("at least one LMI block"));
  SdpBlock b;
  b.name = "b";
  b.size = 2;
  b.data.resize(3, 2);
  b.data.insert(0, 1) = std::nan("");
  p.blocks.push_back(b);
  r = solver->solve(p);
  EXPECT_EQ(r.status, SolutionStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("NaN"));
  p.blocks[0].data.resize(3, 3);  // wrong column count for 1 variable
  r = solver->solve(p);
  EXPECT_EQ(r.status, SolutionStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("block 'b'"));
}

// min x s.t. x >= 0 (SDPA: one 1x1 block x - 0 >= 0; canonical F(x) = -x <= 0). From the
// boundary x = 0 towards x_k the step is t = level(x_k) / x_k with level(x_k) = room * 64 eps x_k
// (kReturnedPointRoom times the rounding level 64 eps |F(x_k)|): x_k = 1 lands on x = room * 64
// eps, x_k = 3 (a 3x larger rounding level) on 3x that at 3x the cost, so candidate 1 is taken
// (closed form, from the rule in the header).
TEST(PullIntoInterior, MovesTheBoundaryPointByTheClosedFormStep) {
  const SdpProblem p = read_sdpa_text("1\n1\n1\n1.0\n1 1 1 1 1.0\n", "x >= 0");
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double level = kReturnedPointRoom * 64.0 * kEps;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  const std::vector<Eigen::VectorXd> candidates{Eigen::VectorXd::Constant(1, 3.0),
                                                Eigen::VectorXd::Constant(1, 1.0)};
  const auto pb = pull_into_interior(p, candidates, &x);
  ASSERT_TRUE(pb.has_value());
  EXPECT_EQ(pb->from, 1);
  EXPECT_DOUBLE_EQ(pb->step, level);
  EXPECT_DOUBLE_EQ(x[0], level);
  EXPECT_TRUE(compute_margins(p, x)[0].clear_by(kReturnedPointRoom));
}

// No candidate strictly inside (one on the boundary, one outside): nothing moves.
TEST(PullIntoInterior, LeavesThePointAloneWithoutAnInteriorCandidate) {
  const SdpProblem p = read_sdpa_text("1\n1\n1\n1.0\n1 1 1 1 1.0\n", "x >= 0");
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1e-20);
  const std::vector<Eigen::VectorXd> candidates{Eigen::VectorXd::Zero(1),
                                                Eigen::VectorXd::Constant(1, -1.0)};
  EXPECT_FALSE(pull_into_interior(p, candidates, &x).has_value());
  EXPECT_EQ(x[0], 1e-20);
}

// Steering at constant objective (steer_into_interior), closed forms. S(x) = Q diag(x1, x2) Q'
// >= 0 with Q a rotation by 0.3 rad (so the eigenvectors are not the coordinate axes), min
// x1 + x2. At x0 = (0, 1) the eigenvalue of F = -S on q1 is 0 and the other -1; the least-norm
// step along c's null space is d = t (1, -1), which moves the first to -t, and the target
// -1.5 room levels gives t = 1.5 * room * 64 eps ||F(x0)||_F (||F(x0)||_F = 1; 192 eps for the
// room kReturnedPointRoom = 2).
TEST(SteerIntoInterior, MovesTheBoundaryEigenvalueAtConstantObjective) {
  const double co = std::cos(0.3), si = std::sin(0.3);
  char text[512];
  std::snprintf(text, sizeof text,
                "2\n1\n2\n1.0 1.0\n1 1 1 1 %.17g\n1 1 1 2 %.17g\n1 1 2 2 %.17g\n"
                "2 1 1 1 %.17g\n2 1 1 2 %.17g\n2 1 2 2 %.17g\n",
                co * co, co * si, si * si, si * si, -co * si, co * co);
  const SdpProblem p = read_sdpa_text(text, "rotated orthant");
  const Eigen::Vector2d x0(0.0, 1.0);
  const auto x = steer_into_interior(p, x0);
  ASSERT_TRUE(x.has_value());
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double t = 1.5 * kReturnedPointRoom * 64.0 * kEps;
  EXPECT_NEAR((*x)[0], t, 1e-3 * t);
  EXPECT_NEAR((*x)[0] + (*x)[1], 1.0, 2.0 * kEps);
  EXPECT_TRUE(clear_by(p, *x, kReturnedPointRoom));
}

// An LP block diag(x1, x2, x3) >= 0, min x1 + x2 + x3, from x0 = (0, 1.5 tau, 1) with tau the
// room (kReturnedPointRoom * 64 eps ||F(x0)||_F): the least-norm step (1.5, -0.75, -0.75) tau would
// push the second entry to 0.75 tau, inside the room, so it is held where it is (the active set),
// and the step is (1.5, 0, -1.5) tau: x = (1.5 tau, 1.5 tau, 1 - 1.5 tau), c'x = c'x0.
TEST(SteerIntoInterior, HoldsAnEigenvalueTheStepWouldPushInside) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const SdpProblem p =
      read_sdpa_text("3\n1\n-3\n1.0 1.0 1.0\n1 1 1 1 1.0\n2 1 2 2 1.0\n3 1 3 3 1.0\n", "orthant");
  const double tau0 = kReturnedPointRoom * 64.0 * kEps;  // ||F(x0)||_F = 1 to 1e-25
  const Eigen::Vector3d x0(0.0, 1.5 * tau0, 1.0);
  const auto x = steer_into_interior(p, x0);
  ASSERT_TRUE(x.has_value());
  EXPECT_NEAR((*x)[0], 1.5 * tau0, 1e-3 * tau0);
  EXPECT_NEAR((*x)[1], 1.5 * tau0, 1e-3 * tau0);
  EXPECT_NEAR((*x)[2], 1.0 - 1.5 * tau0, 2.0 * kEps);
  EXPECT_NEAR(x->sum(), x0.sum(), 2.0 * kEps);
  EXPECT_TRUE(clear_by(p, *x, kReturnedPointRoom));
}

// min x s.t. x >= 0 at x = 0: the one condition is c itself, so no step at constant objective
// moves the eigenvalue (a vertex of the optimal face), and steering declines.
TEST(SteerIntoInterior, DeclinesAtAVertex) {
  const SdpProblem p = read_sdpa_text("1\n1\n1\n1.0\n1 1 1 1 1.0\n", "x >= 0");
  EXPECT_FALSE(steer_into_interior(p, Eigen::VectorXd::Zero(1)).has_value());
  EXPECT_FALSE(steer_into_interior(p, Eigen::VectorXd::Zero(2)).has_value());  // wrong size
}

TEST(Registry, UnknownNameIsAnErrorNamingIt) {
  EXPECT_EQ(solver_names().front(), kDefaultSolver);
  try {
    make_solver("sedumi");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'sedumi'"));
    EXPECT_THAT(e.what(), HasSubstr("ipopt-logdet, csdp"));
  }
}

TEST(IpoptLogDet, OptionsAreValidated) {
  IpoptLogDetSolver::Options o;
  o.mu = 0.5;
  std::string err;
  EXPECT_FALSE(o.is_valid(&err));
  EXPECT_THAT(err, HasSubstr("mu"));
  auto ex = filtersynth::testing::affine_eigenvalue();
  EXPECT_EQ(solve(*ex.program, IpoptLogDetSolver(o)).sdp.status, SolutionStatus::kInvalidInput);
}

TEST(IpoptLogDet, IterationLimitIsReportedAsSuch) {
  // Two centerings and two primal-dual iterations cannot reach 1e-8 on this H-infinity LMI; the
  // limit must show in the status, with or without the endgame.
  for (const bool endgame : {true, false}) {
    SCOPED_TRACE(endgame ? "with endgame" : "barrier path only");
    IpoptLogDetSolver::Options o;
    o.max_centering_steps = 2;
    o.max_endgame_iterations = 2;
    o.primal_dual_endgame = endgame;
    auto ex = filtersynth::testing::second_order_hinf(0.1, 2.0);
    const ProgramResult r = solve(*ex.program, IpoptLogDetSolver(o));
    EXPECT_EQ(r.sdp.status, SolutionStatus::kIterationLimit) << r.sdp.message;
    EXPECT_FALSE(r.is_success());
    EXPECT_THROW(r.value(ex.program->variables()[0]), std::invalid_argument);
  }
}

// The primal-dual endgame against the barrier path alone, on problems with closed-form optima:
// both must be solved to the tolerance around the closed form, the endgame with fewer iterations
// (the history marks its run by t = 0), and its certified bound must lie below the optimum.
TEST(IpoptLogDet, EndgameReachesTheClosedFormInFewerIterations) {
  std::vector<filtersynth::testing::SdpExample> examples;
  examples.push_back(filtersynth::testing::second_order_hinf(0.1, 2.0));
  examples.push_back(
      filtersynth::testing::max_eigenvalue(Matrix{{2, -1, 0.5}, {-1, 3, 0.25}, {0.5, 0.25, -1}}));
  for (const auto& ex : examples) {
    SCOPED_TRACE(ex.name);
    ASSERT_TRUE(ex.optimum.has_value());
    const SdpProblem p = ex.program->canonicalize();
    IpoptLogDetSolver::Options barrier_only;
    barrier_only.primal_dual_endgame = false;
    const SdpResult with = IpoptLogDetSolver().solve(p),
                    without = IpoptLogDetSolver(barrier_only).solve(p);
    ASSERT_EQ(with.status, SolutionStatus::kSolved) << with.message;
    ASSERT_EQ(without.status, SolutionStatus::kSolved) << without.message;
    for (const SdpResult* r : {&with, &without}) {
      EXPECT_NEAR(r->objective, *ex.optimum, 2e-8 * std::abs(*ex.optimum));
      EXPECT_LE(r->dual_bound, *ex.optimum + 1e-10 * std::abs(*ex.optimum));
    }
    bool ran = false;
    ASSERT_NE(with.details_as<IpoptLogDetDetails>(), nullptr);
    for (const auto& rec : with.details_as<IpoptLogDetDetails>()->history)
      ran = ran || (rec.phase == 2 && rec.t == 0.0 && rec.inner_iterations > 0);
    EXPECT_TRUE(ran) << "no endgame record in the history";
    EXPECT_LT(with.iterations, without.iterations);
  }
}

// min t s.t. a*M - t I <= 0 with M = [2 1; 1 0]: optimum a * lambda_max(M) = a (1 + sqrt 2).
struct ScaledEigenvalueProgram {
  Program p;
  Parameter a = p.parameter("a", 1.0);
  ScaledEigenvalueProgram() {
    auto t = p.scalar("t");
    const Matrix M{{2.0, 1.0}, {1.0, 0.0}};
    p.add("eig", a * Expr(M) - Expr(t) * Matrix(Matrix::Identity(2, 2)) <= 0);
    p.minimize(t);
  }
};
const double lmax = 1.0 + std::sqrt(2.0);

TEST_P(EveryBackend, ParameterChangeResolvesWithoutRebuilding) {
  ScaledEigenvalueProgram e;
  Program& p = e.p;
  Parameter& a = e.a;
  const auto solver = make_solver(GetParam());
  // The shared set's tolerance: CSDP's default objtol (1e-8 of 1 + |pobj| + |dobj|) allows 6e-8.
  EXPECT_TRUE(ScalarsNear(solve(p, *solver).objective, lmax, 1e-8, 1e-7));
  a.set(3.0);
  EXPECT_TRUE(ScalarsNear(solve(p, *solver).objective, 3.0 * lmax, 1e-8, 1e-7));
}

// Warm start: the interior point of the solve at a = 1 (where its central path began) is strictly
// feasible at a = 0.9, so solve_from skips phase I; the optimum is the closed form 0.9 lambda_max.
TEST(IpoptLogDet, WarmStartFromAnInteriorPointSkipsPhaseOne) {
  ScaledEigenvalueProgram e;
  Program& p = e.p;
  Parameter& a = e.a;
  auto phase1_steps = [](const SdpResult& r) {
    int n = 0;
    for (const auto& h : r.details_as<IpoptLogDetDetails>()->history) n += h.phase == 1;
    return n;
  };
  IpoptLogDetSolver::Options barrier_path;  // the barrier path's warm start is under test
  barrier_path.primal_dual_start = false;
  const ProgramResult cold = solve(p, IpoptLogDetSolver(barrier_path));
  ASSERT_TRUE(cold.is_success()) << cold.sdp.message;
  EXPECT_GT(phase1_steps(cold.sdp), 0) << "t = 0 is infeasible: a cold start needs phase I";
  ASSERT_EQ(cold.sdp.warm_start_point().size(), 1);
  a.set(0.9);
  const ProgramResult warm = solve(p, IpoptLogDetSolver(), cold.sdp.warm_start_point());
  ASSERT_TRUE(warm.is_success()) << warm.sdp.message;
  EXPECT_EQ(phase1_steps(warm.sdp), 0);
  EXPECT_TRUE(ScalarsNear(warm.objective, 0.9 * lmax, 1e-8, 1e-8));
  // A hint that is not strictly feasible (t = 0) only changes phase I's start.
  const ProgramResult from_zero = solve(p, IpoptLogDetSolver(), Eigen::VectorXd::Zero(1));
  EXPECT_TRUE(ScalarsNear(from_zero.objective, 0.9 * lmax, 1e-8, 1e-8));
}

// The default cold start runs the infeasible-start primal-dual iteration alone on a well-posed
// SDP: one history record with t = 0 (no Ipopt centering, no phase I), solved to the tolerance,
// and its first strictly feasible iterate offered as the warm-start point. The optimum is the
// closed form of ScaledEigenvalueProgram (a * lambda_max).
TEST(IpoptLogDet, PrimalDualMainIterationSolvesWellPosedSdpAlone) {
  ScaledEigenvalueProgram e;
  const ProgramResult r = solve(e.p, IpoptLogDetSolver());
  ASSERT_EQ(r.sdp.status, SolutionStatus::kSolved) << r.sdp.message;
  const auto& history = r.sdp.details_as<IpoptLogDetDetails>()->history;
  ASSERT_EQ(history.size(), 1u);
  EXPECT_EQ(history[0].t, 0.0);
  EXPECT_TRUE(ScalarsNear(r.objective, e.a.value() * lmax, 1e-8, 1e-8));
  EXPECT_EQ(r.sdp.warm_start_point().size(), 1);
}

}  // namespace
}  // namespace filtersynth::synthesis
