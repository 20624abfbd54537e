// LMI (29) as built by build_theorem1, against the blocks written out by hand here from the
// derivation in docs/theorem1.md (P2 in the (1,1) block), at random values of the variables.
#include "filtersynth/lmi/sdp.hpp"
#include "filtersynth/testing/matrix_compare.hpp"
#include "filtersynth/theorem1/lmi29.hpp"

#include <gmock/gmock.h>

namespace filtersynth::synthesis {
namespace {

using filtersynth::testing::MatricesNear;
using ::testing::HasSubstr;

Theorem1Matrices small_plant() {
  Theorem1Matrices m;
  const int n = 4, p = 2, ng = 3, nh = 2, nd = 2;
  m.Abar = Matrix::Random(n, n);
  m.Cbar = Matrix::Random(p, n);
  m.Gbar = Matrix::Random(n, ng);
  m.H = Matrix::Random(p, nh);
  m.Bbar1 = Matrix::Random(n, nd);
  m.Dbar1 = Matrix::Random(p, nd);
  m.U1 = Matrix::Random(ng, n);
  m.U2 = Matrix::Random(nh, n);
  m.Cd = Matrix::Random(1, n);
  m.C2 = Matrix::Random(1, n);
  m.Q = -Matrix::Identity(1, 1);
  m.S = Matrix::Random(1, nd);
  m.R0 = Matrix::Zero(nd, nd);
  m.Rg = 2.0 * Matrix::Identity(nd, nd);
  return m;
}

TEST(Theorem1, Lmi29MatchesTheBlocksWrittenOut) {
  const Theorem1Matrices m = small_plant();
  const double alpha = 0.7, l1 = 0.3, l2 = 0.2;
  auto t = build_theorem1(m, alpha, l1, l2);
  const VariableLayout lay = t->program.layout();
  const Vector x = Vector::Random(lay.num_scalars);
  const Matrix P1 = lay.value(t->P1, x), P2 = lay.value(t->P2, x), R1 = lay.value(t->R1, x);
  const double g = lay.value(t->gamma, x)(0, 0);
  const int n = 4, ng = 3, nh = 2, nd = 2;
  const Matrix PA = P2 * m.Abar - R1 * m.Cbar, PB = P2 * m.Bbar1 - R1 * m.Dbar1;
  // Q = -1 gives Q_- = +-1; the sign does not matter in (29) (it enters through a Schur
  // complement).
  const double qm = t->Qminus(0, 0);
  EXPECT_NEAR(std::abs(qm), 1.0, 1e-15);
  const int N = 2 * n + ng + nh + nd + 1 + 1;
  Matrix E = Matrix::Zero(N, N);
  int o[8] = {
      0, n, 2 * n, 2 * n + ng, 2 * n + ng + nh, 2 * n + ng + nh + nd, 2 * n + ng + nh + nd + 1, N};
  auto put = [&](int i, int j, const Matrix& B) {
    E.block(o[i], o[j], B.rows(), B.cols()) = B;
    if (i != j) E.block(o[j], o[i], B.cols(), B.rows()) = B.transpose();
  };
  put(0, 0, PA + PA.transpose() + l1 * m.U1.transpose() * m.U1 + l2 * m.U2.transpose() * m.U2);
  put(0, 1, P1 - P2 + alpha * PA.transpose());
  put(0, 2, P2 * m.Gbar);
  put(0, 3, -R1 * m.H);
  put(0, 4, PB - m.Cd.transpose() * m.S);
  put(0, 5, qm * m.Cd.transpose());
  put(0, 6, m.C2.transpose());
  put(1, 1, -alpha * (P2 + P2.transpose()));
  put(1, 2, alpha * P2 * m.Gbar);
  put(1, 3, -alpha * R1 * m.H);
  put(1, 4, alpha * PB);
  put(2, 2, -l1 * Matrix::Identity(ng, ng));
  put(3, 3, -l2 * Matrix::Identity(nh, nh));
  put(4, 4, -g * Matrix::Identity(nd, nd));  // gamma I - 2 gamma I
  put(5, 5, -Matrix::Identity(1, 1));
  put(6, 6, -Matrix::Identity(1, 1));
  EXPECT_TRUE(MatricesNear(t->program.evaluate_lmi(0, x), E, 1e-12));
  // The canonical form agrees with the expression evaluation.
  EXPECT_TRUE(MatricesNear(t->program.canonicalize().blocks[0].value(x), E, 1e-12));
  // alpha is a parameter: change it, no rebuild.
  t->alpha.set(2.0);
  const Matrix E2 = t->program.evaluate_lmi(0, x);
  EXPECT_TRUE(MatricesNear(E2.block(n, n, n, n), -2.0 * (P2 + P2.transpose()), 1e-12));
}

// The two writings of LMI (29) -- the builder's (build_theorem1, canonicalised) and the dense
// formula the certificates and `filtersynth certify` use (evaluate_lmi29) -- agree at random
// points, for a supply rate with S != 0 and for one without Q (no z_d row) and without C2.
TEST(Theorem1, BuilderAndEvaluateLmi29AgreeAtRandomPoints) {
  for (int variant = 0; variant < 2; ++variant) {
    Theorem1Matrices m = small_plant();
    if (variant == 1) {
      m.Q = Matrix::Zero(1, 1);
      m.C2 = Matrix(0, 4);
      m.R0 = 0.3 * Matrix::Identity(2, 2);
    }
    const double alpha = 1.3, l1 = 0.4, l2 = 0.9;
    auto t = build_theorem1(m, alpha, l1, l2);
    const VariableLayout lay = t->program.layout();
    const SdpProblem canonical = t->program.canonicalize();
    for (int trial = 0; trial < 5; ++trial) {
      const Vector x = Vector::Random(lay.num_scalars);
      const Matrix built = canonical.blocks[0].value(x);
      const Matrix formula =
          evaluate_lmi29(m, lay.value(t->P1, x), lay.value(t->P2, x), lay.value(t->R1, x),
                         lay.value(t->gamma, x)(0, 0), alpha, l1, l2);
      ASSERT_EQ(built.rows(), formula.rows()) << "variant " << variant;
      // The z_d row carries Q_-, whose sign is the eigensolver's choice: compare up to it by
      // comparing the congruence-invariant Gram of that column block, and the rest exactly.
      const Eigen::Index nq = t->Qminus.rows(), n2 = m.C2.rows(), N = built.rows();
      const Eigen::Index oq = N - nq - n2;
      EXPECT_TRUE(MatricesNear(built.topLeftCorner(oq, oq), formula.topLeftCorner(oq, oq), 1e-12));
      EXPECT_TRUE(MatricesNear(built.middleCols(oq, nq) * built.middleCols(oq, nq).transpose(),
                               formula.middleCols(oq, nq) * formula.middleCols(oq, nq).transpose(),
                               1e-12));
      EXPECT_TRUE(MatricesNear(built.rightCols(n2), formula.rightCols(n2), 1e-12));
    }
  }
}

TEST(Theorem1, BadDimensionsAndSupplyRatesAreNamed) {
  Theorem1Matrices m = small_plant();
  m.Dbar1 = Matrix::Zero(3, 2);
  try {
    (void)build_theorem1(m, 1, 1, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("Dbar1 2x2 expected, 3x2 given"));
  }
  m = small_plant();
  m.Q = Matrix::Identity(1, 1);
  EXPECT_THROW((void)build_theorem1(m, 1, 1, 1), std::invalid_argument);  // Q not <= 0
  m = small_plant();
  EXPECT_THROW((void)build_theorem1(m, -1, 1, 1), std::invalid_argument);  // alpha <= 0
}

}  // namespace
}  // namespace filtersynth::synthesis
