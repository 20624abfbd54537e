// Presolve (lmi/presolve.hpp): the facial reduction of monotone free variables, its lift and its
// dual padding, against closed forms written out here; and the cases it must leave alone.
#include "filtersynth/lmi/presolve.hpp"
#include "filtersynth/solvers/csdp_solver.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/sdp_examples.hpp"

#include <gmock/gmock.h>
#include <Eigen/Eigenvalues>

namespace filtersynth::synthesis {
namespace {

using ::testing::HasSubstr;

// One block from dense coefficient matrices F0, F1, ..., Fm (m = coefficients.size() - 1 variables
// come first; F0 is the last entry, as in SdpBlock::data).
SdpBlock dense_block(const std::string& name, const std::vector<Eigen::MatrixXd>& F) {
  SdpBlock b;
  b.name = name;
  b.size = int(F.front().rows());
  std::vector<Eigen::Triplet<double>> t;
  for (size_t i = 0; i < F.size(); ++i)
    for (int c = 0; c < b.size; ++c)
      for (int r = 0; r <= c; ++r)
        if (F[i](r, c) != 0.0)
          t.emplace_back(int(SdpBlock::packed_index(r, c)), int(i), F[i](r, c));
  b.data.resize(Eigen::Index(b.size) * (b.size + 1) / 2, Eigen::Index(F.size()));
  b.data.setFromTriplets(t.begin(), t.end());
  return b;
}

Eigen::MatrixXd mat2(double a, double b, double c, double d) {
  Eigen::MatrixXd M(2, 2);
  M << a, b, c, d;
  return M;
}

Eigen::MatrixXd scalar(double a) {
  return Eigen::MatrixXd::Constant(1, 1, a);
}

// free_level in canonical form: variables (x, g); block 'level' [-x 1; 1 -g] <= 0 and block
// 'x>=1' 1 - x <= 0; cost (1, cost_g).
SdpProblem free_level(double cost_g = 0.0, const Eigen::MatrixXd& Fg = mat2(0, 0, 0, -1)) {
  SdpProblem p;
  p.c = Eigen::Vector2d(1.0, cost_g);
  p.blocks.push_back(dense_block("level", {mat2(-1, 0, 0, 0), Fg, mat2(0, 1, 1, 0)}));
  p.blocks.push_back(dense_block("x>=1", {scalar(-1), scalar(0), scalar(1)}));
  p.variable_names = {"x", "g"};
  return p;
}

TEST(Presolve, FreeLevelIsRemovedWithItsRow) {
  const Presolved pre = presolve(free_level());
  ASSERT_EQ(pre.faces.size(), 1u);
  EXPECT_EQ(pre.faces[0].variable, 1);
  EXPECT_EQ(pre.faces[0].rows[0], std::vector<int>{1});
  EXPECT_TRUE(pre.faces[0].rows[1].empty());
  EXPECT_EQ(pre.kept, std::vector<int>{0});
  ASSERT_EQ(pre.problem.blocks.size(), 2u);
  EXPECT_EQ(pre.problem.blocks[0].size, 1);  // [-x]
  EXPECT_DOUBLE_EQ(pre.problem.blocks[0].coefficient(0)(0, 0), -1.0);
  EXPECT_THAT(pre.report, HasSubstr("facial reduction"));
  EXPECT_THAT(pre.report, HasSubstr("(g)"));
}

// Closed form of the lift: [-x 1; 1 -g] < 0 iff x > 0 and g > 1/x, so t* = 1/x and the lift is
// g = t* + |t*| = 2/x.
TEST(Presolve, LiftIsTheSchurComplementThreshold) {
  const SdpProblem p = free_level();
  const Presolved pre = presolve(p);
  for (double x : {1.0, 0.25, 3.0}) {
    const Eigen::VectorXd full = pre.to_original(Eigen::VectorXd::Constant(1, x));
    ASSERT_EQ(full.size(), 2);
    EXPECT_DOUBLE_EQ(full[0], x);
    EXPECT_NEAR(full[1], 2.0 / x, 1e-12 * (2.0 / x));
    EXPECT_GT(full[0] * full[1], 1.0);  // strictly feasible, from the closed form
  }
  // A reduced point that is not strictly feasible on the kept rows is not lifted.
  EXPECT_EQ(pre.to_original(Eigen::VectorXd::Constant(1, -1.0))[1], 0.0);
}

// The reduced dual padded with zeros satisfies the original's dual equations
// c_i + sum_j <F_ji, Y_j> = 0 for every variable, the removed g included (<F_g, Y> = 0 = c_g).
TEST(Presolve, PaddedDualSolvesTheOriginalDualEquations) {
  const SdpProblem p = free_level();
  const Presolved pre = presolve(p);
  // Reduced dual: y on [-x], z on [1 - x]: the x equation is 1 - y - z = 0.
  const std::vector<Eigen::MatrixXd> reduced{scalar(0.3), scalar(0.7)};
  const auto Y = pre.to_original_dual(reduced);
  ASSERT_EQ(Y.size(), 2u);
  EXPECT_EQ(Y[0], mat2(0.3, 0, 0, 0));
  for (int i = 0; i < 2; ++i) {
    double r = p.c[i];
    for (size_t j = 0; j < 2; ++j) r += (p.blocks[j].coefficient(i) * Y[j]).trace();
    EXPECT_NEAR(r, 0.0, 1e-15) << "variable " << i;
  }
  EXPECT_TRUE(pre.to_original_dual({scalar(1.0)}).empty());  // wrong number of blocks
}

TEST(Presolve, LeavesWhatIsNotAMonotoneFreeVariableAlone) {
  // A cost on g: increasing it is not free.
  EXPECT_TRUE(presolve(free_level(0.5)).faces.empty());
  // g's coefficient only semidefinite on its support rows (rank 1): no exact face.
  EXPECT_TRUE(presolve(free_level(0.0, mat2(-1, -1, -1, -1))).faces.empty());
  // Indefinite: g helps one row and hurts another.
  EXPECT_TRUE(presolve(free_level(0.0, mat2(1, 0, 0, -1))).faces.empty());
  // A variable with a cost that enters only g's row would be stranded ("unbounded" read from
  // presolve alone): the step is not taken and the back-end decides.
  SdpProblem p = free_level();
  p.c = Eigen::Vector3d(1.0, 0.0, 1.0);
  p.blocks[0] = dense_block(
      "level", {mat2(-1, 0, 0, 0), mat2(0, 0, 0, -1), mat2(0, 0, 0, 1), mat2(0, 1, 1, 0)});
  p.blocks[1] = dense_block("x>=1", {scalar(-1), scalar(0), scalar(0), scalar(1)});
  p.variable_names = {"x", "g", "y"};
  const Presolved pre = presolve(p);
  EXPECT_TRUE(pre.faces.empty());
  EXPECT_TRUE(pre.unbounded.empty());
}

// End to end through both back-ends: optimum 1 (closed form), certified, at a lifted point that
// satisfies x g > 1.
TEST(Presolve, BothBackEndsSolveTheReducedProblemAndReturnALiftedPoint) {
  const SdpProblem p = free_level();
  const IpoptLogDetSolver ipopt;
  const CsdpSolver csdp;
  for (const SdpSolver* s :
       {static_cast<const SdpSolver*>(&ipopt), static_cast<const SdpSolver*>(&csdp)}) {
    SCOPED_TRACE(s->name());
    const SdpResult r = s->solve(p);
    EXPECT_EQ(r.status, SolutionStatus::kSolved) << r.message;
    ASSERT_EQ(r.x.size(), 2);
    EXPECT_NEAR(r.objective, 1.0, 1e-7);
    EXPECT_GT(r.x[0] * r.x[1], 1.0);
    EXPECT_THAT(r.presolve, HasSubstr("facial reduction"));
  }
}

}  // namespace
}  // namespace filtersynth::synthesis
