// The LMI builder's expressions, checked against direct Eigen arithmetic on random values.
#include "filtersynth/lmi/expression.hpp"
#include "filtersynth/lmi/program.hpp"
#include "filtersynth/testing/matrix_compare.hpp"

#include <gmock/gmock.h>

namespace filtersynth::synthesis {
namespace {

using filtersynth::testing::MatricesNear;
using ::testing::HasSubstr;

TEST(Expression, ProductsSumsTransposeAgainstEigen) {
  Program p;
  auto X = p.full("X", 3, 2);
  auto S = p.symmetric("S", 3);
  auto a = p.parameter("alpha", 0.5);
  const Matrix L = Matrix::Random(4, 3), R = Matrix::Random(2, 5), K = Matrix::Random(4, 5),
               M = Matrix::Random(4, 5);
  const Expr e = L * X * R + 2.0 * Expr(K) - a * (L * S * L.transpose() * M);
  Valuation v;
  v[X.data()->id] = Matrix::Random(3, 2);
  Matrix Sv = Matrix::Random(3, 3);
  Sv = (Sv + Sv.transpose()).eval();
  v[S.data()->id] = Sv;
  EXPECT_EQ(e.rows(), 4);
  EXPECT_EQ(e.cols(), 5);
  const Expr& e2 = e;
  const Matrix expected = L * v[X.data()->id] * R + 2.0 * K - 0.5 * (L * Sv * L.transpose() * M);
  EXPECT_TRUE(MatricesNear(e2.evaluate(v), expected, 1e-12));
  EXPECT_TRUE(MatricesNear(e2.T().evaluate(v), expected.transpose(), 1e-12));
  a.set(2.0);  // parameters are read at evaluation time
  const Matrix expected2 = L * v[X.data()->id] * R + 2.0 * K - 2.0 * (L * Sv * L.transpose() * M);
  EXPECT_TRUE(MatricesNear(e2.evaluate(v), expected2, 1e-12));
}

TEST(Expression, SymAndTraceAndScalarVariable) {
  Program p;
  auto P = p.symmetric("P", 3);
  auto g = p.scalar("gamma");
  const Matrix A = Matrix::Random(3, 3);
  Valuation v;
  Matrix Pv = Matrix::Random(3, 3);
  Pv = Pv * Pv.transpose();
  v[P.data()->id] = Pv;
  v[g.data()->id] = Matrix::Constant(1, 1, 1.5);
  EXPECT_TRUE(MatricesNear(sym(P * A).evaluate(v), Pv * A + A.transpose() * Pv, 1e-12));
  EXPECT_TRUE(
      MatricesNear(trace(P * A).evaluate(v), Matrix::Constant(1, 1, (Pv * A).trace()), 1e-12));
  EXPECT_TRUE(MatricesNear((Expr(g) * A).evaluate(v), 1.5 * A, 1e-12));
  EXPECT_TRUE(MatricesNear((A * Expr(g)).evaluate(v), 1.5 * A, 1e-12));
}

TEST(Expression, VariableScalarsRoundTrip) {
  Program p;
  auto S = p.symmetric("S", 4);
  auto F = p.full("F", 2, 3);
  auto D = p.diagonal("D", 3);
  EXPECT_EQ(S.num_scalars(), 10);
  EXPECT_EQ(F.num_scalars(), 6);
  EXPECT_EQ(D.num_scalars(), 3);
  const Vector s = Vector::LinSpaced(10, 1, 10);
  const Matrix Sm = S.from_scalars(s);
  EXPECT_TRUE(MatricesNear(Sm, Sm.transpose(), 0));
  EXPECT_TRUE(MatricesNear(S.to_scalars(Sm), s, 0));
  EXPECT_THROW(S.from_scalars(Vector::Zero(9)), std::invalid_argument);
}

TEST(Expression, DimensionErrorsNameBothSizes) {
  Program p;
  auto X = p.full("X", 3, 2);
  try {
    (void)(Expr(X) + Expr(Matrix::Zero(3, 3)));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("3x2 + 3x3"));
  }
  try {
    (void)(Matrix::Zero(2, 2) * X);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("2x2 * 3x2"));
  }
  EXPECT_THROW(sym(Expr(X)), std::invalid_argument);
  Matrix bad = Matrix::Zero(2, 2);
  bad(0, 1) = std::nan("");
  EXPECT_THROW(Expr{bad}, std::invalid_argument);
  // A 1x1 expression holding a matrix variable (u'Xv) cannot scale a matrix.
  EXPECT_THROW((Matrix::Ones(1, 3) * X * Matrix::Ones(2, 1)) * Matrix::Identity(3, 3),
               std::invalid_argument);
}

}  // namespace
}  // namespace filtersynth::synthesis
