// Theorem 1 designs on small plants: every design reported solved (or feasible) passes checks
// computed here from the closed loop alone (eigenvalues, the project's own H-infinity norm routine
// tested against closed forms in certificates_test, the exact J2; both also cross-check the
// SLICOT-computed certificates), and exact reformulations (units, supply scaling) give the same
// gamma.

#include "filtersynth/theorem1/design.hpp"
#include "filtersynth/solvers/csdp_solver.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/small_plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

using namespace filtersynth::synthesis;
using filtersynth::testing::small_plant;

namespace {

Design solve_small(const DesignOptions& o) {
  IpoptLogDetSolver solver;
  return synthesize(augment(small_plant()), o, solver);
}

// Both solved, to the same objective within 1e-6 relative: for exact reformulations.
::testing::AssertionResult SameOptimum(const Design& a, const Design& b) {
  if (!a.is_success() || !b.is_success())
    return ::testing::AssertionFailure() << "not both solved: " << a.message << " / " << b.message;
  if (!(std::abs(a.objective - b.objective) <= 1e-6 * a.objective))
    return ::testing::AssertionFailure()
           << "objectives " << a.objective << " and " << b.objective << " (" << to_string(a.status)
           << " / " << to_string(b.status) << ")";
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(Design, HinfDesignPassesIndependentChecks) {
  DesignOptions o;
  o.alpha = 0.5, o.lambda1 = o.lambda2 = 1.0;
  o.objective = Objective::kWeighted;
  const Design d = solve_small(o);
  ASSERT_TRUE(d.is_usable()) << to_string(d.status) << ": " << d.message;
  const AugmentedSystem s = augment(small_plant());
  // Gain recovery Lbar = P2^-1 R1 (Theorem 1).
  EXPECT_LT((d.P2 * d.Lbar - d.R1).norm(), 1e-8 * (1 + d.R1.norm()));
  const Matrix Acl = s.Abar - d.Lbar * s.Cbar, Bcl = s.Bbar1 - d.Lbar * s.Dbar1;
  EXPECT_LT(Eigen::EigenSolver<Matrix>(Acl).eigenvalues().real().maxCoeff(), 0.0);
  const HinfNorm h = hinf_norm(Acl, Bcl, s.Cd, Matrix::Zero(1, Bcl.cols()));
  EXPECT_LE(h.value * h.value, d.gamma * (1 + 1e-6)) << "squared H-infinity norm above gamma";
  const double j2 = guaranteed_cost(Acl, s.C2, *s.X0);
  EXPECT_LE(j2, s.X0->dot(d.P1 * *s.X0) * (1 + 1e-6));
  // The certificates are SLICOT's (AB13DD, SB03MD); the own routines above agree with them.
  EXPECT_NEAR(d.certificates.hinf.value, h.value, 1e-8 * h.value);
  EXPECT_NEAR(d.certificates.j2, j2, 1e-9 * j2);
  EXPECT_TRUE(d.certificates.passed);
  EXPECT_LT(d.certificates.lmi_max_eigenvalue, 0.0);
}

// Units are an exact change of coordinates (plant.hpp): gamma must not change.
TEST(Design, UnitsDoNotChangeTheOptimum) {
  DesignOptions o;
  o.alpha = 0.5, o.lambda1 = o.lambda2 = 1.0;
  o.objective = Objective::kWeighted;  // min gamma alone has infimum 0 (infinite gain)
  const Design a = solve_small(o);
  o.units.state = Vector(4);
  o.units.state << 10.0, 0.1, 3.0, 0.5;
  o.units.output = Vector(2);
  o.units.output << 0.01, 100.0;
  EXPECT_TRUE(SameOptimum(a, solve_small(o)));
}

// The supply scaling kappa is an exact reformulation (design.hpp): gamma must not change.
TEST(Design, SupplyScaleDoesNotChangeTheOptimum) {
  DesignOptions o;
  o.alpha = 0.5, o.lambda1 = o.lambda2 = 1.0;
  o.objective = Objective::kWeighted;
  const Design a = solve_small(o);
  o.supply_scale = 16.0;
  EXPECT_TRUE(SameOptimum(a, solve_small(o)));
}

// Decay rate sigma: every closed-loop pole left of -sigma.
TEST(Design, DecayRateIsRespected) {
  DesignOptions o;
  o.alpha = 0.5, o.lambda1 = o.lambda2 = 1.0;
  o.decay_rate = 0.05;
  const Design d = solve_small(o);
  ASSERT_TRUE(d.is_usable()) << d.message;
  EXPECT_LT(d.certificates.slowest_pole, -0.05);
}

// The dissipative family runs from hinf (theta = 1) to passive (theta = 0); every setting that
// solves passes its frequency-domain dissipativity check.
TEST(Design, DissipativeFamilyPassesItsFrequencyCheck) {
  int checked = 0;
  for (double theta : {1.0, 0.5, 0.0}) {
    DesignOptions o;
    o.alpha = 0.5, o.lambda1 = o.lambda2 = 1.0;
    o.supply = make_supply_rate("dissipative", theta, 1, 2);
    const Design d = solve_small(o);
    if (!d.is_usable()) {
      EXPECT_NE(d.status, SolutionStatus::kNotSolved) << "theta " << theta;
      EXPECT_NE(theta, 1.0) << "the H-infinity setting of the small stable plant must be usable";
      continue;
    }
    EXPECT_TRUE(d.certificates.dissipativity.passed) << "theta " << theta;
    ++checked;
  }
  EXPECT_GE(checked, 1) << "no setting of the family was usable: nothing was checked";
}

TEST(Design, BadInputsNameTheProblem) {
  Plant p = small_plant();
  p.C = Matrix::Zero(2, 3);
  try {
    augment(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("C must be 2x2, found 2x3"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(make_supply_rate("passivity", 0.0, 1, 2), std::invalid_argument);
  EXPECT_THROW(make_supply_rate("dissipative", 1.5, 1, 2), std::invalid_argument);
  EXPECT_THROW(parse_objective("min"), std::invalid_argument);
  DesignOptions o;
  o.alpha = -1;
  EXPECT_THROW(solve_small(o), std::invalid_argument);
}

// Warm start (SdpSolver::solve_from). The interior point of the solve at alpha = 0.5 (where its
// central path started, past phase I's target) lets a re-solve of the same program skip phase I,
// read from the barrier's history on the barrier path alone. At alpha = 0.55 it is no longer
// clear of the boundary by phase I's target, so phase I runs from it, and the warm solve must
// reach the cold optimum (the golden value: a solve that converges does not depend on its start).
// Step counts are printed, not compared: until stop 26 this test asserted warm <= cold at 0.55,
// but both counts are dominated by the last centerings, which run into Ipopt's iteration limit
// on this degenerate LMI (three of 100 steps each), and the difference moves with rounding (warm
// 458 against cold 432 once gram_column and the W = Z F Z formula took the hub form at stop 27;
// with the balanced units cold 345, warm 357 at stop 21; with the endgame cold 300, warm 337 at
// stop 9). The endgame's warm-start test is
// IpoptLogDet.EndgameReachesTheClosedFormInFewerIterations.
TEST(Design, WarmStartSkipsPhaseOneAndReachesTheColdOptimum) {
  DesignOptions o;
  o.alpha = 0.5, o.lambda1 = o.lambda2 = 1.0;
  o.objective = Objective::kWeighted;
  o.balance_units = false;
  IpoptLogDetSolver::Options barrier_only;
  barrier_only.primal_dual_endgame = false;
  IpoptLogDetSolver solver(barrier_only);
  const AugmentedSystem s = augment(small_plant());
  // Phase-I centering steps of a solve (-1: no barrier details).
  const auto phase1_steps = [](const ProgramResult& r) {
    const auto* details = r.sdp.details_as<IpoptLogDetDetails>();
    if (!details) return -1;
    int steps = 0;
    for (const IterationRecord& h : details->history)
      if (h.phase == 1) steps += h.inner_iterations;
    return steps;
  };
  // The solve at alpha = 0.5 (what synthesize runs), whose interior point is the hint.
  const DesignProgram same = build_design_program(s, o);
  const ProgramResult cold_same = solve(same.theorem->program, solver);
  ASSERT_TRUE(cold_same.is_success()) << cold_same.sdp.message;
  const Eigen::VectorXd hint = cold_same.sdp.warm_start_point();
  ASSERT_GT(hint.size(), 0);
  const ProgramResult warm_same = solve(same.theorem->program, solver, hint);
  ASSERT_TRUE(warm_same.is_success()) << warm_same.sdp.message;
  EXPECT_GT(phase1_steps(cold_same), 0);
  EXPECT_EQ(phase1_steps(warm_same), 0);
  EXPECT_NEAR(warm_same.sdp.objective, cold_same.sdp.objective,
              1e-6 * std::abs(cold_same.sdp.objective));
  o.alpha = 0.55;
  const Design cold = synthesize(s, o, solver);
  const Design warm = synthesize(s, o, solver, hint);
  ASSERT_TRUE(cold.is_success() && warm.is_success()) << cold.message << " / " << warm.message;
  EXPECT_NEAR(warm.objective, cold.objective, 1e-6 * cold.objective);
  std::printf(
      "centering steps at alpha 0.5: cold %d, warm %d (phase I %d, %d); at 0.55: cold %d, "
      "warm %d\n",
      cold_same.sdp.iterations, warm_same.sdp.iterations, phase1_steps(cold_same),
      phase1_steps(warm_same), cold.iterations, warm.iterations);
  // A hint of the wrong size is ignored (same answer as cold).
  const Design odd = synthesize(s, o, solver, Vector::Ones(3));
  EXPECT_EQ(odd.iterations, cold.iterations);
  // With the endgame the warm solve still reaches the cold optimum.
  const IpoptLogDetSolver with_endgame;
  const Design cold_e = synthesize(s, o, with_endgame),
               warm_e = synthesize(s, o, with_endgame, hint);
  ASSERT_TRUE(cold_e.is_success() && warm_e.is_success())
      << cold_e.message << " / " << warm_e.message;
  EXPECT_NEAR(warm_e.objective, cold_e.objective, 1e-6 * cold_e.objective);
  // Balanced units: the interior point of the balanced solve at alpha 0.5 (the units depend on
  // the plant alone, so they are the same at 0.55) warm-starts the balanced solve to its optimum.
  o.balance_units = true, o.alpha = 0.5;
  const Design first_b = synthesize(s, o, with_endgame);
  ASSERT_TRUE(first_b.is_success()) << first_b.message;
  o.alpha = 0.55;
  const Design cold_b = synthesize(s, o, with_endgame),
               warm_b = synthesize(s, o, with_endgame, first_b.interior_point);
  ASSERT_TRUE(cold_b.is_success() && warm_b.is_success())
      << cold_b.message << " / " << warm_b.message;
  EXPECT_NEAR(warm_b.objective, cold_b.objective, 1e-6 * cold_b.objective);
  EXPECT_NEAR(cold_b.objective, cold_e.objective, 1e-6 * cold_e.objective) << "units do not matter";
}

// balanced_units (plant.hpp): at its result the function it minimises is stationary in every
// log t_i, that is each state's row energy (off-diagonal Abar entries and the input rows, divided
// by t_i^2) equals its column energy (off-diagonal Abar entries and the output columns, times
// t_i^2), and each output row of [Cbar Dbar1 H] has norm 1. Checked on the scaled system by
// summing its entries here, independently of the iteration. Covariance: starting from any other
// units D gives the same units (the minimiser does not depend on the start).
TEST(Design, BalancedUnitsAreStationaryAndDoNotDependOnTheStart) {
  const AugmentedSystem sys = augment(small_plant());
  const Units u = balanced_units(sys, Units::identity(int(sys.Abar.rows()), int(sys.Cbar.rows())));
  const AugmentedSystem b = to_scaled(sys, u);
  const Eigen::Index N = b.Abar.rows();
  for (Eigen::Index i = 0; i < N; ++i) {
    double rows = b.Bbar1.row(i).squaredNorm() + b.Gbar.row(i).squaredNorm(),
           cols = b.Cbar.col(i).squaredNorm() + b.Cd.col(i).squaredNorm() +
                  b.C2.col(i).squaredNorm() + b.U1.col(i).squaredNorm() + b.U2.col(i).squaredNorm();
    if (b.Ebar.size()) rows += b.Ebar.row(i).squaredNorm();
    if (b.X0) rows += (*b.X0)[i] * (*b.X0)[i];
    for (Eigen::Index j = 0; j < N; ++j)
      if (j != i) rows += b.Abar(i, j) * b.Abar(i, j), cols += b.Abar(j, i) * b.Abar(j, i);
    EXPECT_NEAR(rows, cols, 1e-8 * (rows + cols)) << "state " << i;
  }
  for (Eigen::Index k = 0; k < b.Cbar.rows(); ++k)
    EXPECT_NEAR(
        b.Cbar.row(k).squaredNorm() + b.Dbar1.row(k).squaredNorm() + b.H.row(k).squaredNorm(), 1.0,
        1e-8)
        << "output " << k;
  Units start = Units::identity(int(N), int(sys.Cbar.rows()));
  for (Eigen::Index i = 0; i < N; ++i) start.state[i] = std::pow(10.0, double(i % 5) - 2.0);
  start.output[0] = 1e4;
  const Units v = balanced_units(sys, start);
  for (Eigen::Index i = 0; i < N; ++i) EXPECT_NEAR(v.state[i], u.state[i], 1e-6 * u.state[i]);
  for (Eigen::Index k = 0; k < v.output.size(); ++k)
    EXPECT_NEAR(v.output[k], u.output[k], 1e-6 * u.output[k]);
}

// small_plant's Gauss-Markov state w (augmented index 2) is driven by nothing in LMI (29): E
// enters only the H2 channel. Golden: the plant's construction (Bbar1, Gbar zero on w; w's row
// of Abar only W). For random_theorem1_plant the Markov states are nx..nx+nw-1 by construction.
TEST(Design, UnexcitedStatesAreTheUndrivenMarkovStates) {
  const AugmentedSystem s = augment(small_plant());
  EXPECT_EQ(unexcited_states(theorem1_matrices(s, make_supply_rate("hinf", 0.0, 1, 2), 0.0)),
            std::vector<int>{2});
  // With a decay rate sigma the shifted Abar keeps the same structure.
  EXPECT_EQ(unexcited_states(theorem1_matrices(s, make_supply_rate("hinf", 0.0, 1, 2), 0.05)),
            std::vector<int>{2});
}

// tests/sweep/scalar.yaml's plant (x' = -x + d1, y = x + 2 d2, z_d = -e; min gamma 4/5 in closed
// form, docs/sweeps.md) with a Gauss-Markov state w' = -w that feeds x and is driven by nothing in
// (29): w's estimation error only decays from its initial value, so the optimum stays 4/5.
Plant scalar_plant_with_markov_state() {
  Plant p;
  p.A = Matrix{{-1.0}};
  p.C = Matrix{{1.0}};
  p.G = Matrix{{0.0}};
  p.H = Matrix{{0.0}};
  p.U1 = Matrix{{0.0}};
  p.U2 = Matrix{{0.0}};
  p.B = Matrix{{1.0}};
  p.D = Matrix{{0.0}};
  p.W = Matrix{{-1.0}};
  p.E = Matrix{{0.1}};
  p.B1 = Matrix{{1.0, 0.0}};
  p.D1 = Matrix{{0.0, 2.0}};
  p.Bf = Matrix::Zero(1, 0);
  p.Df = Matrix::Zero(1, 0);
  p.Cd = Matrix{{-1.0, 0.0}};
  p.C2 = Matrix{{0.001, 0.0}};
  p.X0 = Vector::Ones(2);
  return p;
}

// min gamma: the face hint of the unexcited state is verified and taken (presolve says so), the
// gain does not correct w (its row of Lbar is exactly 0), (29) holds at the lifted point (dense
// evaluation, independent of the canonical form), and gamma is the closed form 4/5 (measured
// 0.8000008 on the scalar plant alone: the C2 term, docs/sweeps.md) and CSDP's optimum of the
// whole problem without facial reduction (the independent reference).
TEST(Design, UnexcitedStatesAreSolvedAwayWithoutChangingTheOptimum) {
  DesignOptions o;
  o.alpha = 0.01, o.lambda1 = o.lambda2 = 1.0;
  o.objective = Objective::kGamma;
  const AugmentedSystem s = augment(scalar_plant_with_markov_state());
  ASSERT_EQ(unexcited_states(theorem1_matrices(s, make_supply_rate("hinf", 1.0, 1, 2), 0.0)),
            std::vector<int>{1});
  const Design d = synthesize(s, o, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_usable()) << to_string(d.status) << ": " << d.message;
  EXPECT_EQ(d.status, SolutionStatus::kSolved) << d.message;
  EXPECT_NE(d.presolve.find("unexcited"), std::string::npos) << d.presolve;
  EXPECT_EQ(d.Lbar.row(1).cwiseAbs().maxCoeff(), 0.0);
  const Theorem1Matrices m = theorem1_matrices(s, d.supply, 0.0);
  // The lifted P2 carries t X on w with t far above the rest, so definiteness is read after the
  // congruence D F D, D = diag(|F_ii|)^{-1/2} (same inertia; Sylvester).
  const Matrix F = evaluate_lmi29(m, d.P1, d.P2, d.R1, d.gamma, o.alpha, d.lambda1, d.lambda2);
  const Vector Dj = F.diagonal().cwiseAbs().cwiseSqrt().cwiseInverse();
  const Matrix Fs = Dj.asDiagonal() * F * Dj.asDiagonal();
  // The optimum lies on the boundary of (29): the margin is small, but above rounding.
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<Matrix>(Fs).eigenvalues().maxCoeff(),
            -64 * std::numeric_limits<double>::epsilon() * Fs.norm());
  EXPECT_NEAR(d.gamma, 0.8, 2e-6);
  CsdpSolver::Options co;
  co.facial_reduction = false;
  const Design ref = synthesize(s, o, CsdpSolver(co));
  ASSERT_TRUE(ref.is_success()) << to_string(ref.status) << ": " << ref.message;
  EXPECT_TRUE(ref.presolve.find("facial") == std::string::npos) << ref.presolve;
  EXPECT_NEAR(d.gamma, ref.gamma, 1e-6 * ref.gamma);
}

// The H2 channel's noise input counts as an excitation: noise on w leaves no unexcited state.
TEST(Design, H2NoiseOnAStateExcitesIt) {
  const AugmentedSystem s = augment(scalar_plant_with_markov_state());
  const Theorem1Matrices m = theorem1_matrices(s, make_supply_rate("hinf", 1.0, 1, 2), 0.0);
  EXPECT_EQ(unexcited_states(m, {Matrix{{1.0}, {0.0}}}), std::vector<int>{1});
  EXPECT_TRUE(unexcited_states(m, {Matrix{{0.0}, {1.0}}}).empty());
}

// With an H2 channel (noise on x only) and a disk region (w's open-loop pole -1 inside it) the
// program's added LMIs carry P2 and their own Lyapunov matrices (Xh, the region's X), which
// build_theorem1's hint does not move; the design's fuller hint moves them too and is verified
// and taken (presolve says so). Golden: CSDP's optimum of the whole problem without facial
// reduction (independent reference); the gain does not correct w, and the lifted point passes
// the dense (29) and region checks of the certificates.
TEST(Design, UnexcitedStatesAreSolvedAwayWithRegionsAndH2) {
  DesignOptions o;
  o.alpha = 0.01, o.lambda1 = o.lambda2 = 1.0;
  o.objective = Objective::kH2;
  o.regions = {disk_region(-2.0, 1.8)};
  o.h2.noise_input = Matrix{{1.0}, {0.0}}, o.h2.noise_intensity = Matrix{{1.0}};
  o.h2.measurement_intensity = Matrix{{1.0}}, o.h2.output = Matrix{{1.0, 0.0}};
  o.h2.epsilon = 1e-3;
  const AugmentedSystem s = augment(scalar_plant_with_markov_state());
  const Design d = synthesize(s, o, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_usable()) << to_string(d.status) << ": " << d.message;
  EXPECT_TRUE(d.is_success()) << to_string(d.status) << ": " << d.message;
  EXPECT_NE(d.presolve.find("unexcited state(s) of Theorem 1 and its added LMIs"),
            std::string::npos)
      << d.presolve;
  EXPECT_EQ(d.Lbar.row(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(d.certificates.regions.passed);
  CsdpSolver::Options co;
  co.facial_reduction = false;
  const Design ref = synthesize(s, o, CsdpSolver(co));
  ASSERT_TRUE(ref.is_success()) << to_string(ref.status) << ": " << ref.message;
  EXPECT_TRUE(ref.presolve.find("facial") == std::string::npos) << ref.presolve;
  EXPECT_NEAR(d.h2_bound, ref.h2_bound, 1e-6 * ref.h2_bound);
}
