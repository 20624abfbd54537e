// The generated filters (filtersynth codegen, issue #5) against the runtime ADFT filter.
//
// Golden values: the runtime filtersynth::filters::AdftFilter built from the same result JSON. It
// shares no code with the generated class: it computes Phi, Gamma with Eigen's Pade matrix
// exponential (the class's own scaling-and-squaring Taylor code runs whenever dt differs from the
// nominal step), evaluates g, h with the problem-file interpreter (the class runs the translated
// C++), and multiplies with Eigen. The integration rule itself is checked against closed forms.
#include "strict_harness.hpp"

#include "codegen_command.hpp"
#include "filtersynth/io/result_json.hpp"
#include "filtersynth/testing/error_message.hpp"
#include "filtersynth/testing/reference_solvers.hpp"
#include "filtersynth/testing/scratch.hpp"
#include "ins_experiment.hpp"
#include "synth_command.hpp"

#include "filtersynth/codegen/codegen.hpp"
#include "filtersynth/filters/adft_filter.hpp"
#include "filtersynth/models/earth.hpp"
#include "filtersynth/models/ins_simulator.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

namespace filtersynth {
namespace {

using codegen_harness::Harness;
using nlohmann::json;

std::string generated(const std::string& file) {
  return std::string(FS_GENERATED_DIR) + "/" + file;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

filters::AdftFilter runtime_filter(const json& result) {
  const io::FilterData fd = io::filter_data_from_result(result);
  return filters::AdftFilter(fd.plant, fd.Lbar, fd.g, fd.h);
}

struct Signals {
  std::vector<double> y, dt;  // steps x outputs, steps
  size_t steps() const { return dt.size(); }
};

// The worst differences between the generated class and the runtime filter, over every step.
struct Comparison {
  double max_abs = 0.0;             // over all states and steps
  std::vector<double> diff, range;  // per state: max |difference|, max |runtime value|
  size_t rejected = 0;
};

Comparison compare(const Harness& h, const json& result, const Signals& sig) {
  filters::AdftFilter f = runtime_filter(result);
  const size_t n = h.sizes.states, p = h.sizes.outputs;
  std::vector<double> out(sig.steps() * n);
  Comparison c;
  c.rejected = h.run(nullptr, sig.y.data(), sig.dt.data(), sig.steps(), out.data());
  c.diff.assign(n, 0.0), c.range.assign(n, 0.0);
  for (size_t k = 0; k < sig.steps(); ++k) {
    f.step(Eigen::Map<const Eigen::VectorXd>(sig.y.data() + k * p, Eigen::Index(p)), sig.dt[k]);
    for (size_t i = 0; i < n; ++i) {
      const double d = std::abs(out[k * n + i] - f.state()[Eigen::Index(i)]);
      c.diff[i] = std::max(c.diff[i], d);
      c.range[i] = std::max(c.range[i], std::abs(f.state()[Eigen::Index(i)]));
      c.max_abs = std::max(c.max_abs, d);
    }
  }
  return c;
}

Signals ins_signals(const std::string& scenario) {
  models::InsSimConfig c;
  c.seed = 1000;
  const double g = models::normal_gravity(c.latitude_deg * models::kDeg);
  for (const auto& sc : examples::paper_scenarios(g))
    if (sc.name == scenario) c.faults = sc.faults;
  const models::InsRecord rec = models::simulate_ins(c);
  Signals s;
  for (size_t k = 0; k < rec.t.size(); ++k) {
    for (int i = 0; i < 3; ++i) s.y.push_back(rec.y[k][i]);
    s.dt.push_back(rec.dt);
  }
  return s;
}

// Smooth random measurements (sums of sinusoids) for the random plants.
Signals random_signals(size_t outputs, size_t steps, const std::vector<double>& dts,
                       unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> amp(outputs * 3), freq(outputs * 3);
  for (auto& a : amp) a = u(rng);
  for (auto& w : freq) w = 0.2 + 2.0 * std::abs(u(rng));
  Signals s;
  double t = 0.0;
  for (size_t k = 0; k < steps; ++k) {
    for (size_t i = 0; i < outputs; ++i) {
      double v = 0.0;
      for (size_t q = 0; q < 3; ++q)
        v += amp[i * 3 + q] * std::sin(freq[i * 3 + q] * t + double(q));
      s.y.push_back(v);
    }
    s.dt.push_back(dts[k % dts.size()]);
    t += s.dt.back();
  }
  return s;
}

struct RandomCase {
  const char* result;
  Harness (*dbl)();
  Harness (*flt)();
};
const RandomCase kRandom[] = {
    {"random1.json", codegen_harness::random1_double, codegen_harness::random1_float},
    {"random2.json", codegen_harness::random2_double, codegen_harness::random2_float},
    {"random3.json", codegen_harness::random3_double, codegen_harness::random3_float}};

const char* kScenarios[] = {"gyro_z", "accel_x", "accel_y", "accel_z", "fault_free"};

TEST(GeneratedInsFilter, DoubleMatchesRuntimeFilterOnEveryPaperScenario) {
  const json result = io::read_json_file(generated("ins_result.json"));
  const Harness h = codegen_harness::ins_double();
  ASSERT_EQ(h.sizes.states, 9u);
  ASSERT_EQ(h.sizes.outputs, 3u);
  for (const char* sc : kScenarios) {
    const Signals s = ins_signals(sc);
    const Comparison c = compare(h, result, s);
    EXPECT_EQ(c.rejected, 0u);
    EXPECT_LE(c.max_abs, 1e-12) << sc << ": " << s.steps() << " steps of 0.01 s";
    std::printf("%-10s %zu steps: max |generated - runtime| = %.3e (double)\n", sc, s.steps(),
                c.max_abs);
  }
}

// The float bound (docs/codegen.md): each state within 3 % of its range over the run plus 1e-6 of
// its unit (the problem's units block), and the angles within 2e-6 rad (level) and 2e-4 rad
// (azimuth, 5 % of the filter's own azimuth error), against estimation errors of 3e-4 and 4e-3 rad.
// Float is limited by cond(Phi - I) (about 4e5 at 100 Hz for a 3600 s time constant) times 6e-8,
// not by the arithmetic.
TEST(GeneratedInsFilter, FloatStaysWithinTheDocumentedBound) {
  const json result = io::read_json_file(generated("ins_result.json"));
  const std::vector<double> unit = result.at("units").at("state").get<std::vector<double>>();
  const Harness h = codegen_harness::ins_float();
  for (const char* sc : kScenarios) {
    const Comparison c = compare(h, result, ins_signals(sc));
    EXPECT_EQ(c.rejected, 0u);
    double worst = 0.0;
    size_t worst_state = 0;
    for (size_t i = 0; i < c.diff.size(); ++i) {
      const double rel = c.diff[i] / (c.range[i] + 1e-6 * unit[i] / 0.03);
      if (rel > worst) worst = rel, worst_state = i;
      EXPECT_LE(c.diff[i], 0.03 * c.range[i] + 1e-6 * unit[i]) << sc << " state " << i;
    }
    EXPECT_LE(c.diff[0], 2e-6) << sc;
    EXPECT_LE(c.diff[1], 2e-6) << sc;
    EXPECT_LE(c.diff[2], 2e-4) << sc;
    std::printf(
        "%-10s float: angles max abs error %.2e %.2e %.2e rad; worst state %zu at %.2e of its "
        "range\n",
        sc, c.diff[0], c.diff[1], c.diff[2], worst_state, worst);
  }
}

// An independent reference for the arithmetic: the exact discretisation in long double (Eigen's
// Pade exponential of the unbalanced Van Loan matrix in long double) and the trajectory in long
// double. Both double implementations must be within 1e-12 of it; at 0.02 s the class uses its
// own exponential.
TEST(GeneratedInsFilter, BothFiltersAgreeWithALongDoubleReference) {
  const json result = io::read_json_file(generated("ins_result.json"));
  const io::FilterData fd = io::filter_data_from_result(result);
  const filters::AdftContinuous c = filters::adft_continuous(fd.plant, fd.Lbar);
  using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const Eigen::Index N = c.M.rows(), m = c.Gc.cols();
  for (double dt : {0.01, 0.02}) {
    MatrixL Z = MatrixL::Zero(N + m, N + m);
    Z.topLeftCorner(N, N) = c.M.cast<long double>() * static_cast<long double>(dt);
    Z.topRightCorner(N, m) = c.Gc.cast<long double>() * static_cast<long double>(dt);
    const MatrixL E = Z.exp(), Phi = E.topLeftCorner(N, N), Gamma = E.topRightCorner(N, m);
    Signals s = ins_signals("gyro_z");
    for (double& d : s.dt) d = dt;
    filters::AdftFilter runtime = runtime_filter(result);
    const Harness h = codegen_harness::ins_double();
    std::vector<double> out(s.steps() * 9);
    h.run(nullptr, s.y.data(), s.dt.data(), s.steps(), out.data());
    VectorL x = VectorL::Zero(N);
    double err_runtime = 0.0, err_generated = 0.0;
    for (size_t k = 0; k < s.steps(); ++k) {
      const Eigen::Map<const Eigen::VectorXd> y(s.y.data() + 3 * k, 3);
      const Eigen::VectorXd xd = x.cast<double>();
      Eigen::VectorXd u(m);
      u << y, fd.g(xd.head(3)), fd.h(xd.head(3));
      x = Phi * x + Gamma * u.cast<long double>();
      runtime.step(y, dt);
      for (Eigen::Index i = 0; i < N; ++i) {
        err_runtime = std::max(err_runtime, double(std::abs(runtime.state()[i] - x[i])));
        err_generated = std::max(err_generated, double(std::abs(out[k * 9 + size_t(i)] - x[i])));
      }
    }
    EXPECT_LE(err_runtime, 1e-12) << dt;
    EXPECT_LE(err_generated, 1e-12) << dt;
    std::printf("dt %.2f s: max |x - long-double reference|: runtime %.2e, generated %.2e\n", dt,
                err_runtime, err_generated);
  }
}

TEST(GeneratedRandomFilters, DoubleMatchesRuntimeFilterAtTheNominalStep) {
  for (const RandomCase& rc : kRandom) {
    const json result = io::read_json_file(generated(rc.result));
    const Harness h = rc.dbl();
    const Comparison c = compare(h, result, random_signals(h.sizes.outputs, 5000, {0.01}, 7));
    double range = 0.0;
    for (double r : c.range) range = std::max(range, r);
    EXPECT_LE(c.max_abs, 1e-12 * std::max(1.0, range)) << h.name;
    std::printf("%s: %zu states, max |difference| %.3e (states up to %.3g)\n", h.name,
                h.sizes.states, c.max_abs, range);
  }
}

// A dt other than the nominal one makes the class recompute Phi, Gamma with its own exponential;
// the runtime filter uses Eigen's. Both are accurate to a few ulps of ||Phi||.
TEST(GeneratedRandomFilters, DoubleMatchesRuntimeFilterWithVaryingSteps) {
  for (const RandomCase& rc : kRandom) {
    const json result = io::read_json_file(generated(rc.result));
    const Harness h = rc.dbl();
    const Comparison c = compare(
        h, result, random_signals(h.sizes.outputs, 3000, {0.01, 0.004, 0.0251, 0.5, 0.0137}, 11));
    double range = 0.0;
    for (double r : c.range) range = std::max(range, r);
    EXPECT_LE(c.max_abs, 1e-12 * std::max(1.0, range)) << h.name;
    std::printf("%s varying dt: max |difference| %.3e\n", h.name, c.max_abs);
  }
}

TEST(GeneratedInsFilter, DoubleMatchesRuntimeFilterWithAnotherStep) {
  const json result = io::read_json_file(generated("ins_result.json"));
  Signals s = ins_signals("gyro_z");
  for (double& dt : s.dt) dt = 0.02;  // 50 Hz: the class's own exponential
  const Comparison c = compare(codegen_harness::ins_double(), result, s);
  EXPECT_LE(c.max_abs, 1e-12);
  std::printf("INS at dt 0.02 s: max |difference| %.3e\n", c.max_abs);
}

TEST(GeneratedRandomFilters, FloatStaysWithinTheDocumentedBound) {
  for (const RandomCase& rc : kRandom) {
    const json result = io::read_json_file(generated(rc.result));
    const Harness h = rc.flt();
    const Comparison c =
        compare(h, result, random_signals(h.sizes.outputs, 5000, {0.01, 0.004}, 7));
    for (size_t i = 0; i < c.diff.size(); ++i)
      EXPECT_LE(c.diff[i], 1e-3 * c.range[i] + 1e-6) << h.name << " state " << i;
  }
}

TEST(GeneratedFilters, AccessorsAgreeWithTheState) {
  const Signals s = ins_signals("gyro_z");
  for (Harness (*make)() : {codegen_harness::ins_double, codegen_harness::ins_float}) {
    const Harness h = make();
    EXPECT_EQ(h.check_accessors(s.y.data(), 2000, 0.01), 0) << h.name;
  }
  for (const RandomCase& rc : kRandom) {
    for (const Harness& h : {rc.dbl(), rc.flt()}) {
      const Signals r = random_signals(h.sizes.outputs, 500, {0.01}, 3);
      EXPECT_EQ(h.check_accessors(r.y.data(), 500, 0.01), 0) << h.name;
    }
  }
}

TEST(GeneratedFilters, PredictedOutputMatchesRuntimeFilter) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (const RandomCase& rc : kRandom) {
    const json result = io::read_json_file(generated(rc.result));
    const Harness h = rc.dbl();
    filters::AdftFilter f = runtime_filter(result);
    Eigen::VectorXd x0(Eigen::Index(h.sizes.states));
    for (auto& v : x0) v = u(rng);
    std::vector<double> yh(h.sizes.outputs);
    h.predicted_output(x0.data(), yh.data());
    const Eigen::VectorXd ref = f.predicted_output(x0);
    for (size_t i = 0; i < yh.size(); ++i)
      EXPECT_NEAR(yh[i], ref[Eigen::Index(i)], 1e-14) << h.name;
  }
}

TEST(GeneratedFilters, UnusableStepsAreSkippedAndCounted) {
  const Harness h = codegen_harness::random1_double();
  const size_t p = h.sizes.outputs, n = h.sizes.states;
  Signals s = random_signals(p, 8, {0.01}, 1);
  s.dt[2] = 0.0, s.dt[3] = -0.01, s.dt[4] = std::nan("");
  s.y[5 * p] = std::numeric_limits<double>::infinity();
  std::vector<double> out(8 * n);
  EXPECT_EQ(h.run(nullptr, s.y.data(), s.dt.data(), 8, out.data()), 4u);
  for (size_t k = 2; k <= 5; ++k)
    for (size_t i = 0; i < n; ++i)
      EXPECT_EQ(out[k * n + i], out[1 * n + i])
          << "step " << k << " must leave the state as it was";
  for (double v : out) EXPECT_TRUE(std::isfinite(v));
}

// The integration rule, independently of both implementations: for a scalar s' = -a s + b u with u
// held, s(dt) = e^{-a dt} s0 + (1 - e^{-a dt}) b u / a.
TEST(IntegrationRule, IsTheExactZeroOrderHoldOfTheLinearPart) {
  filters::AdftContinuous c;
  c.M = Eigen::MatrixXd::Constant(1, 1, -800.0);
  c.Gc = Eigen::MatrixXd::Constant(1, 2, 3.0);
  c.Gc(0, 1) = -0.5;
  const double dt = 0.01, e = std::exp(-800.0 * dt);
  const filters::AdftDiscretisation d = filters::discretise(c, dt);
  EXPECT_NEAR(d.Phi(0, 0), e, 1e-16);
  EXPECT_NEAR(d.Gamma(0, 0), (1 - e) * 3.0 / 800.0, 1e-16);
  EXPECT_NEAR(d.Gamma(0, 1), (1 - e) * -0.5 / 800.0, 1e-16);
  // A rotation: M = [0 w; -w 0] gives Phi = [cos wt, sin wt; -sin wt, cos wt].
  c.M = Eigen::MatrixXd{{0.0, 2.0}, {-2.0, 0.0}};
  c.Gc = Eigen::MatrixXd::Zero(2, 1);
  const filters::AdftDiscretisation r = filters::discretise(c, 0.3);
  EXPECT_NEAR(r.Phi(0, 0), std::cos(0.6), 1e-15);
  EXPECT_NEAR(r.Phi(0, 1), std::sin(0.6), 1e-15);
  EXPECT_THROW(filters::discretise(c, 0.0), std::invalid_argument);
}

TEST(GeneratedHeader, IsSelfContainedAndCarriesItsProvenance) {
  const std::string text = read_text(generated("nav/InsAdftFilter.hpp"));
  const json result = io::read_json_file(generated("ins_result.json"));
  std::vector<std::string> includes;
  const std::regex inc("#include\\s*<([^>]+)>");
  for (std::sregex_iterator it(text.begin(), text.end(), inc), end; it != end; ++it)
    includes.push_back((*it)[1]);
  EXPECT_EQ(includes, (std::vector<std::string>{"array", "cmath", "cstddef"}));
  EXPECT_EQ(text.find("#include \""), std::string::npos);
  for (const char* banned :
       {" new ", "throw", "typeid", "dynamic_cast", "printf", "std::vector", "malloc", "iostream"})
    EXPECT_EQ(text.find(banned), std::string::npos) << banned;
  // The problem file's hash as CMake's file(SHA256) computed it, independently of filtersynth.
  EXPECT_NE(text.find(FS_PAPER_SHA256), std::string::npos);
  EXPECT_NE(text.find("Setting: hinf"), std::string::npos);
  char tuning[96];  // the tuning scalars of paper.yaml, as the result JSON carries them
  std::snprintf(tuning, sizeof tuning, "alpha %.17g, lambda1 %.17g",
                result.at("alpha").get<double>(), result.at("lambda1").get<double>());
  EXPECT_NE(text.find(tuning), std::string::npos) << tuning;
  char gamma[32];
  std::snprintf(gamma, sizeof gamma, "gamma %.9e", result.at("gamma").get<double>());
  EXPECT_NE(text.find(gamma), std::string::npos) << gamma;
  EXPECT_NE(text.find("Certificates: passed"), std::string::npos);
  EXPECT_NE(text.find("Generator: filtersynth "), std::string::npos);
}

// ---------- Bad input to the generator.

filters::CodegenInput ins_input() {
  return cli::codegen_input_from_result(io::read_json_file(generated("ins_result.json")),
                                        "ins_result.json");
}

// The generator and the result reader refuse bad input with std::invalid_argument only.
std::string error_of(const std::function<void()>& f) {
  return testing::error_message<std::invalid_argument>(f, "(no error)");
}

TEST(CodegenErrors, ClassAndNamespaceMustBeIdentifiers) {
  const filters::CodegenInput in = ins_input();
  for (const char* bad : {"3filter", "my-filter", "class", "", "__x", "_Filter", "a b"}) {
    filters::CodegenOptions o;
    o.class_name = bad;
    const std::string e = error_of([&] { filters::generate_filter_header(in, o); });
    EXPECT_NE(e.find("is not a C++ identifier"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find(std::string("'") + bad + "'"), std::string::npos) << e;
  }
  filters::CodegenOptions o;
  o.class_name = "Filter", o.name_space = "nav::2d";
  EXPECT_NE(error_of([&] { filters::generate_filter_header(in, o); }).find("'2d'"),
            std::string::npos);
  o.name_space = "nav::";
  EXPECT_NE(error_of([&] { filters::generate_filter_header(in, o); }).find("not a C++ identifier"),
            std::string::npos);
  EXPECT_TRUE(filters::is_cpp_identifier("InsAdftFilter"));
}

TEST(CodegenErrors, ResultMustBeUsableAndComplete) {
  json j = io::read_json_file(generated("ins_result.json"));
  json bad = j;
  bad["usable"] = false, bad["status"] = "infeasible";
  EXPECT_NE(error_of([&] {
              cli::codegen_input_from_result(bad, "r.json");
            }).find("not usable (status 'infeasible')"),
            std::string::npos);
  bad = j;
  bad["matrices"].erase("Cbar");
  EXPECT_NE(error_of([&] {
              cli::codegen_input_from_result(bad, "r.json");
            }).find("Cbar: a matrix expected, nothing found"),
            std::string::npos);
  bad = j;
  bad.erase("Lbar");
  EXPECT_NE(error_of([&] { cli::codegen_input_from_result(bad, "r.json"); }).find("Lbar"),
            std::string::npos);
  bad = j;
  bad.erase("nonlinearity");
  EXPECT_NE(
      error_of([&] { cli::codegen_input_from_result(bad, "r.json"); }).find("no 'nonlinearity'"),
      std::string::npos);
  bad = j;
  bad["nonlinearity"]["g"] = {"x1"};
  EXPECT_NE(
      error_of([&] { cli::codegen_input_from_result(bad, "r.json"); }).find("3 expressions g"),
      std::string::npos);
  bad = j;
  bad["nonlinearity"]["g"][0] = "x7 + 1";
  EXPECT_NE(error_of([&] {
              cli::codegen_input_from_result(bad, "r.json");
            }).find("a variable x1..x3 expected, 'x7' found"),
            std::string::npos);
  bad = j;
  bad["Lbar"][0][0] = "NaN";
  EXPECT_NE(error_of([&] {
              cli::codegen_input_from_result(bad, "r.json");
            }).find("a finite number expected, the string 'NaN' found"),
            std::string::npos);
}

TEST(CodegenErrors, LabelsMustBeDistinctIdentifiers) {
  filters::CodegenInput in = ins_input();
  filters::CodegenOptions o;
  o.class_name = "F";
  in.labels.state = {"phi_N", "phi_N", "phi_D"};
  EXPECT_NE(error_of([&] { filters::generate_filter_header(in, o); }).find("'phi_N' is used twice"),
            std::string::npos);
  in.labels.state = {"phi_N", "step", "phi_D"};
  EXPECT_NE(error_of([&] { filters::generate_filter_header(in, o); }).find("'step'"),
            std::string::npos);
  in.labels.state = {"phi N", "a", "b"};
  EXPECT_NE(error_of([&] { filters::generate_filter_header(in, o); }).find("not a C++ identifier"),
            std::string::npos);
  in.labels.state = {"a", "b"};
  EXPECT_NE(
      error_of([&] { filters::generate_filter_header(in, o); }).find("3 names expected, found 2"),
      std::string::npos);
}

TEST(CodegenCli, BadInputExitsWithStatus2AndWritesNothing) {
  const std::string dir = filtersynth::testing::scratch_path("codegen_cli");
  std::filesystem::remove_all(dir);
  const std::string cli = FS_CLI_PATH, res = generated("ins_result.json");
  auto o = testing::run_command(cli + " codegen " + res + " --class 9lives --out " + dir + " 2>&1");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("class name '9lives' is not a C++ identifier"), std::string::npos)
      << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir));
  // A result that is not solved.
  json j = io::read_json_file(res);
  j["usable"] = false, j["status"] = "iteration-limit";
  const std::string bad = filtersynth::testing::scratch_path("unsolved.json");
  std::ofstream(bad) << j.dump();
  o = testing::run_command(cli + " codegen " + bad + " --class F --out " + dir + " 2>&1");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("not usable (status 'iteration-limit')"), std::string::npos) << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/F.hpp"));
  // And a good one writes the header.
  o = testing::run_command(cli + " codegen " + res + " --class F --namespace a::b --out " + dir +
                           " 2>&1");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(read_text(dir + "/F.hpp").find("namespace b {"), std::string::npos);
}

// examples/deploy end to end: simulator CSV -> deploy (generated header only) -> estimates CSV,
// against the runtime filter on the same rows.
TEST(DeployExample, ReproducesTheRuntimeFilterFromACsv) {
  const std::string dir = filtersynth::testing::scratch_dir();
  const std::string meas = dir + "/meas.csv", est = dir + "/est.csv";
  auto o = testing::run_command(std::string(FS_INS_SIMULATE) +
                                " --scenario accel_x --duration 200 --out " + meas + " 2>&1");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  o = testing::run_command(std::string(FS_DEPLOY) + " " + meas + " " + est + " 2>&1");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("20000 steps, 0 rejected"), std::string::npos) << o.output;
  filters::AdftFilter f = runtime_filter(io::read_json_file(generated("ins_result.json")));
  std::ifstream m(meas), e(est);
  std::string lm, le;
  std::getline(m, lm), std::getline(e, le);
  double worst = 0.0;
  size_t rows = 0;
  while (std::getline(m, lm) && std::getline(e, le)) {
    std::vector<double> a, b;
    std::stringstream sa(lm), sb(le);
    for (std::string c; std::getline(sa, c, ',');) a.push_back(std::stod(c));
    for (std::string c; std::getline(sb, c, ',');) b.push_back(std::stod(c));
    f.step(Eigen::Vector3d(a[1], a[2], a[3]), 0.01);
    ASSERT_EQ(b.size(), 10u);
    for (int i = 0; i < 9; ++i) worst = std::max(worst, std::abs(b[size_t(i) + 1] - f.state()[i]));
    ++rows;
  }
  EXPECT_EQ(rows, 20000u);
  // deploy snaps time-stamp rounding to the nominal step, so both run at dt = 0.01 exactly.
  EXPECT_LE(worst, 1e-12);
  // A malformed CSV: a clear message naming the line, status 2.
  std::ofstream(dir + "/bad.csv") << "t,a,b,c\n0.01,1,2,3\n0.02,1,x,3\n";
  o = testing::run_command(std::string(FS_DEPLOY) + " " + dir + "/bad.csv 2>&1");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("bad.csv:3: column 3: a finite decimal number expected, 'x' found"),
            std::string::npos)
      << o.output;
}

}  // namespace
}  // namespace filtersynth
