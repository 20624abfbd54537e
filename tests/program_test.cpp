// Block matrices, named LMIs and the canonical form: the canonical F(x) must equal the program's
// own expression evaluation at random points (two independent code paths).
#include "filtersynth/lmi/program.hpp"
#include "filtersynth/testing/matrix_compare.hpp"

#include <gmock/gmock.h>

namespace filtersynth::synthesis {
namespace {

using filtersynth::testing::MatricesNear;
using ::testing::HasSubstr;

TEST(BlockMatrix, InfersZeroBlocksAndFillsBySymmetry) {
  Program p;
  auto P = p.symmetric("P", 3);
  auto R = p.full("R", 3, 2);
  const Matrix A = Matrix::Random(3, 3), C = Matrix::Random(2, 3);
  BlockMatrix M(3);
  M.set(0, 0, sym(P * A) - sym(R * C));
  M.set(1, 0, Expr(R).T());  // lower triangle given: its transpose fills (0,1)
  M.set(2, 2, -1.0 * Expr(Matrix::Identity(4, 4)));
  const Lmi& l = p.add("thm", M < 0);
  EXPECT_EQ(l.block_sizes, (std::vector<int>{3, 2, 4}));
  EXPECT_EQ(l.size, 9);
  const Vector x = Vector::Random(p.layout().num_scalars);
  const Matrix E = p.evaluate_lmi(0, x);
  const VariableLayout lay = p.layout();
  const Matrix Pv = lay.value(P, x), Rv = lay.value(R, x);
  Matrix expected = Matrix::Zero(9, 9);
  expected.topLeftCorner(3, 3) =
      Pv * A + A.transpose() * Pv - Rv * C - C.transpose() * Rv.transpose();
  expected.block(0, 3, 3, 2) = Rv;
  expected.block(3, 0, 2, 3) = Rv.transpose();
  expected.bottomRightCorner(4, 4) = -Matrix::Identity(4, 4);
  EXPECT_TRUE(MatricesNear(E, expected, 1e-12));
  // The canonical form at x, through a different path.
  const SdpProblem sdp = p.canonicalize();
  ASSERT_EQ(sdp.blocks.size(), 1u);
  EXPECT_TRUE(MatricesNear(sdp.blocks[0].value(x), expected, 1e-12));
}

TEST(BlockMatrix, SizeConflictNamesTheBlock) {
  Program p;
  auto P = p.symmetric("P", 3);
  BlockMatrix M(2);
  M.set(0, 0, Expr(P));
  M.set(0, 1, Expr(Matrix::Zero(2, 2)), "Xi_12");
  try {
    p.add("thm1", M < 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("LMI 'thm1' block (0,1) 'Xi_12': rows 3 expected"));
    EXPECT_THAT(e.what(), HasSubstr("2 given"));
  }
  BlockMatrix U(3);
  U.set(0, 0, Expr(P));
  U.set(1, 1, Expr(P));
  EXPECT_THROW(p.add("no-size", U < 0), std::invalid_argument);  // block row 2 unknown
  BlockMatrix T(2);
  T.set(0, 1, Expr(Matrix::Zero(3, 3)));
  EXPECT_THROW(T.set(1, 0, Expr(Matrix::Zero(3, 3))), std::invalid_argument);  // given twice
}

TEST(Program, NonSymmetricDiagonalBlockIsRejected) {
  Program p;
  auto X = p.full("X", 2, 2);
  p.add("asym", Expr(X) < 0);
  try {
    (void)p.canonicalize();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("LMI 'asym' block (0,0)"));
    EXPECT_THAT(e.what(), HasSubstr("not symmetric"));
  }
  Program q;
  Matrix K(2, 2);
  K << 1, 2, 3, 4;
  auto s = q.scalar("s");
  q.add("const", Expr(K) + Expr(s) * Matrix(Matrix::Identity(2, 2)) < 0);
  EXPECT_THROW((void)q.canonicalize(), std::invalid_argument);
}

TEST(Program, SensesMarginsParametersAndObjective) {
  Program p;
  auto P = p.symmetric("P", 2);
  auto g = p.scalar("g");
  auto a = p.parameter("a", 2.0);
  p.add("P>I", Expr(P) - Expr(Matrix::Identity(2, 2)) > 0, 0.25);
  p.add("a", a * Expr(P) - Expr(g) * Matrix(Matrix::Identity(2, 2)) <= 0);
  p.minimize(Expr(g) + trace(Expr(P)));
  SdpProblem s = p.canonicalize();
  const Vector x = Vector::Random(p.layout().num_scalars);
  const VariableLayout lay = p.layout();
  const Matrix Pv = lay.value(P, x);
  const double gv = lay.value(g, x)(0, 0);
  // P - I > 0 with margin 0.25 becomes -(P - I) + 0.25 I <= 0.
  EXPECT_TRUE(MatricesNear(s.blocks[0].value(x),
                           -(Pv - Matrix::Identity(2, 2)) + 0.25 * Matrix::Identity(2, 2), 1e-12));
  EXPECT_TRUE(MatricesNear(s.blocks[1].value(x), 2.0 * Pv - gv * Matrix::Identity(2, 2), 1e-12));
  EXPECT_NEAR(s.c.dot(x) + s.c0, gv + Pv.trace(), 1e-12);
  a.set(3.0);  // re-canonicalise after a parameter change, without rebuilding
  s = p.canonicalize();
  EXPECT_TRUE(MatricesNear(s.blocks[1].value(x), 3.0 * Pv - gv * Matrix::Identity(2, 2), 1e-12));
  EXPECT_THROW(p.add("P>I", Expr(P) > 0), std::invalid_argument);      // duplicate name
  EXPECT_THROW(p.add("m", Expr(P) >= 0, 0.1), std::invalid_argument);  // margin on non-strict
  EXPECT_THROW(p.minimize(Expr(P)), std::invalid_argument);            // not 1x1
  EXPECT_THROW(p.symmetric("P", 2), std::invalid_argument);            // duplicate variable
  Program empty;
  EXPECT_THROW((void)empty.canonicalize(), std::invalid_argument);
}

}  // namespace
}  // namespace filtersynth::synthesis
