// Certificates against closed forms and the SLICOT AB13DD documentation example.

#include "filtersynth/analysis/lti_analysis.hpp"
#include "filtersynth/testing/ab13dd_example.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace filtersynth::synthesis;

// SLICOT AB13DD example (three lightly damped modes; the documentation reports the peak gain
// 5.000000001e+05 at 1.414213562 rad/s). Closed form for the dominant mode x5' = x6 + u,
// x6' = -2 x5 - c x6: G(jw) = (jw + c)/(2 - w^2 + j c w), at w = sqrt(2): |G| = sqrt(2 + c^2)/(c
// sqrt 2).
TEST(HinfNorm, SlicotAb13ddExample) {
  const filtersynth::testing::Ab13ddExample ex;
  const Matrix &A = ex.A, &B = ex.B, &C = ex.C;
  const HinfNorm h = hinf_norm(A, B, C, Matrix::Zero(1, 1), 1e-12);
  ASSERT_TRUE(h.stable);
  EXPECT_NEAR(h.value, 5.000000001e5, 5.000000001e5 * 1e-9);
  EXPECT_NEAR(h.peak_frequency, 1.414213562, 1e-6);
  EXPECT_LE(h.lower, h.upper);
}

// First-order lag k / (s + a): norm k / a at w = 0.
TEST(HinfNorm, FirstOrderClosedForm) {
  const HinfNorm h = hinf_norm(Matrix{{-2.0}}, Matrix{{3.0}}, Matrix{{1.0}}, Matrix{{0.0}});
  EXPECT_NEAR(h.value, 1.5, 1e-9);
  EXPECT_NEAR(h.peak_frequency, 0.0, 1e-6);
}

// Second-order w0^2 / (s^2 + 2 z w0 s + w0^2), z < 1/sqrt 2: peak 1 / (2 z sqrt(1 - z^2)) at
// w0 sqrt(1 - 2 z^2).
TEST(HinfNorm, SecondOrderResonancePeak) {
  const double z = 0.1, w0 = 3.0;
  const Matrix A{{0, 1}, {-w0 * w0, -2 * z * w0}}, B{{0}, {w0 * w0}}, C{{1, 0}};
  const HinfNorm h = hinf_norm(A, B, C, Matrix{{0.0}});
  EXPECT_NEAR(h.value, 1.0 / (2 * z * std::sqrt(1 - z * z)), 1e-8);
  EXPECT_NEAR(h.peak_frequency, w0 * std::sqrt(1 - 2 * z * z), 1e-4);
}

// With feedthrough: G = 1/(s+1) + 1 has |G(j0)| = 2 and decreases with w (closed form max 2).
TEST(HinfNorm, FeedthroughClosedForm) {
  const HinfNorm h = hinf_norm(Matrix{{-1.0}}, Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{1.0}});
  EXPECT_NEAR(h.value, 2.0, 1e-9);
}

TEST(HinfNorm, UnstableAndBadInput) {
  EXPECT_FALSE(hinf_norm(Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{0.0}}).stable);
  EXPECT_THROW(hinf_norm(Matrix{{-1.0}}, Matrix{{1.0, 2.0}}, Matrix{{1.0}}, Matrix{{0.0}}),
               std::invalid_argument);
  EXPECT_THROW(hinf_norm(Matrix{{std::nan("")}}, Matrix{{1.0}}, Matrix{{1.0}}, Matrix{{0.0}}),
               std::invalid_argument);
}

// J2 for x' = -a x, z = c x from x0: c^2 x0^2 / (2a).
TEST(GuaranteedCost, ScalarClosedForm) {
  EXPECT_NEAR(guaranteed_cost(Matrix{{-0.5}}, Matrix{{2.0}}, Vector::Constant(1, 3.0)),
              4.0 * 9.0 / 1.0, 1e-9);
  EXPECT_TRUE(std::isinf(guaranteed_cost(Matrix{{0.1}}, Matrix{{1.0}}, Vector::Constant(1, 1.0))));
}

// Dissipativity of G = 1/(s+1) with Q = -1, S = 0, R - gamma = g: Pi(w) = g - 1/(1+w^2), so it
// passes iff g > 1 (the H-infinity norm squared).
TEST(Dissipativity, FirstOrderHinfSupply) {
  const Matrix A{{-1.0}}, B{{1.0}}, C{{1.0}}, Q{{-1.0}}, S{{0.0}};
  EXPECT_TRUE(check_dissipativity(A, B, C, Q, S, Matrix{{1.01}}).passed);
  const auto bad = check_dissipativity(A, B, C, Q, S, Matrix{{0.99}});
  EXPECT_FALSE(bad.passed);
  EXPECT_NEAR(bad.min_eigenvalue, -0.01, 1e-6);  // attained at w = 0
}

// |sin x1 - sin x2| <= |x1 - x2|: ratio at most 1, and close to 1 near 0.
TEST(Lipschitz, SineIsOneLipschitz) {
  auto f = [](const Vector& x) { return Vector::Constant(1, std::sin(x[0])); };
  const double r = lipschitz_ratio(f, Matrix{{1.0}}, Vector::Constant(1, -0.1),
                                   Vector::Constant(1, 0.1), 2000, 7);
  EXPECT_LE(r, 1.0);
  EXPECT_GT(r, 0.99);
  EXPECT_GT(lipschitz_ratio(f, Matrix{{0.5}}, Vector::Constant(1, -0.1), Vector::Constant(1, 0.1),
                            2000, 7),
            1.0);
}
