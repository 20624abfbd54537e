// Every certificate by two codes: SLICOT (analysis/slicot.hpp: AB13DD, SB03MD, SB02OD) and the
// project's own routines (lti_analysis.hpp: Bruinsma-Steinbuch bisection, Kronecker Lyapunov
// solves). Each code is checked against closed forms and the SLICOT documentation examples
// (golden values: the AB13DD and SB02OD example programs' published results), and the two are
// checked against each other on random stable systems, so a test fails if either one is wrong.

#include "filtersynth/analysis/slicot.hpp"
#include "filtersynth/analysis/lti_analysis.hpp"
#include "filtersynth/testing/ab13dd_example.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <random>

using namespace filtersynth::synthesis;

namespace {

// Cross-check tolerances (relative), documented in docs/theorem1.md, "Certificates". Both H-inf
// codes stop at a relative bracket of about 1e-10 (own: 1 + 2 tol, AB13DD: 1 + tol).
constexpr double kHinfAgreement = 1e-8;
constexpr double kGramianAgreement = 1e-9;

struct System {
  Matrix A, B, C, D;
};

// A random stable system: A = T diag-like(spectrum) T^-1 with real and complex poles in
// [-10, -0.05] (real parts), random well-conditioned T, B, C, D.
System random_system(std::mt19937_64& rng, int n, int m, int p, bool feedthrough) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), re(0.05, 10.0), im(0.0, 20.0);
  Matrix J = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    J(i, i) = -re(rng);
    if (i + 1 < n && u(rng) > 0) {  // a complex pair sigma +- j omega
      const double w = im(rng);
      J(i + 1, i + 1) = J(i, i), J(i, i + 1) = w, J(i + 1, i) = -w;
      ++i;
    }
  }
  Matrix T = Matrix::Identity(n, n) + 0.5 * Matrix::NullaryExpr(n, n, [&] { return u(rng); });
  System s;
  s.A = T * J * T.inverse();
  s.B = Matrix::NullaryExpr(n, m, [&] { return u(rng); });
  s.C = Matrix::NullaryExpr(p, n, [&] { return u(rng); });
  s.D = feedthrough ? Matrix(Matrix::NullaryExpr(p, m, [&] { return 0.3 * u(rng); }))
                    : Matrix(Matrix::Zero(p, m));
  return s;
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

}  // namespace

// SLICOT's AB13DD example program (three lightly damped modes): the published result is the peak
// gain 5.000000001e+05 at 1.414213562 rad/s. Closed form for the dominant mode x5' = x6 + u,
// x6' = -2 x5 - c x6: |G(j sqrt 2)| = sqrt(2 + c^2) / (c sqrt 2).
TEST(SlicotHinf, Ab13ddDocumentationExampleBothCodes) {
  const filtersynth::testing::Ab13ddExample ex;
  const Matrix &A = ex.A, &B = ex.B, &C = ex.C;
  const double c = 0.000002, closed = std::sqrt(2 + c * c) / (c * std::sqrt(2.0));
  const HinfNorm s = slicot::hinf_norm(A, B, C, Matrix::Zero(1, 1), 1e-9);
  const HinfNorm o = hinf_norm(A, B, C, Matrix::Zero(1, 1), 1e-12);
  ASSERT_TRUE(s.stable);
  EXPECT_NEAR(s.value, 5.000000001e5, 5e5 * 1e-9);
  EXPECT_NEAR(s.peak_frequency, 1.414213562, 1e-8);
  EXPECT_LE(s.lower, s.upper);
  // The dominant mode alone bounds the norm from below; the other modes add ~1e-6 relative.
  EXPECT_NEAR(s.value, closed, 1e-5 * closed);
  EXPECT_NEAR(o.value, s.value, kHinfAgreement * s.value);
}

// Closed forms, each code on its own: k/(s+a) (peak k/a at 0), the resonance
// w0^2/(s^2 + 2 z w0 s + w0^2) (peak 1/(2 z sqrt(1 - z^2)) at w0 sqrt(1 - 2 z^2)) and the
// feedthrough 1/(s+1) + 1 (peak 2 at 0).
TEST(SlicotHinf, ClosedFormsBothCodes) {
  const double z = 0.1, w0 = 3.0;
  struct Case {
    System s;
    double norm, peak;
  };
  const Case cases[] = {{{Matrix{{-2.0}}, Matrix{{3.0}}, Matrix{{1.0}}, Matrix{{0.0}}}, 1.5, 0.0},
                        {{Matrix{{0, 1}, {-w0 * w0, -2 * z * w0}}, Matrix{{0}, {w0 * w0}},
                          Matrix{{1, 0}}, Matrix{{0.0}}},
                         1.0 / (2 * z * std::sqrt(1 - z * z)),
                         w0 * std::sqrt(1 - 2 * z * z)},
                        {{Matrix{{-1.0}}, Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{1.0}}}, 2.0, 0.0}};
  for (const Case& k : cases) {
    for (const HinfNorm& h :
         {slicot::hinf_norm(k.s.A, k.s.B, k.s.C, k.s.D), hinf_norm(k.s.A, k.s.B, k.s.C, k.s.D)}) {
      EXPECT_NEAR(h.value, k.norm, 1e-9 * k.norm);
      EXPECT_NEAR(h.peak_frequency, k.peak, 1e-4);
    }
  }
}

TEST(SlicotHinf, UnstableAndBadInputLikeTheOwnCode) {
  EXPECT_FALSE(
      slicot::hinf_norm(Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{0.0}}).stable);
  EXPECT_TRUE(std::isinf(
      slicot::hinf_norm(Matrix{{0.0}}, Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{0.0}}).value));
  EXPECT_THROW(slicot::hinf_norm(Matrix{{-1.0}}, Matrix{{1.0, 2.0}}, Matrix{{1.0}}, Matrix{{0.0}}),
               std::invalid_argument);
  EXPECT_THROW(
      slicot::hinf_norm(Matrix{{std::nan("")}}, Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{0.0}}),
      std::invalid_argument);
  EXPECT_EQ(slicot::hinf_norm(Matrix{{-1.0}}, Matrix(1, 0), Matrix{{1.0}}, Matrix(1, 0)).value,
            0.0);
  // No state: the norm of D (singular values 3 and 1), in both codes.
  const Matrix D{{3, 0}, {0, 1}};
  EXPECT_NEAR(slicot::hinf_norm(Matrix(0, 0), Matrix(0, 2), Matrix(2, 0), D).value, 3.0, 1e-12);
  EXPECT_NEAR(hinf_norm(Matrix(0, 0), Matrix(0, 2), Matrix(2, 0), D).value, 3.0, 1e-12);
}

// The two H-infinity codes on 200 random stable MIMO systems (n 1..12, m, p 1..3, half with
// feedthrough): relative disagreement at most kHinfAgreement.
TEST(SlicotHinf, AgreesWithBruinsmaSteinbuchOnRandomSystems) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<int> dn(1, 12), dm(1, 3);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const System s = random_system(rng, dn(rng), dm(rng), dm(rng), k % 2 == 1);
    const double a = slicot::hinf_norm(s.A, s.B, s.C, s.D).value;
    const double b = hinf_norm(s.A, s.B, s.C, s.D).value;
    worst = std::max(worst, rel(a, b));
    EXPECT_NEAR(a, b, kHinfAgreement * b) << "system " << k;
  }
  std::printf("H-infinity, SLICOT AB13DD vs own: worst relative difference %.2e\n", worst);
}

// Lyapunov solves against a closed form: for A = T diag(d) T^-1 (real d < 0) the solution of
// A'W + WA + C'C = 0 is W = T^-T V T^-1 with V_ij = (T'C'CT)_ij / -(d_i + d_j).
TEST(SlicotLyapunov, DiagonalisableClosedFormBothCodes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), dd(0.1, 5.0);
  const int n = 6;
  Vector d(n);
  for (int i = 0; i < n; ++i) d[i] = -dd(rng);
  const Matrix T = Matrix::Identity(n, n) + 0.4 * Matrix::NullaryExpr(n, n, [&] { return u(rng); });
  const Matrix Ti = T.inverse(), A = T * d.asDiagonal() * Ti;
  const Matrix C = Matrix::NullaryExpr(2, n, [&] { return u(rng); });
  const Matrix M = T.transpose() * C.transpose() * C * T;
  Matrix V(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) V(i, j) = -M(i, j) / (d[i] + d[j]);
  const Matrix W = Ti.transpose() * V * Ti;
  const Matrix Xs = slicot::lyapunov(A, C.transpose() * C);
  EXPECT_LT((Xs - W).norm(), 1e-11 * W.norm());
  const Vector x0 = Vector::NullaryExpr(n, [&] { return u(rng); });
  const double j2 = x0.dot(W * x0);
  EXPECT_NEAR(slicot::guaranteed_cost(A, C, x0), j2, 1e-11 * std::abs(j2));
  EXPECT_NEAR(guaranteed_cost(A, C, x0), j2, 1e-11 * std::abs(j2));
  // Scalar: x' = -a x, z = c x from x0: c^2 x0^2 / (2a).
  EXPECT_NEAR(slicot::guaranteed_cost(Matrix{{-0.5}}, Matrix{{2.0}}, Vector::Constant(1, 3.0)),
              36.0, 1e-12);
  EXPECT_TRUE(
      std::isinf(slicot::guaranteed_cost(Matrix{{0.1}}, Matrix{{1.0}}, Vector::Constant(1, 1.0))));
}

// H2 closed forms, both codes: c b / (s + a) has (b c)^2 / (2a); the resonance
// w0^2 / (s^2 + 2 z w0 s + w0^2) has w0 / (4 z).
TEST(SlicotLyapunov, H2ClosedFormsBothCodes) {
  const double a = 3.0, b = 2.0, c = 0.5, z = 0.2, w0 = 4.0;
  const Matrix A2{{0, 1}, {-w0 * w0, -2 * z * w0}}, B2{{0}, {w0 * w0}}, C2{{1, 0}};
  for (auto h2 : {&slicot::h2_norm_squared, &h2_norm_squared}) {
    EXPECT_NEAR(h2(Matrix{{-a}}, Matrix{{b}}, Matrix{{c}}), b * b * c * c / (2 * a), 1e-14);
    EXPECT_NEAR(h2(A2, B2, C2), w0 / (4 * z), 1e-12 * w0 / (4 * z));
    EXPECT_TRUE(std::isinf(h2(Matrix{{0.1}}, Matrix{{1.0}}, Matrix{{1.0}})));
  }
  EXPECT_THROW(slicot::h2_norm_squared(A2, B2, Matrix{{1.0}}), std::invalid_argument);
}

// The two Lyapunov codes (SLICOT SB03MD Bartels-Stewart vs the Kronecker solve) on random stable
// systems, through both certificates: J2 (observability Gramian) and H2 (controllability
// Gramian in SLICOT, observability Gramians row by row in the own code).
TEST(SlicotLyapunov, AgreesWithKroneckerOnRandomSystems) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> dn(1, 12), dm(1, 3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_j2 = 0.0, worst_h2 = 0.0;
  for (int k = 0; k < 200; ++k) {
    const int n = dn(rng);
    const System s = random_system(rng, n, dm(rng), dm(rng), false);
    const Vector x0 = Vector::NullaryExpr(n, [&] { return u(rng); });
    const double j2s = slicot::guaranteed_cost(s.A, s.C, x0), j2o = guaranteed_cost(s.A, s.C, x0);
    const double h2s = slicot::h2_norm_squared(s.A, s.B, s.C), h2o = h2_norm_squared(s.A, s.B, s.C);
    worst_j2 = std::max(worst_j2, rel(j2s, j2o)), worst_h2 = std::max(worst_h2, rel(h2s, h2o));
    EXPECT_NEAR(j2s, j2o, kGramianAgreement * j2o) << "system " << k;
    EXPECT_NEAR(h2s, h2o, kGramianAgreement * h2o) << "system " << k;
  }
  std::printf("J2, SLICOT SB03MD vs own: worst relative difference %.2e\n", worst_j2);
  std::printf("H2, SLICOT SB03MD vs own: worst relative difference %.2e\n", worst_h2);
}

// A diagonal change of state coordinates x = S x~ leaves every certificate unchanged but makes a
// stiff system badly scaled, as the solver's units do to the INS error system (poles from -792 to
// -1/3600 1/s). Stiff here: poles -10^-3.5 ... -10^2.9. SLICOT must keep the values of the unscaled
// system to kScaledAgreement (above the conditioning of the stiff system itself, measured 1.5e-8)
// with S from 1e-4 to 1e4; without balancing, AB13DD (EQUIL = 'N') changed by 3e-7 here, and it
// and SB03MD were 6e-6 and 4e-8 off a long-double solve on the INS design. The own code keeps them
// with S from 1e-2 to 1e2; at 1e-4 its unbalanced eigenvalue test can call A unstable (+inf).
TEST(SlicotScaling, DiagonalSimilarityKeepsTheCertificatesOfAStiffSystem) {
  constexpr double kScaledAgreement = 1e-7;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 6;
  for (const double decades : {2.0, 4.0}) {
    double worst_slicot = 0.0, worst_own = 0.0;
    for (int k = 0; k < 50; ++k) {
      System s = random_system(rng, n, 2, 2, false);
      Vector p(n), d(n);
      for (int i = 0; i < n; ++i)
        p[i] = -std::pow(10.0, -3.5 + 6.4 * i / (n - 1)),
        d[i] = std::pow(10.0, decades * (-1.0 + 2.0 * i / (n - 1)));
      const Matrix T =
          Matrix::Identity(n, n) + 0.5 * Matrix::NullaryExpr(n, n, [&] { return u(rng); });
      s.A = T * p.asDiagonal() * T.inverse();
      const Vector x0 = Vector::NullaryExpr(n, [&] { return u(rng); });
      const Matrix A = d.cwiseInverse().asDiagonal() * s.A * d.asDiagonal();
      const Matrix B = d.cwiseInverse().asDiagonal() * s.B, C = s.C * d.asDiagonal();
      const Vector x = d.cwiseInverse().asDiagonal() * x0;
      const double h = slicot::hinf_norm(s.A, s.B, s.C, s.D).value;
      const double j2 = slicot::guaranteed_cost(s.A, s.C, x0);
      const double h2 = slicot::h2_norm_squared(s.A, s.B, s.C);
      const double es = std::max({rel(slicot::hinf_norm(A, B, C, s.D).value, h),
                                  rel(slicot::guaranteed_cost(A, C, x), j2),
                                  rel(slicot::h2_norm_squared(A, B, C), h2)});
      worst_slicot = std::max(worst_slicot, es);
      EXPECT_LT(es, kScaledAgreement) << "SLICOT, system " << k << ", S over " << 2 * decades;
      if (decades > 2.0) continue;
      const double eo =
          std::max({rel(hinf_norm(A, B, C, s.D).value, h), rel(guaranteed_cost(A, C, x), j2),
                    rel(h2_norm_squared(A, B, C), h2)});
      worst_own = std::max(worst_own, eo);
      EXPECT_LT(eo, kScaledAgreement) << "own code, system " << k;
    }
    std::printf("stiff, S over %g decades: worst relative change SLICOT %.2e, own %.2e\n",
                2 * decades, worst_slicot, worst_own);
  }
}

// SLICOT's SB02OD example program (double integrator, Q = I, R = 1): the published solution is
// X = [sqrt 3, 1; 1, sqrt 3], also the closed form of this LQR Riccati equation.
TEST(SlicotRiccati, Sb02odDocumentationExampleIsTheClosedForm) {
  const Matrix X =
      slicot::care(Matrix{{0, 1}, {0, 0}}, Matrix{{0}, {1}}, Matrix::Identity(2, 2), Matrix{{1.0}});
  const double r3 = std::sqrt(3.0);
  EXPECT_LT((X - Matrix{{r3, 1}, {1, r3}}).norm(), 1e-12);
}

// Scalar Kalman filters in closed form. Continuous (Kalman-Bucy, x' = a x + w, y = x + v):
// 2 a P - P^2 / r + q = 0, P = r (a + sqrt(a^2 + q / r)). Discrete (x+ = f x + w, y = x + v):
// P = f^2 P r / (P + r) + q, the positive root of P^2 + (r - f^2 r - q) P - q r = 0.
TEST(SlicotRiccati, ScalarKalmanClosedForms) {
  const double a = 1.0, q = 2.0, r = 0.5, f = 0.9;
  EXPECT_NEAR(slicot::care(Matrix{{a}}, Matrix{{1.0}}, Matrix{{q}}, Matrix{{r}})(0, 0),
              r * (a + std::sqrt(a * a + q / r)), 1e-12);
  const double bq = r - f * f * r - q, Pd = 0.5 * (-bq + std::sqrt(bq * bq + 4 * q * r));
  EXPECT_NEAR(slicot::dare(Matrix{{f}}, Matrix{{1.0}}, Matrix{{q}}, Matrix{{r}})(0, 0), Pd, 1e-12);
}

// The DARE against the project's own fixed-point (Riccati difference) iteration on random
// stabilisable and detectable systems.
TEST(SlicotRiccati, DareAgreesWithTheRiccatiIteration) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const int n = 2 + k % 5, m = 1 + k % 2;
    const Matrix A = 0.6 * Matrix::NullaryExpr(n, n, [&] { return u(rng); });
    const Matrix B = Matrix::NullaryExpr(n, m, [&] { return u(rng); });
    const Matrix G = Matrix::NullaryExpr(n, n, [&] { return u(rng); });
    const Matrix Q = G * G.transpose() + 0.1 * Matrix::Identity(n, n), R = Matrix::Identity(m, m);
    Matrix X = Q;
    for (int it = 0; it < 5000; ++it)
      X = A.transpose() * X * A -
          A.transpose() * X * B * (R + B.transpose() * X * B).inverse() * B.transpose() * X * A + Q;
    const Matrix Xs = slicot::dare(A, B, Q, R);
    EXPECT_LT((Xs - X).norm(), 1e-10 * X.norm()) << "system " << k;
  }
}

// Failures name the routine and INFO: x' = x with no input has no stabilising solution.
TEST(SlicotRiccati, FailureNamesRoutineAndInfo) {
  try {
    slicot::care(Matrix{{1.0}}, Matrix{{0.0}}, Matrix{{1.0}}, Matrix{{1.0}});
    FAIL() << "expected SlicotError";
  } catch (const slicot::SlicotError& e) {
    EXPECT_EQ(e.routine(), "SB02OD");
    EXPECT_GT(e.info(), 0);
    EXPECT_NE(std::string(e.what()).find("SLICOT SB02OD failed (INFO = "), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(slicot::dare(Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{1.0, 0.0}}, Matrix{{1.0}}),
               std::invalid_argument);
  EXPECT_THROW(slicot::lyapunov(Matrix{{1.0, 0.0}, {0.0, -1.0}}, Matrix::Identity(2, 2)),
               slicot::SlicotError)
      << "A and -A' share the eigenvalues +-1";
}
