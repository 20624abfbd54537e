// Exact derivatives of the log-det barrier against central finite differences, for dense,
// diagonal (LP) and CHOLMOD-factorised blocks, and CHOLMOD against the dense path.
#include "barrier.hpp"
#include "dense_blas.hpp"
#include "filtersynth/testing/matrix_compare.hpp"
#include "primal_dual.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace filtersynth::synthesis::internal {
namespace {

using filtersynth::testing::MatricesNear;

// A random problem whose x = 0 is strictly feasible: F0 = -I - (random small symmetric).
SdpProblem random_problem(int m, int N, bool diagonal, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> u(0, 1);
  SdpProblem p;
  p.c = Eigen::VectorXd::Zero(m);
  SdpBlock b;
  b.name = "b";
  b.size = N;
  b.diagonal = diagonal;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i <= m; ++i) {
    for (int c = 0; c < N; ++c)
      for (int r = 0; r <= c; ++r) {
        if (diagonal && r != c) continue;
        if (r == c && i == m) {
          t.emplace_back(int(SdpBlock::packed_index(r, c)), i, -1.0 - 0.1 * u(rng));
        } else if (u(rng) < density || (r == c && u(rng) < 0.3)) {
          t.emplace_back(int(SdpBlock::packed_index(r, c)), i, (i == m ? 0.01 : 0.3) * nd(rng));
        }
      }
  }
  b.data.resize(Eigen::Index(N) * (N + 1) / 2, m + 1);
  b.data.setFromTriplets(t.begin(), t.end());
  p.blocks.push_back(b);
  return p;
}

// Theorem-1-shaped coefficients: F_i has two full rows a, b (P_ab entering as E_ab A + A' E_ab)
// and a diagonal entry (its alpha E_ab term), so two hubs cover each (hub_form.hpp); F0 = -I - 0.1
// diag(random) keeps x = 0 strictly feasible.
SdpProblem arrow_problem(int m, int N, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  std::uniform_int_distribution<int> row(0, N - 1);
  SdpProblem p;
  p.c = Eigen::VectorXd::Zero(m);
  SdpBlock b;
  b.name = "arrow";
  b.size = N;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < m; ++i) {
    const int a = row(rng), c = (a + 1 + row(rng) % (N - 1)) % N;
    for (int k = 0; k < N; ++k) {
      t.emplace_back(int(SdpBlock::packed_index(std::min(a, k), std::max(a, k))), i, 0.3 * nd(rng));
      if (k != a)
        t.emplace_back(int(SdpBlock::packed_index(std::min(c, k), std::max(c, k))), i,
                       0.3 * nd(rng));
    }
  }
  for (int r = 0; r < N; ++r)
    t.emplace_back(int(SdpBlock::packed_index(r, r)), m, -1.0 - 0.1 * std::abs(nd(rng)));
  b.data.resize(Eigen::Index(N) * (N + 1) / 2, m + 1);
  b.data.setFromTriplets(t.begin(), t.end());  // duplicates (the (a, c) entry) are summed
  p.blocks.push_back(b);
  return p;
}

void check_derivatives(const SdpProblem& p, const BarrierOptions& o, int expect_sparse) {
  LogDetBarrier bar(p, o);
  EXPECT_EQ(bar.num_sparse_blocks(), expect_sparse);
  const int m = p.num_variables();
  const Eigen::VectorXd x = 0.05 * Eigen::VectorXd::Random(m);
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  ASSERT_TRUE(bar.derivatives(x, &g, &H));
  const double h = 1e-5;
  Eigen::VectorXd gfd(m);
  Eigen::MatrixXd Hfd(m, m);
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    double fp = 0, fm = 0;
    ASSERT_TRUE(bar.value(xp, &fp));
    ASSERT_TRUE(bar.value(xm, &fm));
    gfd[i] = (fp - fm) / (2 * h);
    Eigen::VectorXd gp, gm;
    ASSERT_TRUE(bar.derivatives(xp, &gp, nullptr));
    ASSERT_TRUE(bar.derivatives(xm, &gm, nullptr));
    Hfd.col(i) = (gp - gm) / (2 * h);
  }
  const double gs = std::max(1.0, g.lpNorm<Eigen::Infinity>()),
               hs = std::max(1.0, H.lpNorm<Eigen::Infinity>());
  EXPECT_TRUE(MatricesNear(g, gfd, 1e-6 * gs));
  EXPECT_TRUE(MatricesNear(H, Hfd, 1e-5 * hs));
  EXPECT_TRUE(MatricesNear(H, H.transpose(), 0.0));
}

TEST(Barrier, DenseBlockDerivatives) {
  check_derivatives(random_problem(12, 9, false, 0.3, 1), {}, 0);
}
TEST(Barrier, DenseBlockBothHessianFormulas) {
  // Very sparse coefficients select the entry-pair formula, dense ones the W = Z F Z formula.
  check_derivatives(random_problem(30, 12, false, 0.02, 2), {}, 0);
  check_derivatives(random_problem(8, 12, false, 0.9, 3), {}, 0);
}
TEST(Barrier, DiagonalBlockDerivatives) {
  check_derivatives(random_problem(7, 10, true, 1.0, 4), {}, 0);
}
TEST(Barrier, CholmodBlockDerivativesAndAgreementWithDense) {
  const SdpProblem p = random_problem(6, 60, false, 0.01, 5);
  check_derivatives(p, BarrierOptions{50, 0.2}, 1);
  LogDetBarrier dense(p, BarrierOptions{1000, 0.0}), sparse(p, BarrierOptions{50, 0.2});
  ASSERT_EQ(sparse.num_sparse_blocks(), 1);
  const Eigen::VectorXd x = 0.05 * Eigen::VectorXd::Random(6);
  double fd = 0, fs = 0;
  ASSERT_TRUE(dense.value(x, &fd));
  ASSERT_TRUE(sparse.value(x, &fs));
  EXPECT_NEAR(fd, fs, 1e-10 * std::abs(fd));
}

// The operator the primal-dual endgame uses, against dense assembly from SdpBlock (an independent
// path through the packed data): S = -F(x), A(d) = sum d_i F_i, A*(Y)_i = tr(F_i Y), and
// scaled_hessian(W)_ik = tr(F_i W F_k W) for a random symmetric positive definite W.
enum class Formula { kEntryPair, kWFW, kHubs, kDiagonal };
void check_operator(const SdpProblem& p, unsigned seed, Formula formula) {
  LogDetBarrier bar(p, {});
  const SdpBlock& b = p.blocks[0];
  const int m = p.num_variables(), N = b.size;
  // The test is about both Hessian formulas: make sure the one named is the one that runs.
  const int wfw = bar.dense_formula_count(0), vars = bar.block_variable_count(0);
  // Sparse data: the cost model picks the entry-pair formula for most variables (the densest
  // few still take W F W).
  if (formula == Formula::kEntryPair) {
    EXPECT_LT(2 * wfw, vars) << wfw << " of " << vars;
  }
  if (formula == Formula::kWFW) {
    EXPECT_EQ(wfw, vars);
  }
  // Arrow coefficients take the hub form, and (but the last few, where the entry pairs are
  // cheaper) the W F W formula through it; dense random ones mostly do not (a few rows cover no
  // more than half the touched rows).
  const int hubs = bar.hub_form_count(0);
  if (formula == Formula::kHubs) {
    EXPECT_EQ(hubs, vars);
    EXPECT_GT(2 * wfw, vars) << wfw << " of " << vars;
  }
  if (formula == Formula::kWFW) {
    EXPECT_LT(2 * hubs, vars) << hubs << " of " << vars;
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  Eigen::VectorXd x(m), d(m);
  for (int i = 0; i < m; ++i) {
    x[i] = 0.05 * nd(rng);
    d[i] = nd(rng);
  }
  auto as_dense = [&](const Eigen::MatrixXd& v) {
    return b.diagonal ? Eigen::MatrixXd(v.col(0).asDiagonal()) : v;
  };
  EXPECT_TRUE(MatricesNear(as_dense(bar.slack(0, x)), -b.value(x), 1e-14));
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < m; ++i) Ad += d[i] * b.coefficient(i);
  EXPECT_TRUE(MatricesNear(as_dense(bar.apply(0, d)), Ad, 1e-13));
  Eigen::MatrixXd G(N, N);
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) G(r, c) = nd(rng);
  Eigen::MatrixXd W = G * G.transpose() + Eigen::MatrixXd::Identity(N, N);
  if (b.diagonal) W = Eigen::MatrixXd(W.diagonal().asDiagonal());
  const Eigen::MatrixXd Wv = b.diagonal ? Eigen::MatrixXd(W.diagonal()) : W;
  // scaled_gram takes a factor of W: the Cholesky factor (dense), sqrt(w) (diagonal).
  const Eigen::MatrixXd Gv = b.diagonal ? Eigen::MatrixXd(Wv.array().sqrt())
                                        : Eigen::MatrixXd(Eigen::LLT<Eigen::MatrixXd>(W).matrixL());
  Eigen::VectorXd adj = Eigen::VectorXd::Zero(m);
  bar.add_adjoint(0, Wv, &adj);
  Eigen::MatrixXd M;
  bar.scaled_hessian({Wv}, &M);
  Eigen::MatrixXd Mref(m, m);
  Eigen::VectorXd adj_ref(m);
  for (int i = 0; i < m; ++i) {
    adj_ref[i] = (b.coefficient(i).array() * W.array()).sum();
    for (int k = 0; k < m; ++k) Mref(i, k) = (b.coefficient(i) * W * b.coefficient(k) * W).trace();
  }
  EXPECT_TRUE(MatricesNear(adj, adj_ref, 1e-12 * std::max(1.0, adj_ref.lpNorm<Eigen::Infinity>())));
  // The floor's pairings <|W|, |F_i|> and <|W|, |F_0|>, assembled densely.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m), w_ref(m);
  const double w0 = bar.absolute_pairings(0, Wv, &w);
  for (int i = 0; i < m; ++i)
    w_ref[i] = (b.coefficient(i).cwiseAbs().array() * W.cwiseAbs().array()).sum();
  EXPECT_TRUE(MatricesNear(w, w_ref, 1e-12 * std::max(1.0, w_ref.lpNorm<Eigen::Infinity>())));
  EXPECT_NEAR(w0, (b.coefficient(m).cwiseAbs().array() * W.cwiseAbs().array()).sum(),
              1e-12 * std::max(1.0, std::abs(w0)));
  EXPECT_TRUE(MatricesNear(M, Mref, 1e-12 * std::max(1.0, Mref.lpNorm<Eigen::Infinity>())));
  // The Frobenius Gram matrix (W = I), from the sparse entries, against the dense traces.
  Eigen::MatrixXd Fref(m, m);
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < m; ++k) Fref(i, k) = (b.coefficient(i) * b.coefficient(k)).trace();
  EXPECT_TRUE(MatricesNear(bar.frobenius_gram(), Fref,
                           1e-12 * std::max(1.0, Fref.lpNorm<Eigen::Infinity>())));
  // The Gram form (the primal-dual Schur complement) is the same matrix by another route.
  Eigen::MatrixXd Mg;
  bar.scaled_gram({Gv}, &Mg);
  EXPECT_TRUE(MatricesNear(Mg, Mref, 1e-12 * std::max(1.0, Mref.lpNorm<Eigen::Infinity>())));
}

TEST(Barrier, EndgameOperatorMatchesDenseAssembly) {
  check_operator(random_problem(30, 12, false, 0.02, 7), 1, Formula::kEntryPair);
  check_operator(random_problem(8, 12, false, 0.9, 8), 2, Formula::kWFW);
  check_operator(random_problem(7, 10, true, 1.0, 9), 3, Formula::kDiagonal);
  check_operator(arrow_problem(40, 9, 10), 4, Formula::kHubs);
}

// The hub form against the dense congruence G' F G of the matrix it was built from (Eigen's
// product: an independent route), on an arrow (two hubs) with a diagonal entry on a hub and one off
// them, for a general G (gram_column's factor) and a symmetric one (the barrier's Z).
TEST(Barrier, HubFormIsTheCongruenceOfItsMatrix) {
  const int N = 7;
  std::vector<SymmetricEntry> e;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(N, N);
  const auto add = [&](int r, int c, double v) {
    e.push_back({std::min(r, c), std::max(r, c), v});
    F(r, c) += v;
    if (r != c) F(c, r) += v;
  };
  for (int k = 0; k < N; ++k) add(2, k, 0.5 + k);
  for (int k = 0; k < N; ++k)
    if (k != 2) add(5, k, 1.5 - 0.25 * k);
  HubForm hub;
  ASSERT_TRUE(hub.build(e.data(), e.data() + e.size(), 2));
  EXPECT_EQ(hub.hubs.size(), 2u);
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd G(N, N), U, out;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) G(r, c) = nd(rng);
  const Eigen::MatrixXd T = G.transpose() * F * G;
  hub.congruence(G.transpose(), &U, &out);
  EXPECT_TRUE(MatricesNear(out, T, 1e-13 * T.lpNorm<Eigen::Infinity>()));
  Eigen::VectorXd packed(N * (N + 1) / 2);
  hub.congruence_packed(G.transpose(), &U, packed);
  for (int c = 0, q = 0; c < N; ++c)
    for (int r = 0; r <= c; ++r, ++q)
      EXPECT_NEAR(packed[q], (r == c ? 1.0 : std::sqrt(2.0)) * T(r, c),
                  1e-13 * T.lpNorm<Eigen::Infinity>());
  const Eigen::MatrixXd Z = G * G.transpose();
  hub.congruence(Z, &U, &out);
  const Eigen::MatrixXd ZFZ = Z * F * Z;
  EXPECT_TRUE(MatricesNear(out, ZFZ, 1e-13 * ZFZ.lpNorm<Eigen::Infinity>()));
  // A diagonal entry off both hubs needs a third; with at most two the form declines, empty.
  add(0, 0, 2.0);
  EXPECT_FALSE(hub.build(e.data(), e.data() + e.size(), 2));
  EXPECT_TRUE(hub.hubs.empty() && hub.spokes.empty());
  ASSERT_TRUE(hub.build(e.data(), e.data() + e.size(), 3));
  hub.congruence(G.transpose(), &U, &out);
  const Eigen::MatrixXd T3 = G.transpose() * F * G;
  EXPECT_TRUE(MatricesNear(out, T3, 1e-13 * T3.lpNorm<Eigen::Infinity>()));
}

// The two-stage QR of the Gram factor (LogDetBarrier::gram_layout, Householder::split_row): a
// block over all 12 variables and a second block over variables 3, 7, 9 only. Checked against
// what a QR must satisfy, with the Schur complement of scaled_gram (itself checked against dense
// traces above) as the independent reference: R'R = M in the layout's column order, Q'A = [R; 0],
// Q orthogonal, and |diag R| equal to that of the one-stage factorisation of the same matrix.
TEST(Barrier, TwoStageQrOfTheGramFactorIsAQrFactorisation) {
  const int m = 12, N = 8;
  SdpProblem p = random_problem(m, N, false, 0.9, 21);
  SdpBlock small;
  small.name = "small";
  small.size = 3;
  std::vector<Eigen::Triplet<double>> t;
  std::mt19937 rng(22);
  std::normal_distribution<double> nd;
  const std::array<int, 3> vars{3, 7, 9};
  for (int c = 0; c < 3; ++c) {
    t.emplace_back(int(SdpBlock::packed_index(c, c)), m, -1.0);
    for (int r = 0; r <= c; ++r)
      for (const int v : vars) t.emplace_back(int(SdpBlock::packed_index(r, c)), v, nd(rng));
  }
  small.data.resize(6, m + 1);
  small.data.setFromTriplets(t.begin(), t.end());
  p.blocks.push_back(small);
  LogDetBarrier bar(p, {});
  const LogDetBarrier::GramLayout layout = bar.gram_layout();
  ASSERT_EQ(layout.split_row, N * (N + 1) / 2);
  ASSERT_EQ(layout.split_col, m - 3);
  for (const int v : vars) EXPECT_GE(layout.column[size_t(v)], layout.split_col);
  std::vector<Eigen::MatrixXd> G;
  for (const int n : {N, 3}) {
    Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
    G.push_back(
        Eigen::LLT<Eigen::MatrixXd>(B * B.transpose() + Eigen::MatrixXd::Identity(n, n)).matrixL());
  }
  Eigen::MatrixXd M;
  bar.scaled_gram(G, &M);
  Householder two, one;
  bar.scaled_gram_factor(G, layout, &two.qr);
  const Eigen::MatrixXd A = two.qr;
  one.qr = A;
  two.split_row = layout.split_row;
  two.split_col = layout.split_col;
  ASSERT_TRUE(two.factor());
  ASSERT_TRUE(one.factor());
  const Eigen::MatrixXd R = two.R().triangularView<Eigen::Upper>();
  const Eigen::MatrixXd RtR = R.transpose() * R;
  const double scale = M.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < m; ++k)
      EXPECT_NEAR(RtR(layout.column[size_t(i)], layout.column[size_t(k)]), M(i, k), 1e-12 * scale);
  for (int k = 0; k < m; ++k) {
    const Eigen::VectorXd qa = two.apply_qt(A.col(k));
    EXPECT_TRUE(MatricesNear(qa.head(m), R.col(k), 1e-12 * A.norm()));
    EXPECT_LT(qa.tail(A.rows() - m).norm(), 1e-12 * A.norm());
  }
  const Eigen::VectorXd v = Eigen::VectorXd::Random(A.rows());
  EXPECT_NEAR(two.apply_qt(v).norm(), v.norm(), 1e-13 * v.norm());
  EXPECT_TRUE(MatricesNear(two.apply_q(two.apply_qt(v)), v, 1e-13 * v.norm()));
  EXPECT_TRUE(MatricesNear(Eigen::VectorXd(two.R().diagonal().cwiseAbs()),
                           Eigen::VectorXd(one.R().diagonal().cwiseAbs()), 1e-12 * A.norm()));
  // A first stage with fewer rows than columns cannot carry R: refused, not factored wrongly.
  Householder short_first;
  short_first.qr = A;
  short_first.split_row = m - 1;
  short_first.split_col = m - 3;
  EXPECT_FALSE(short_first.factor());
}

// The rounding floor of dual_gap is entrywise, so a diagonal congruence F -> D F D of the block
// (which maps the central path's dual Y to D^-1 Y D^-1) leaves it unchanged. The Frobenius-norm
// floor used before stop 19, ||Y||_F (||F_0||_F + sum |x_i| ||F_i||_F), changes by the spread of D.
TEST(Barrier, DualGapFloorIsInvariantUnderDiagonalCongruence) {
  const SdpProblem p = random_problem(6, 5, false, 0.6, 11);
  SdpProblem q = p;
  Eigen::VectorXd d(5);
  d << 1e-3, 1.0, 1e2, 1e4, 0.5;
  const int m = p.num_variables();
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < q.blocks[0].data.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(q.blocks[0].data, k); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      t.emplace_back(int(it.row()), int(it.col()), d[r] * it.value() * d[c]);
    }
  q.blocks[0].data.setFromTriplets(t.begin(), t.end());
  q.c = Eigen::VectorXd::LinSpaced(m, 1.0, 2.0);
  const Eigen::VectorXd x = 0.05 * Eigen::VectorXd::Ones(m), dx = 0.01 * Eigen::VectorXd::Ones(m);
  double floors[2], gaps[2];
  std::vector<Eigen::MatrixXd> duals[2];
  BarrierOptions with_ball;
  with_ball.radius = 50.0;  // exercises the floor's R ||w|| term
  for (int k = 0; k < 2; ++k) {
    LogDetBarrier bar(k == 0 ? p : q, with_ball);
    Eigen::VectorXd g;
    ASSERT_TRUE(bar.derivatives(x, &g, nullptr));
    double residual = 0;
    bar.dual_gap(q.c, dx, 10.0, &gaps[k], &residual, &floors[k], &duals[k]);
    // The floor is the documented sum (barrier.hpp, dual_gap), term by term.
    Eigen::VectorXd w = Eigen::VectorXd::Zero(m);
    const double pairs = bar.absolute_pairings(0, duals[k][0], &w) +
                         bar.inverse_rounding(0, duals[k][0]) + 2.0 * x.cwiseAbs().dot(w);
    const double theta = bar.theta(), eps = std::numeric_limits<double>::epsilon();
    EXPECT_NEAR(floors[k], eps * (theta * pairs + std::sqrt(theta) * 50.0 * w.norm()),
                1e-12 * floors[k]);
  }
  const Eigen::MatrixXd Dinv = d.cwiseInverse().asDiagonal();
  EXPECT_TRUE(MatricesNear(duals[1][0], Dinv * duals[0][0] * Dinv, 1e-9 * duals[1][0].norm()));
  EXPECT_NEAR(gaps[1], gaps[0], 1e-9 * std::abs(gaps[0]));
  EXPECT_GT(floors[0], 0.0);
  EXPECT_NEAR(floors[1], floors[0], 1e-9 * floors[0]);
}

// min tr(C X) / 3 over X = X' with X / 3 >= B, C = G G' >= 0 of rank N - 2: the optimum is
// tr(C B) (X = 3 B + any X0 >= 0 with C X0 = 0: zero-cost recession directions, no dual interior,
// as in Theorem 1), closed form. X's entries are y = T x for a random invertible T. Inside a ball
// of radius 1e12 the ball's own bound pays R ||r||: on this instance it is 3.7e-2 below the optimum
// at iteration 14 and meets the 1e-8 target only at iteration 15, once a projected dual point is
// PSD; the dual points taken without the ball's dual (bounding the problem over 10 ||x||,
// primal_dual.hpp, EndgameResult::certificates) meet it at iteration 13. No bound may exceed the
// optimum.
TEST(Endgame, FarBallDoesNotLimitTheCertificate) {
  const int N = 5, m = N * (N + 1) / 2;
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd B(N, N), G(N, N - 2);
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N - 2; ++c) G(r, c) = nd(rng);
  for (int r = 0; r < N; ++r)
    for (int c = 0; c <= r; ++c) B(r, c) = B(c, r) = nd(rng);
  const Eigen::MatrixXd C = G * G.transpose();
  const double optimum = (C * B).trace();
  SdpProblem p;
  p.c.resize(m);
  SdpBlock b;
  b.name = "B - X / 3";
  b.size = N;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(m, m);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) T(r, c) += 0.3 * nd(rng) / std::sqrt(double(m));
  Eigen::VectorXd cy(m), y0(m);
  for (int c = 0; c < N; ++c)
    for (int r = 0; r <= c; ++r) {
      const int i = int(SdpBlock::packed_index(r, c));
      for (int k = 0; k < m; ++k) t.emplace_back(i, k, -T(i, k) / 3.0);
      t.emplace_back(i, m, B(r, c));
      cy[i] = (r == c ? C(r, c) : 2.0 * C(r, c)) / 3.0;
      y0[i] = 3.0 * (B(r, c) + (r == c ? 1.0 : 0.0));
    }
  p.c = T.transpose() * cy;
  const Eigen::VectorXd x0 = T.lu().solve(y0);
  b.data.resize(m, m + 1);
  b.data.setFromTriplets(t.begin(), t.end());
  p.blocks.push_back(b);
  const LogDetBarrier op(p, BarrierOptions{});
  EndgameOptions o;
  o.gap_target = [](double) { return 1e-8; };
  o.max_iterations = 14;
  o.min_radius = 10.0;
  o.ball_radius = 1e12;
  o.ball_dual = Eigen::VectorXd::Zero(m + 1);
  o.ball_dual[0] = 1e-16;
  const std::vector<Eigen::MatrixXd> Y0{Eigen::MatrixXd::Identity(N, N)};
  const EndgameResult eg = primal_dual_endgame(op, p.c, x0, Y0, o);
  const double slack = 1e-12 * std::max(1.0, std::abs(optimum));
  ASSERT_TRUE(eg.certified) << eg.detail;
  EXPECT_TRUE(eg.converged) << eg.detail << ", gap " << eg.objective - eg.bound;
  EXPECT_LE(eg.bound, optimum + slack);
  EXPECT_NEAR(eg.objective, optimum, 1e-8 * std::max(1.0, std::abs(optimum)));  // the gap target
  ASSERT_FALSE(eg.certificates.empty());
  for (const DualCertificate& cert : eg.certificates)
    EXPECT_LE(cert.bound(10.0 * eg.x.norm()), optimum + slack);
}

// GCC's 128-bit integer, for exact reference sums (__extension__: not ISO C++).
__extension__ typedef __int128 Int128;

// accurate_dual against exact integer arithmetic. Every coefficient and dual entry is a small
// integer times 2^0, 2^30 or 2^60 (and 2^0 or 2^20), so each product is exact in double and every
// sum is exact in __int128: the reference owes nothing to the code under test. The large terms
// cancel, which plain double summation (add_adjoint) gets wrong by up to 2^60 eps |terms|.
TEST(Barrier, AccurateDualIsExactWhereTermsCancel) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> small(-7, 7), pick(0, 2);
  const int m = 6, N = 5;
  const std::array<double, 3> fscale{1.0, std::ldexp(1.0, 30), std::ldexp(1.0, 60)};
  SdpProblem p;
  p.c = Eigen::VectorXd::Zero(m);
  std::vector<Eigen::Triplet<double>> t;
  // Exact integer copies of the data: F[i](r, c) for r <= c, i = m is F0.
  std::vector<Eigen::Matrix<Int128, Eigen::Dynamic, Eigen::Dynamic>> F(
      static_cast<size_t>(m + 1),
      Eigen::Matrix<Int128, Eigen::Dynamic, Eigen::Dynamic>::Zero(N, N));
  for (int i = 0; i <= m; ++i)
    for (int c = 0; c < N; ++c)
      for (int r = 0; r <= c; ++r) {
        const int a = small(rng);
        if (a == 0) continue;
        const int k = pick(rng);
        const double v = a * fscale[size_t(k)];
        t.emplace_back(int(SdpBlock::packed_index(r, c)), i, v);
        F[size_t(i)](r, c) = Int128(a) * (Int128(1) << (30 * k));
      }
  SdpBlock b;
  b.name = "b";
  b.size = N;
  b.data.resize(Eigen::Index(N) * (N + 1) / 2, m + 1);
  b.data.setFromTriplets(t.begin(), t.end());
  p.blocks.push_back(b);
  Eigen::MatrixXd Y(N, N);
  Eigen::Matrix<Int128, Eigen::Dynamic, Eigen::Dynamic> Ye(N, N);
  for (int c = 0; c < N; ++c)
    for (int r = 0; r <= c; ++r) {
      Ye(r, c) = Int128(small(rng)) * (Int128(1) << (20 * (r == c ? 1 : 0)));
      Y(r, c) = Y(c, r) = double(Ye(r, c));
    }
  const auto pairing = [&](int i) {
    Int128 sum = 0;
    for (int c = 0; c < N; ++c)
      for (int r = 0; r <= c; ++r) sum += (r == c ? 1 : 2) * F[size_t(i)](r, c) * Ye(r, c);
    return sum;
  };
  // c_i = -<F_i, Y> rounded to double: r_i = c_i + <F_i, Y> - shift_i is then the rounding
  // difference, up to 2^-53 of the terms (2^80).
  std::vector<Int128> c_exact(static_cast<size_t>(m)), shift_exact(static_cast<size_t>(m));
  Eigen::VectorXd shift(m);
  for (int i = 0; i < m; ++i) {
    p.c[i] = -double(pairing(i));
    c_exact[size_t(i)] = Int128(p.c[i]);  // an integer-valued double converts exactly
    shift_exact[size_t(i)] = small(rng);
    shift[i] = double(shift_exact[size_t(i)]);
  }
  LogDetBarrier bar(p, BarrierOptions{});
  const LogDetBarrier::AccurateDual d = bar.accurate_dual(p.c, shift, {Y});
  Eigen::VectorXd plain = p.c - shift;
  bar.add_adjoint(0, Y, &plain);
  const double eps = std::numeric_limits<double>::epsilon();
  double err2 = 0.0, worst_plain = 0.0;
  for (int i = 0; i < m; ++i) {
    const double exact = double(c_exact[size_t(i)] - shift_exact[size_t(i)] + pairing(i));
    // Within one rounding of the exact value (2 eps: the exact sum is first rounded to double).
    EXPECT_LE(std::abs(d.r[i] - exact), 2.0 * eps * std::abs(exact)) << "r_" << i;
    err2 += (d.r[i] - exact) * (d.r[i] - exact);
    worst_plain =
        std::max(worst_plain, std::abs(plain[i] - exact) / std::max(1.0, std::abs(exact)));
  }
  EXPECT_LE(std::sqrt(err2), d.r_error);  // the reported bound holds
  EXPECT_GT(worst_plain, 1e-3);           // the data really defeat plain summation
  const double t_exact = double(pairing(m));
  EXPECT_LE(std::abs(d.f0_pairing - t_exact), 2.0 * eps * std::abs(t_exact));
  EXPECT_LE(std::abs(d.f0_pairing - t_exact), d.f0_error);
}

TEST(Barrier, OutsideTheDomainIsReportedNotThrown) {
  const SdpProblem p = random_problem(3, 4, false, 0.5, 6);
  LogDetBarrier bar(p, {});
  double f = 0;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 1e6);
  // F is affine, so F(x) + F(-x) = 2 F0: at most one of x, -x can be far inside, and each is
  // reported inside exactly when the dense eigenvalue test and the ball say so.
  int inside = 0;
  for (const Eigen::VectorXd& y : {Eigen::VectorXd(x), Eigen::VectorXd(-x)}) {
    const bool expected =
        p.blocks[0].value(y).selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff() < 0.0 &&
        y.norm() < bar.radius();
    EXPECT_EQ(bar.value(y, &f), expected);
    inside += expected;
  }
  EXPECT_LE(inside, 1);
  x(0) = std::nan("");
  EXPECT_FALSE(bar.value(x, &f));
}

}  // namespace
}  // namespace filtersynth::synthesis::internal
