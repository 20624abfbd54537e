// Expressions and the paper's problem file, against values computed by hand from the paper.

#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/models/ins_error_model.hpp"
#include "filtersynth/solvers/csdp_solver.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/scratch.hpp"
#include "filtersynth/theorem1/design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

using namespace filtersynth::synthesis;

TEST(Expression, ArithmeticUnitsAndConstants) {
  const double pi = 3.14159265358979323846;
  EXPECT_DOUBLE_EQ(evaluate_expression("1 + 2*3 - 4/2"), 5.0);
  EXPECT_DOUBLE_EQ(evaluate_expression("-2^2"), -4.0);    // unary minus binds looser than ^
  EXPECT_DOUBLE_EQ(evaluate_expression("2^3^2"), 512.0);  // right-associative
  EXPECT_DOUBLE_EQ(evaluate_expression("0.01*pi/648000"), 0.01 * pi / 648000);
  EXPECT_DOUBLE_EQ(evaluate_expression("0.05*deg/h"), 0.05 * pi / 180 / 3600);
  EXPECT_DOUBLE_EQ(evaluate_expression("50*ug"), 50e-6 * 9.80665);
  EXPECT_DOUBLE_EQ(evaluate_expression("50*ug", {{"g", 9.8}}), 50e-6 * 9.8);
  EXPECT_DOUBLE_EQ(evaluate_expression("1e-5*g", {{"g", 9.801609}}), 9.801609e-5);
  EXPECT_NEAR(evaluate_expression("sqrt(2)*cos(0)"), std::sqrt(2.0), 1e-15);
  EXPECT_THROW(evaluate_expression("2*"), std::invalid_argument);
  EXPECT_THROW(evaluate_expression("foo(1)"), std::invalid_argument);
  EXPECT_THROW(evaluate_expression("(1"), std::invalid_argument);
}

TEST(Expression, VectorFunctions) {
  const auto f = compile_vector_function({"x1*x2", "x2^2 - 1"}, 2, {});
  const Vector y = f(Vector::Constant(2, 3.0));
  EXPECT_DOUBLE_EQ(y[0], 9.0);
  EXPECT_DOUBLE_EQ(y[1], 8.0);
  EXPECT_THROW(compile_vector_function({"x3"}, 2, {}), std::invalid_argument);
}

// Same size and equal to 1e-12 relative.
static bool near(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a - b).norm() <= 1e-12 * (1 + b.norm());
}

// The shipped paper.yaml must describe exactly the plant models::ins_plant builds from the
// printed numbers (two independent routes to the same matrices); only the performance channel
// differs (docs/sweeps.md, "The INS benchmark"): d is the sensor white noise (5 columns), the
// fault rate enters through Ff = k sf, every column of dbar carries the unit factor k = 1e5
// (gamma with z_d in 1e-5 rad), and a disk region bounds the bandwidth.
TEST(ProblemFile, PaperYamlIsTheInsModelWithSensorNoiseInD) {
  const ProblemFile pf =
      read_problem_file(FILTERSYNTH_SOURCE_DIR "/examples/ins_alignment/paper.yaml");
  const Plant q = filtersynth::models::ins_plant({});
  const Plant& p = pf.plant;
  const std::vector<std::pair<const Matrix*, const Matrix*>> same{
      {&p.A, &q.A},   {&p.C, &q.C},   {&p.G, &q.G},   {&p.H, &q.H},   {&p.B, &q.B},
      {&p.D, &q.D},   {&p.W, &q.W},   {&p.E, &q.E},   {&p.Bf, &q.Bf}, {&p.Df, &q.Df},
      {&p.U1, &q.U1}, {&p.U2, &q.U2}, {&p.Cd, &q.Cd}, {&p.C2, &q.C2}};
  for (size_t k = 0; k < same.size(); ++k) EXPECT_TRUE(near(*same[k].first, *same[k].second)) << k;
  // Printed values of Section 4: A(1,2) = -0.467752e-4, A(2,3) = 0.559426e-4, C(1,2) = 9.801609.
  EXPECT_NEAR(p.A(0, 1), -0.467752e-4, 1e-10);
  EXPECT_NEAR(p.A(1, 2), 0.559426e-4, 1e-10);
  EXPECT_DOUBLE_EQ(p.C(0, 1), 9.801609);
  EXPECT_EQ(pf.sha256.size(), 64u);
  const double deg = M_PI / 180, k = 1e5, sg = k * 0.05 * deg / 3600 / 10,
               sa = k * 50e-6 * 9.801609 / 10, sf = k * 1 * deg / 3600 / std::sqrt(10.0);
  Matrix B1 = Matrix::Zero(3, 5), D1 = Matrix::Zero(3, 5);
  B1(0, 0) = B1(1, 1) = B1(2, 2) = sg;
  D1(0, 3) = D1(1, 4) = sa;
  D1(2, 1) = sg;  // the east gyro's noise is seen by y3 = w_E, as eps_E is
  EXPECT_TRUE(near(p.B1, B1));
  EXPECT_TRUE(near(p.D1, D1));
  EXPECT_TRUE(near(p.Ff, Matrix::Constant(1, 1, sf)));
  // Augmented, the fault-rate input is Ff (plant.hpp, eq. (23) with wf' = Ff v).
  EXPECT_NEAR(augment(p).Bbar1(8, 5), sf, 1e-12 * sf);
  ASSERT_EQ(pf.options.regions.size(), 1u);
  EXPECT_EQ(pf.options.regions[0].kind, "disk");
  EXPECT_EQ(pf.options.regions[0].parameters, (std::vector<double>{-1.0, 1.0}));
  EXPECT_EQ(pf.options.regions[0].epsilon, 0.1);
}

// min gamma on paper.yaml (what a sweep point solves: --objective gamma) is finite, attained at
// a moderate gain, and the default back-end reaches the independent reference's value. Golden
// values, none from this back-end:
// - the static (DC) alignment limit, by hand: at DC the best estimate reads phi_N = -f_E / g,
//   phi_E = f_N / g and phi_D = (y3 - W_D phi_N) / W_N, so the linear error system's H-infinity
//   norm squared is at least k^2 [(0.01 sg / W_N)^2 + (0.1 sa / g)^2 + ((0.1 - 0.01 W_D / W_N)
//   sa / g)^2] = 0.192360 (sg, sa the unscaled densities); the bounded-real LMI over all observer
//   gains, solved by the csdp binary (benchmarks/sweep/linear_hinf_reference.py, no filtersynth
//   LMI code), gives 0.1923598, the same to 2e-6;
// - Theorem 1's optimum at alpha 0.1, lambda 1e-3 with the disk |z + 1| < 1 by CSDP (`filtersynth
//   synth paper.yaml --objective gamma --alpha 0.1 --lambda1 1e-3 --lambda2 1e-3 --solver csdp`,
//   status solved): 0.401475785.
TEST(ProblemFile, PaperYamlMinGammaHasAFiniteOptimumAtAModerateGain) {
  ProblemFile pf = read_problem_file(FILTERSYNTH_SOURCE_DIR "/examples/ins_alignment/paper.yaml");
  pf.options.objective = filtersynth::synthesis::Objective::kGamma;
  pf.options.alpha = 0.1, pf.options.lambda1 = pf.options.lambda2 = 1e-3;
  const double deg = M_PI / 180, g = 9.801609, om = 7.292115e-5, lat = 39.9 * deg;
  const double wn = om * std::cos(lat), wd = om * std::sin(lat), k = 1e5;
  const double sg = 0.05 * deg / 3600 / 10, sa = 50e-6 * g / 10;
  const double floor = k * k *
                       (std::pow(0.01 * sg / wn, 2) + std::pow(0.1 * sa / g, 2) +
                        std::pow((0.1 - 0.01 * wd / wn) * sa / g, 2));
  EXPECT_NEAR(floor, 0.192360, 1e-6);
  const Design d = synthesize(augment(pf.plant), pf.options, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_usable()) << d.message;
  EXPECT_NEAR(d.gamma, 0.401475785, 1e-6 * 0.401475785);  // the 1e-6 relative
  const Certificates& c = d.certificates;
  EXPECT_TRUE(c.passed);
  EXPECT_GE(c.hinf_squared, floor * (1 - 1e-6));
  EXPECT_LE(c.hinf_squared, 1.01 * floor);  // the gain is as good as any for the linear part
  EXPECT_LE(c.hinf_squared, d.gamma);
  // Every pole in the disk |z + 1| < 1: bandwidth below 2 1/s (the region binds: about -1.92).
  EXPECT_TRUE(c.regions.passed);
  for (Eigen::Index i = 0; i < c.poles_real.size(); ++i)
    EXPECT_LT(std::hypot(c.poles_real(i) + 1.0, c.poles_imag(i)), 1.0 + 1e-9) << i;
  // The H2 channel has neither a bound nor a weight here: reported (exact norm), not imposed.
  EXPECT_TRUE(c.h2.enabled);
  EXPECT_EQ(c.h2.claimed, 0.0);
  EXPECT_TRUE(std::isfinite(c.h2.squared));
}

// The solve runs in balanced units (DesignOptions::balance_units), so the units a problem file
// is written in change nothing: paper.yaml's min gamma with every state unit replaced (the
// fault in 1 deg/h instead of k sf, the sensor errors in 1 and 1e3 times theirs, the angles in
// mrad) ends at the same certified optimum. Golden: CSDP's 0.401475785 on the file as written
// (independent solver, the test above). Until stop 20 the fault in 1 deg/h alone made the solve
// end numerical-error at gamma 3.4e7.
TEST(ProblemFile, PaperYamlMinGammaDoesNotDependOnTheUnitsItIsWrittenIn) {
  ProblemFile pf = read_problem_file(FILTERSYNTH_SOURCE_DIR "/examples/ins_alignment/paper.yaml");
  pf.options.objective = filtersynth::synthesis::Objective::kGamma;
  pf.options.alpha = 0.1, pf.options.lambda1 = pf.options.lambda2 = 1e-3;
  const double deg_h = M_PI / 180 / 3600;
  Vector units(9);
  units << 1e-3, 1e-3, 1e-3, deg_h, 1e3 * deg_h, 0.05 * deg_h, 4.9e-4, 4.9e-1, deg_h;
  pf.options.units.state = units;
  pf.options.units.output = Vector::Ones(3);
  const Design d = synthesize(augment(pf.plant), pf.options, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_usable()) << to_string(d.status) << ": " << d.message;
  EXPECT_EQ(d.status, SolutionStatus::kSolved) << d.message;
  EXPECT_NEAR(d.gamma, 0.401475785, 1e-6 * 0.401475785);
  EXPECT_TRUE(d.certificates.passed);
}

// plant.Ff (plant.hpp, eq. (23) with wf' = Ff v): the fault-rate block of Bbar1 is Ff itself
// (nf x nf, here a non-diagonal 2 x 2), a 1 x 1 Ff times I, or I when absent; any other size is
// refused naming Ff.
TEST(ProblemFile, FaultRateGainFillsItsBlockOfBbar1) {
  Plant p;
  p.A = Matrix::Constant(1, 1, -1.0), p.C = Matrix::Ones(1, 1), p.Cd = Matrix::Ones(1, 1);
  p.G = p.B = p.B1 = Matrix(1, 0), p.H = p.D = p.D1 = Matrix(1, 0);
  p.W = p.E = Matrix(0, 0), p.U1 = Matrix(0, 1), p.U2 = Matrix(0, 1), p.C2 = Matrix(0, 3);
  p.Bf = Matrix{{1.0, 2.0}}, p.Df = Matrix{{0.0, 1.0}};
  EXPECT_EQ(augment(p).Bbar1.bottomRows(2), Matrix(Matrix::Identity(2, 2)));
  p.Ff = Matrix{{1.0, 0.5}, {-0.25, 2.0}};
  EXPECT_EQ(augment(p).Bbar1.bottomRows(2), p.Ff);
  p.Ff = Matrix::Constant(1, 1, 3.0);
  EXPECT_EQ(augment(p).Bbar1.bottomRows(2), Matrix(3.0 * Matrix::Identity(2, 2)));
  p.Ff = Matrix::Ones(2, 1);
  try {
    (void)augment(p);
    ADD_FAILURE() << "a 2 x 1 Ff was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Ff must be 2x2, found 2x1"), std::string::npos)
        << e.what();
  }
}

// paper.yaml (H2 objective) through the builder: presolve removes nabla_N and nabla_E, which
// neither (29) nor the H2 noise excites (docs/theorem1.md, "With the LMIs a design adds"), and the
// default back-end then certifies its point (solved or solved-inaccurate). Golden: CSDP's optimum
// of the same program (independent solver). Measured 2.5e-6 relative above CSDP's; until stop 16
// the solve ended numerical-error at a point 1.4e-3 above it.
TEST(ProblemFile, PaperYamlDesignIsCertifiedAtCsdpsOptimum) {
  const ProblemFile pf =
      read_problem_file(FILTERSYNTH_SOURCE_DIR "/examples/ins_alignment/paper.yaml");
  const AugmentedSystem s = augment(pf.plant);
  const Design d = synthesize(s, pf.options, IpoptLogDetSolver());
  ASSERT_TRUE(d.is_success()) << to_string(d.status) << ": " << d.message;
  EXPECT_NE(d.presolve.find("unexcited state(s) of Theorem 1 and its added LMIs"),
            std::string::npos)
      << d.presolve;
  EXPECT_TRUE(d.certificates.passed);
  const Design ref = synthesize(s, pf.options, CsdpSolver());
  ASSERT_TRUE(ref.is_usable()) << to_string(ref.status) << ": " << ref.message;
  EXPECT_NEAR(d.h2_bound, ref.h2_bound, 1e-5 * ref.h2_bound);
}

// The shipped tuned.yaml (issue 12 item 4) is paper.yaml's plant with another H2 channel (and the
// paper's printed d, where paper.yaml carries the sensor-noise channel since stop 20): the
// same plant and tuning, and the process-noise density Bn Wn Bn' that its comments describe,
// written out by hand: the physical Gauss-Markov driver 2 sigma^2 / tau (0.05 deg/h, 3600 s) on
// the down drift only, level (0.3 deg/h)^2, azimuth (20 deg/h)^2, fault (1 deg/h)^2, none else.
TEST(ProblemFile, TunedYamlIsThePaperProblemWithThePhysicalNoise) {
  const ProblemFile t =
      read_problem_file(FILTERSYNTH_SOURCE_DIR "/examples/ins_alignment/tuned.yaml");
  const ProblemFile p =
      read_problem_file(FILTERSYNTH_SOURCE_DIR "/examples/ins_alignment/paper.yaml");
  for (auto m : {&Plant::A, &Plant::C, &Plant::B, &Plant::D, &Plant::W, &Plant::E, &Plant::Bf,
                 &Plant::U1, &Plant::Cd, &Plant::C2})  // the plant; B1, D1, Ff are the channel
    EXPECT_EQ((t.plant.*m - p.plant.*m).norm(), 0.0);
  EXPECT_EQ(t.options.alpha, p.options.alpha);
  EXPECT_EQ(t.options.objective, p.options.objective);
  const double dph = M_PI / 180.0 / 3600.0, s = 0.05 * dph;
  const double expected[9] = {std::pow(0.3 * dph, 2),
                              std::pow(0.3 * dph, 2),
                              std::pow(20 * dph, 2),
                              0.0,
                              0.0,
                              2 * s * s / 3600.0,
                              0.0,
                              0.0,
                              std::pow(1.0 * dph, 2)};
  const H2Channel& h = t.options.h2;
  const Matrix q = h.noise_input * h.noise_intensity * h.noise_input.transpose();
  ASSERT_EQ(q.rows(), 9);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(q(i, i), expected[i], 1e-9 * expected[2]) << i;
  EXPECT_NEAR(q(5, 5), expected[5], 1e-9 * expected[5]);
  EXPECT_EQ((q - Matrix(q.diagonal().asDiagonal())).norm(), 0.0);
}

// Plant matrices the file leaves out are zero, not whatever the heap held (a file without U1 and
// U2 once read them uninitialised: a NaN from freed memory failed validation at random, a finite
// leftover entered LMI (29) silently). Freed blocks of the same size are filled with NaN first,
// so that an unfilled matrix shows.
TEST(ProblemFile, AbsentPlantMatricesAreZero) {
  const std::string path = filtersynth::testing::scratch_path("no_u1_u2_w.yaml");
  {
    std::ofstream f(path);
    f << "plant:\n  A: [[-1, 0], [0, -2]]\n  C: [[1, 0]]\n  G: [[0.1], [0]]\n  H: [[0.1]]\n"
         "  B: [[1], [0]]\n  D: [[0]]\n  B1: [[1], [0]]\n  D1: [[0.5]]\n  Cd: [[1, 0, 0]]\n"
         "  C2: [[0.1, 0.1, 0.1]]\n  X0: [1, 1, 0]\n"
         "supply: {setting: hinf}\ntuning: {alpha: 0.5, lambda1: 1, lambda2: 1}\n";
  }
  for (int round = 0; round < 64; ++round) {  // poison freed blocks of every small size
    std::vector<std::vector<double>> junk;
    for (int n = 1; n <= 16; ++n) junk.emplace_back(size_t(n), std::nan(""));
  }
  const ProblemFile pf = read_problem_file(path);
  EXPECT_EQ(pf.plant.U1, Matrix::Zero(1, 2));
  EXPECT_EQ(pf.plant.U2, Matrix::Zero(1, 2));
  EXPECT_EQ(pf.plant.W, Matrix::Zero(1, 1));
}
