// LMI regions, the H2 channel and the observability report (docs/regions_h2.md) against closed
// forms: the region-constrained and the H2-optimal (Kalman-Bucy) gains of a scalar plant, the H2
// norm of a first-order system, pole-in-region certificates that fail when they should, and the
// PBH report of the INS model.

#include "filtersynth/models/ins_error_model.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/theorem1/design.hpp"
#include "filtersynth/theorem1/h2.hpp"
#include "filtersynth/theorem1/observability.hpp"
#include "filtersynth/theorem1/regions.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <complex>

using namespace filtersynth;
using namespace filtersynth::synthesis;

namespace {

// x' = a x + w (intensity q), y = x + v (intensity r); d enters x and z_d = x for Theorem 1.
Plant scalar_plant(double a) {
  Plant p;
  p.A = Matrix::Constant(1, 1, a);
  p.C = Matrix::Ones(1, 1);
  // Theorem 1's builder needs the nonlinearity blocks: g = h = 0 through U1 = U2 = 0.
  p.G = Matrix::Zero(1, 1), p.B = p.Bf = Matrix(1, 0);
  p.H = Matrix::Zero(1, 1), p.D = p.Df = Matrix(1, 0);
  p.W = p.E = Matrix(0, 0);
  p.B1 = Matrix::Ones(1, 1);
  p.D1 = Matrix::Zero(1, 1);
  p.U1 = p.U2 = Matrix::Zero(1, 1);
  p.Cd = Matrix::Ones(1, 1);
  p.C2 = Matrix(0, 1);
  return p;
}

H2Channel scalar_channel(double q, double r) {
  H2Channel c;
  c.noise_input = Matrix::Ones(1, 1);
  c.noise_intensity = Matrix::Constant(1, 1, q);
  c.measurement_intensity = Matrix::Constant(1, 1, r);
  c.output = Matrix::Ones(1, 1);
  c.epsilon = 1e-3;
  return c;
}

// Steady-state error variance of the scalar filter with gain L: (q + L^2 r) / (2 (L - a)).
double scalar_variance(double a, double q, double r, double L) {
  return (q + L * L * r) / (2.0 * (L - a));
}

Design solve_scalar(double a, const H2Channel& h2, const std::vector<LmiRegion>& regions) {
  DesignOptions o;
  o.alpha = 1e-3, o.lambda1 = o.lambda2 = 1.0;
  o.h2 = h2;
  o.regions = regions;
  o.region_epsilon = 1e-3;
  o.objective = Objective::kH2;
  return synthesize(augment(scalar_plant(a)), o, IpoptLogDetSolver());
}

}  // namespace

TEST(Analysis, H2NormOfAFirstOrderSystemIsTheLyapunovClosedForm) {
  // G(s) = c b / (s + a): ||G||_2^2 = (b c)^2 / (2 a).
  const double a = 3.0, b = 2.0, c = 0.5;
  EXPECT_NEAR(h2_norm_squared(Matrix::Constant(1, 1, -a), Matrix::Constant(1, 1, b),
                              Matrix::Constant(1, 1, c)),
              b * b * c * c / (2 * a), 1e-14);
  // Two states: the controllability and observability forms agree.
  Matrix A{{-1.0, 2.0}, {0.0, -3.0}}, B{{1.0}, {1.0}}, C{{1.0, 0.5}};
  const double h = h2_norm_squared(A, B, C);
  const double viaWo = [&] {
    // tr(B' Wo B) with A' Wo + Wo A + C'C = 0, written as guaranteed_cost with x0 = B.
    return guaranteed_cost(A, C, Vector(B.col(0)));
  }();
  EXPECT_NEAR(h, viaWo, 1e-12 * viaWo);
  EXPECT_TRUE(
      std::isinf(h2_norm_squared(Matrix::Constant(1, 1, 0.1), B.topRows(1), C.leftCols(1))));
}

TEST(Regions, CharacteristicFunctionsMatchTheirSets) {
  const auto hp = half_plane_region(2.0), dk = disk_region(-5.0, 1.0), sc = sector_region(M_PI / 6),
             st = strip_region(1.0, 3.0);
  EXPECT_LT(region_value(hp, {-2.1, 7.0}), 0);
  EXPECT_GT(region_value(hp, {-1.9, 0.0}), 0);
  EXPECT_LT(region_value(dk, {-5.5, 0.8}), 0);
  EXPECT_GT(region_value(dk, {-5.0, 1.01}), 0);
  EXPECT_GT(region_value(dk, {-3.9, 0.0}), 0);
  // Sector of half-angle 30 deg: |Im z| < tan(30 deg) |Re z|.
  EXPECT_LT(region_value(sc, {-1.0, 0.57}), 0);
  EXPECT_GT(region_value(sc, {-1.0, 0.58}), 0);
  EXPECT_GT(region_value(sc, {0.1, 0.0}), 0);
  EXPECT_LT(region_value(st, {-2.0, 100.0}), 0);
  EXPECT_GT(region_value(st, {-0.9, 0.0}), 0);
  EXPECT_GT(region_value(st, {-3.1, 0.0}), 0);
  EXPECT_THROW(disk_region(-1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(strip_region(2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(parse_region("disk:1"), std::invalid_argument);
  EXPECT_THROW(parse_region("disc:1,2"), std::invalid_argument);
  EXPECT_EQ(parse_region("sector:30").kind, "sector");
}

TEST(Regions, PoleCheckFailsOutsideAndExemptsOnlyUnobservableModes) {
  Eigen::VectorXcd poles(3);
  poles << std::complex<double>(-4.5, 0.2), std::complex<double>(-4.5, -0.2),
      std::complex<double>(-1.0, 0.0);
  const std::vector<LmiRegion> r{disk_region(-5.0, 1.0)};
  const RegionCheck bad = check_regions(poles, r, {});
  EXPECT_FALSE(bad.passed);
  ASSERT_EQ(bad.outside.size(), 1u);
  EXPECT_GT(bad.worst_value, 0.0);
  const RegionCheck exempt = check_regions(poles, r, {std::complex<double>(-1.0, 0.0)});
  EXPECT_TRUE(exempt.passed);
  EXPECT_TRUE(exempt.outside.at(0).unobservable);
  EXPECT_LT(exempt.worst_value, 0.0);
}

// The builder's region LMI is the formula (RD) of docs/regions_h2.md at random points.
TEST(Regions, BuilderAgreesWithTheFormula) {
  Theorem1Matrices m;
  m.Abar = Matrix{{-1.0, 0.3}, {0.2, -0.5}}, m.Cbar = Matrix{{1.0, 0.0}};
  m.Gbar = Matrix(2, 0), m.H = Matrix(1, 0), m.Bbar1 = Matrix{{1.0}, {0.0}},
  m.Dbar1 = Matrix::Zero(1, 1);
  m.Gbar = Matrix::Zero(2, 1), m.H = Matrix::Zero(1, 1), m.U1 = m.U2 = Matrix::Zero(1, 2);
  m.Cd = Matrix{{1.0, 1.0}}, m.C2 = Matrix(0, 2);
  m.Q = -Matrix::Identity(1, 1), m.S = Matrix::Zero(1, 1), m.R0 = Matrix::Zero(1, 1),
  m.Rg = 2 * Matrix::Identity(1, 1);
  auto t = build_theorem1(m, 0.5, 1.0, 1.0);
  const std::vector<LmiRegion> regions{disk_region(-2.0, 1.5), sector_region(0.7),
                                       strip_region(0.1, 4.0)};
  const auto xs = add_region_lmis(*t, {m.Abar, m.Abar, m.Abar}, m.Cbar, regions, 0.3);
  const VariableLayout lay = t->program.layout();
  const Vector x = Vector::Random(lay.num_scalars);
  for (size_t k = 0; k < regions.size(); ++k) {
    int idx = -1;
    for (size_t i = 0; i < t->program.lmis().size(); ++i)
      if (t->program.lmis()[i].name == "region" + std::to_string(k + 1)) idx = int(i);
    ASSERT_GE(idx, 0);
    const Matrix built = t->program.evaluate_lmi(idx, x);
    const Matrix formula = evaluate_region_lmi(regions[k], m.Abar, m.Cbar, lay.value(xs[k], x),
                                               lay.value(t->P2, x), lay.value(t->R1, x), 0.3);
    EXPECT_LT((built - formula).norm(), 1e-12 * (1 + formula.norm())) << regions[k].describe();
  }
}

// min ||T_h||_2^2 without a region is the Kalman-Bucy filter: L = a + sqrt(a^2 + q/r), error
// variance r L (Riccati 2 a P - P^2 / r + q = 0).
TEST(H2, OptimalGainIsTheKalmanBucyGain) {
  const double a = 1.0, q = 1.0, r = 1.0, Lk = a + std::sqrt(a * a + q / r);
  const Design d = solve_scalar(a, scalar_channel(q, r), {});
  ASSERT_TRUE(d.is_usable()) << to_string(d.status) << ": " << d.message;
  EXPECT_NEAR(d.Lbar(0, 0), Lk, 1e-2 * Lk);
  EXPECT_NEAR(d.certificates.h2.squared, scalar_variance(a, q, r, d.Lbar(0, 0)), 1e-9);
  EXPECT_NEAR(d.certificates.h2.squared, r * Lk, 2e-3 * r * Lk);
  EXPECT_GE(d.h2_bound, d.certificates.h2.squared * (1 - 1e-9));
  EXPECT_LE(d.h2_bound, 1.01 * r * Lk) << "the dilation with eps = 1e-3 loses well under 1 %";
}

// With a region that excludes the Kalman pole -sqrt(a^2 + q/r) = -1.414, the optimum of the convex
// variance (q + L^2 r) / (2 (L - a)) lies on the region's boundary nearest to it.
TEST(H2, RegionConstrainedOptimaSitOnTheNearestBoundary) {
  const double a = 1.0, q = 1.0, r = 1.0;
  struct Case {
    LmiRegion region;
    double pole;
  };
  for (const Case& c : {Case{disk_region(-5.0, 1.0), -4.0}, Case{half_plane_region(3.0), -3.0},
                        Case{strip_region(0.5, 1.0), -1.0}}) {
    const Design d = solve_scalar(a, scalar_channel(q, r), {c.region});
    ASSERT_TRUE(d.is_usable()) << c.region.describe() << ": " << to_string(d.status) << ": "
                               << d.message;
    const double L = a - c.pole;
    EXPECT_NEAR(d.Lbar(0, 0), L, 1e-2 * L) << c.region.describe();
    EXPECT_TRUE(d.certificates.regions.passed);
    EXPECT_NEAR(d.certificates.h2.squared, scalar_variance(a, q, r, L),
                2e-2 * scalar_variance(a, q, r, L));
  }
}

// Lightly damped oscillator: the H2-optimal poles violate a 30-degree sector; the sector design
// puts every pole inside it, and its certificate is what fails for the unconstrained gain.
TEST(Regions, SectorBoundsTheDamping) {
  Plant p = scalar_plant(0.0);
  p.A = Matrix{{0.0, 1.0}, {-4.0, 0.0}}, p.C = Matrix{{1.0, 0.0}};
  p.G = Matrix::Zero(2, 1), p.B = p.Bf = Matrix(2, 0), p.B1 = Matrix{{0.0}, {1.0}};
  p.U1 = p.U2 = Matrix::Zero(1, 2);
  p.Cd = Matrix{{1.0, 0.0}}, p.C2 = Matrix(0, 2);
  H2Channel h;
  h.noise_input = Matrix{{0.0}, {1.0}}, h.noise_intensity = Matrix::Constant(1, 1, 0.01);
  h.measurement_intensity = Matrix::Constant(1, 1, 1.0), h.output = Matrix::Identity(2, 2),
  h.epsilon = 1e-2;
  DesignOptions o;
  o.alpha = 1e-2, o.lambda1 = o.lambda2 = 1.0, o.h2 = h, o.objective = Objective::kH2,
  o.region_epsilon = 1e-2;
  const AugmentedSystem s = augment(p);
  const Design free = synthesize(s, o, IpoptLogDetSolver());
  ASSERT_TRUE(free.is_usable()) << free.message;
  const LmiRegion sector = sector_region(M_PI / 6);
  const Eigen::VectorXcd free_poles =
      Eigen::EigenSolver<Matrix>(s.Abar - free.Lbar * s.Cbar).eigenvalues();
  EXPECT_FALSE(check_regions(free_poles, {sector}, {}).passed)
      << "the test needs lightly damped H2-optimal poles";
  o.regions = {sector};
  const Design d = synthesize(s, o, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_usable()) << d.message;
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Matrix>(s.Abar - d.Lbar * s.Cbar).eigenvalues();
  for (auto z : poles)
    EXPECT_LE(std::abs(z.imag()), std::tan(M_PI / 6) * -z.real() * (1 + 1e-9)) << z;
  EXPECT_GT(d.certificates.h2.squared, free.certificates.h2.squared) << "the sector costs variance";
  // certify() of the sector design's options with the free gain fails on the region.
  const Certificates c = certify(s, o, free.supply, free.Lbar, free.P1, free.P2, free.R1,
                                 free.gamma, free.lambda1, free.lambda2);
  EXPECT_FALSE(c.regions.passed);
  EXPECT_FALSE(c.passed);
}

// One Lyapunov matrix for the cost, the dissipativity and the noise (common) can only be worse.
TEST(H2, CommonLyapunovIsNoBetterThanSeparate) {
  const double a = 1.0, q = 1.0, r = 1.0;
  H2Channel h = scalar_channel(q, r);
  const Design sep = solve_scalar(a, h, {});
  h.common_lyapunov = true;
  const Design com = solve_scalar(a, h, {});
  ASSERT_TRUE(sep.is_usable() && com.is_usable()) << sep.message << " / " << com.message;
  EXPECT_LE(sep.h2_bound, com.h2_bound * (1 + 1e-6));
  EXPECT_GE(com.h2_bound, com.certificates.h2.squared * (1 - 1e-9));
}

// An H2 channel with neither a bound nor a weight in the objective is reported, not imposed
// (design.cpp, h2_constrains): its LMIs would add only the dilation's conservatism and a free tr Z.
// Plant x' = -x + d1, y = x + d2, z_d = x: the error transfer is [1, -L] / (s + 1 + L), so
// ||G||_inf^2 = (1 + L^2) / (1 + L)^2, least at L = 1 with 1/2 (closed form); Theorem 1 with
// alpha 1e-3 and U1 = U2 = 0 reaches it up to the dilation. The certificate's exact H2 norm is
// the closed-form variance (q + L^2 r) / (2 (L - a)) at the returned gain.
TEST(H2, ChannelWithoutBoundOrWeightIsReportedNotImposed) {
  const double a = -1.0, q = 1.0, r = 1.0;
  Plant p = scalar_plant(a);
  p.B1 = Matrix(1, 2), p.D1 = Matrix(1, 2);
  p.B1 << 1, 0;
  p.D1 << 0, 1;
  const AugmentedSystem s = augment(p);
  DesignOptions o;
  o.alpha = 1e-3, o.lambda1 = o.lambda2 = 1.0;
  o.h2 = scalar_channel(q, r);
  o.objective = Objective::kGamma;
  const auto has_h2_block = [&](const DesignOptions& opt) {
    const DesignProgram dp = build_design_program(s, opt);
    bool any = false;
    for (const auto& l : dp.theorem->program.lmis()) any = any || l.name.rfind("h2.", 0) == 0;
    return any;
  };
  EXPECT_FALSE(has_h2_block(o));
  DesignOptions bounded = o;
  bounded.h2.bound = 10.0;
  EXPECT_TRUE(has_h2_block(bounded));
  DesignOptions weighted = o;
  weighted.objective = Objective::kWeighted, weighted.weight_gamma = 1, weighted.weight_cost = 0;
  weighted.weight_h2 = 0.5;
  EXPECT_TRUE(has_h2_block(weighted));
  weighted.weight_h2 = 0;
  EXPECT_FALSE(has_h2_block(weighted));

  const Design d = synthesize(s, o, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_usable()) << to_string(d.status) << ": " << d.message;
  EXPECT_NEAR(d.gamma, 0.5, 0.01);
  EXPECT_NEAR(d.Lbar(0, 0), 1.0, 0.1);
  EXPECT_TRUE(d.certificates.h2.enabled);
  EXPECT_EQ(d.certificates.h2.claimed, 0.0);
  EXPECT_NEAR(d.certificates.h2.squared, scalar_variance(a, q, r, d.Lbar(0, 0)), 1e-9);
  bool noted = false;
  for (const auto& n : d.observability.notes)
    noted = noted || n.find("not imposed") != std::string::npos;
  EXPECT_TRUE(noted);
}

// A stable unobservable mode at -2 and a decay rate of 3: the decay applies to the observable part
// (the note says so) instead of making the LMI infeasible, and the certificate names the mode.
TEST(Observability, UnobservableModeIsReportedAndLeftAlone) {
  Plant p = scalar_plant(0.0);
  p.A = Matrix{{-1.0, 0.0}, {0.0, -2.0}}, p.C = Matrix{{1.0, 0.0}};
  p.G = Matrix::Zero(2, 1), p.B = p.Bf = Matrix(2, 0), p.B1 = Matrix{{1.0}, {1.0}};
  p.U1 = p.U2 = Matrix::Zero(1, 2);
  p.Cd = Matrix{{1.0, 1.0}}, p.C2 = Matrix(0, 2);
  const AugmentedSystem s = augment(p);
  const ObservabilityReport rep = observability_report(s.Abar, s.Cbar, {"a", "b"});
  ASSERT_EQ(rep.modes.size(), 2u);
  EXPECT_EQ(rep.count("unobservable"), 1);
  EXPECT_EQ(rep.modes[1].classification, "unobservable");
  ASSERT_FALSE(rep.modes[1].states.empty());
  EXPECT_EQ(rep.modes[1].states[0].substr(0, 1), "b");
  DesignOptions o;
  o.alpha = 0.01, o.lambda1 = o.lambda2 = 1.0, o.objective = Objective::kH2;
  o.regions = {half_plane_region(3.0)};
  o.decay_rate = 3.0;
  o.h2 = scalar_channel(1.0, 1.0);
  o.h2.noise_input = Matrix{{1.0}, {1.0}}, o.h2.output = Matrix{{1.0, 0.0}};
  const Design d = synthesize(s, o, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_usable()) << d.message;
  EXPECT_FALSE(d.observability.notes.empty());
  EXPECT_TRUE(d.certificates.regions.passed);
  ASSERT_EQ(d.certificates.regions.outside.size(), 1u);
  EXPECT_TRUE(d.certificates.regions.outside[0].unobservable);
  EXPECT_NEAR(d.certificates.regions.outside[0].pole.real(), -2.0, 1e-9);
  o.observable_part_only = false;
  EXPECT_FALSE(synthesize(s, o, IpoptLogDetSolver()).is_usable())
      << "the whole-state decay of 3 is infeasible";
}

TEST(Observability, InsGyroDriftCombinationIsUnobservable) {
  models::InsModelConfig cfg;
  cfg.fault_channels = {int(models::SensorChannel::kGyroD)};
  const AugmentedSystem s = augment(models::ins_plant(cfg));
  const Vector T =
      (Vector(9) << 1, 1, 1, 2.4e-7, 2.4e-7, 2.4e-7, 4.9e-4, 4.9e-4, 4.8e-6).finished();
  Units u;
  u.state = T, u.output = (Vector(3) << 4.9e-4, 4.9e-4, 2.4e-7).finished();
  const AugmentedSystem sc = to_scaled(s, u);
  StateLabels l;
  l.state = {"phi_N", "phi_E", "phi_D"},
  l.disturbance = {"eps_N", "eps_E", "eps_D", "nabla_N", "nabla_E"}, l.fault = {"f"};
  const ObservabilityReport rep =
      observability_report(sc.Abar, sc.Cbar, augmented_state_labels(l, 3, 5, 1));
  bool found = false;
  for (const auto& m : rep.modes)
    if (std::abs(m.eigenvalue + 1.0 / 3600) < 1e-9 && m.classification == "unobservable") {
      found = true;
      ASSERT_FALSE(m.states.empty());
      EXPECT_EQ(m.states[0].substr(0, 3), "eps");
    }
  EXPECT_TRUE(found) << to_text(rep);
  EXPECT_EQ(rep.unobservable_basis.cols(), 1) << to_text(rep);
}
