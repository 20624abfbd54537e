// condition_p1 (theorem1/conditioning.hpp): among points within the objective slack, a better
// conditioned P1. The reconditioned design is checked with code other than the conditioning's:
// the certificates (SLICOT's H-infinity norm and J2, the own dense evaluation of LMI (29) in the
// user's units, the closed-loop poles) and Eigen's eigenvalues of the returned P1.

#include "filtersynth/theorem1/conditioning.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/small_plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

using namespace filtersynth::synthesis;
using filtersynth::testing::small_plant;

namespace {

DesignOptions badly_scaled_options() {
  DesignOptions o;
  o.alpha = 0.5, o.lambda1 = o.lambda2 = 1.0;
  o.objective = Objective::kWeighted;  // gamma + X0'P1 X0: P1 is pinned along X0 only
  o.units.state = Vector(4);
  o.units.state << 10.0, 0.1, 3.0, 0.5;
  o.units.output = Vector(2);
  o.units.output << 0.01, 100.0;
  return o;
}

}  // namespace

TEST(Conditioning, ConditionNumberOfClosedForms) {
  EXPECT_DOUBLE_EQ(condition_number(Matrix{{4.0, 0.0}, {0.0, 0.5}}), 8.0);
  // [[2, 1], [1, 2]] has eigenvalues 1 and 3.
  EXPECT_NEAR(condition_number(Matrix{{2.0, 1.0}, {1.0, 2.0}}), 3.0, 1e-14);
  EXPECT_TRUE(std::isinf(condition_number(Matrix{{1.0, 0.0}, {0.0, -1e-3}})));
}

TEST(Conditioning, KeepsTheObjectiveAndImprovesP1) {
  const AugmentedSystem sys = augment(small_plant());
  const DesignOptions o = badly_scaled_options();
  IpoptLogDetSolver solver;
  const Design d = synthesize(sys, o, solver);
  ASSERT_TRUE(d.is_usable()) << d.message;
  const Design c = condition_p1(sys, o, solver, d);
  ASSERT_TRUE(c.is_usable()) << c.message;
  ASSERT_NE(c.message.find("P1 reconditioned"), std::string::npos) << c.message;

  // The objective stays within the slack of the solved design's (recomputed from the returned
  // variables by design_from_result, in the user's units).
  EXPECT_LE(c.objective, d.objective * (1.0 + o.condition_slack) + 1e-12);
  const Eigen::VectorXd ed = Eigen::SelfAdjointEigenSolver<Matrix>(d.P1).eigenvalues();
  const Eigen::VectorXd ec = Eigen::SelfAdjointEigenSolver<Matrix>(c.P1).eigenvalues();
  ASSERT_GT(ec[0], 0.0);
  EXPECT_LT(ec[3] / ec[0], ed[3] / ed[0]);
  // Every certificate of the new gain, computed from the gain alone, passed; LMI (29) holds.
  EXPECT_TRUE(c.certificates.passed);
  EXPECT_LT(c.certificates.lmi_max_eigenvalue, 0.0);
  EXPECT_LE(c.certificates.hinf.value * c.certificates.hinf.value, c.gamma * (1 + 1e-6));
  EXPECT_EQ(c.status, d.status == SolutionStatus::kSolved && c.objective > d.objective * (1 + 1e-12)
                          ? SolutionStatus::kSolvedInaccurate
                          : d.status);
}

TEST(Conditioning, UnusableDesignIsReturnedWithANote) {
  const AugmentedSystem sys = augment(small_plant());
  Design d;  // not solved
  IpoptLogDetSolver solver;
  const Design c = condition_p1(sys, badly_scaled_options(), solver, d);
  EXPECT_EQ(c.status, d.status);
  EXPECT_NE(c.message.find("not usable"), std::string::npos) << c.message;
}
