// The `filtersynth` executable: exit statuses, one-line errors, and the JSON it writes.
#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/testing/reference_solvers.hpp"
#include "filtersynth/testing/scratch.hpp"
#include "filtersynth/testing/sdp_examples.hpp"
#include "filtersynth/theorem1/design.hpp"

#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using filtersynth::testing::run_command;
using ::testing::HasSubstr;

const std::string kCli = FILTERSYNTH_CLI_PATH;

std::string temp(const std::string& name) {
  return filtersynth::testing::scratch_path(name);
}

TEST(Cli, SdpSolvesAndWritesJson) {
  auto ex = filtersynth::testing::second_order_hinf(0.1, 2.0);
  const std::string file = temp("brl.dat-s"), json = temp("brl.json");
  filtersynth::synthesis::write_sdpa_file(ex.program->canonicalize(), file);
  fs::remove(json);
  const auto out = run_command("'" + kCli + "' sdp '" + file + "' --json '" + json + "'");
  ASSERT_EQ(out.exit_code, 0) << out.output;
  EXPECT_THAT(out.output, HasSubstr("status: solved"));
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"status", "objective", "x", "iterations", "seconds", "margins"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "solved");
  EXPECT_NEAR(j["objective"].get<double>(), *ex.optimum, 1e-7 * *ex.optimum);
  EXPECT_EQ(j["x"].size(), size_t(ex.program->layout().num_scalars));
  EXPECT_LT(j["margins"][0]["max_eigenvalue"].get<double>(), 0.0);
  fs::remove(file);
  fs::remove(json);
}

// --no-endgame: the barrier path alone; the history has no primal-dual record (t = 0), the default
// run has one, and both reach the closed-form H-infinity norm.
TEST(Cli, NoEndgameRunsTheBarrierPathAlone) {
  auto ex = filtersynth::testing::second_order_hinf(0.1, 2.0);
  const std::string file = temp("brl_ne.dat-s"), json = temp("brl_ne.json");
  filtersynth::synthesis::write_sdpa_file(ex.program->canonicalize(), file);
  for (const bool endgame : {true, false}) {
    SCOPED_TRACE(endgame ? "default" : "--no-endgame");
    fs::remove(json);
    const auto out = run_command("'" + kCli + "' sdp '" + file + "' --json '" + json + "'" +
                                 (endgame ? "" : " --no-endgame"));
    ASSERT_EQ(out.exit_code, 0) << out.output;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_NEAR(j["objective"].get<double>(), *ex.optimum, 1e-7 * *ex.optimum);
    bool pd_record = false;
    for (const auto& h : j["history"]) pd_record = pd_record || h["t"].get<double>() == 0.0;
    EXPECT_EQ(pd_record, endgame);
  }
  fs::remove(file);
  fs::remove(json);
}

TEST(Cli, InfeasibleIsReportedAsInfeasible) {
  auto ex = filtersynth::testing::contradictory_bounds();
  const std::string file = temp("infeasible.dat-s");
  filtersynth::synthesis::write_sdpa_file(ex.program->canonicalize(), file);
  const auto out = run_command("'" + kCli + "' sdp '" + file + "'");
  EXPECT_EQ(out.exit_code, 1) << out.output;
  EXPECT_THAT(out.output, HasSubstr("status: infeasible"));
  fs::remove(file);
}

TEST(Cli, BadInputGivesOneLineAndNonZeroStatus) {
  const std::string file = temp("bad.dat-s"), json = temp("bad.json");
  std::ofstream(file) << "1\n1\n2\n1\n0 1 3 1 1.0\n";
  fs::remove(json);
  auto out = run_command("'" + kCli + "' sdp '" + file + "' --json '" + json + "'");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_THAT(out.output, HasSubstr("filtersynth: error: " + file +
                                    ":5: row index of block 1: an integer in 1..2 expected, "
                                    "'3' found"));
  EXPECT_FALSE(fs::exists(json)) << "nothing may be written on error";
  out = run_command("'" + kCli + "' sdp /nonexistent.dat-s");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_THAT(out.output, HasSubstr("cannot open"));
  out = run_command("'" + kCli + "' frobnicate");
  EXPECT_NE(out.exit_code, 0);
  fs::remove(file);
}

}  // namespace

// ---- synth / export-sdpa / certify on a small YAML problem (the plant of design_test).
namespace {

const char* kSmallProblem = R"YAML(
constants:
  a: 0.5
plant:
  A: [[-a, 1], [-1, -0.2]]
  G: [[0.1], [0]]
  B: [[0], [1]]
  C: {identity: 2}
  H: [[0], [0.1]]
  D: [[1], [0]]
  W: [[-0.1]]
  E: [[0.1]]
  B1: [[0.2], [0.1]]
  D1: [[0.05], [0.05]]
  Bf: [[1], [0]]
  Df: [[0], [1]]
  U1: [[0.5, 0]]
  U2: [[0, 0.5]]
  Cd: [[1, 1, 0, 0]]
  C2: [[0.1, 0.1, 0.1, 0.1]]
  X0: [0.1, 0.1, 0.1, 0.1]
supply: {setting: hinf}
tuning: {alpha: 0.5, lambda1: 1, lambda2: 1}
objective: {type: weighted}
nonlinearity:
  g: ["0.5*sin(x1)"]
  h: ["0.5*sin(x2)"]
  region: [1, 1]
)YAML";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string p = temp(name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(Cli, SynthWritesASelfContainedResultThatCertifies) {
  const std::string yaml = write_temp("small.yaml", kSmallProblem), json = temp("small.json");
  fs::remove(json);
  const auto out = run_command("'" + kCli + "' synth '" + yaml + "' --json '" + json + "'");
  ASSERT_EQ(out.exit_code, 0) << out.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"status", "gamma", "objective", "setting", "alpha", "lambda1", "lambda2",
                          "Lbar", "P1", "P2", "R1", "matrices", "certificates"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key :
       {"Abar", "Cbar", "Bbar1", "Dbar1", "Gbar", "H", "U1", "U2", "Cd", "C2", "X0"})
    EXPECT_TRUE(j["matrices"].contains(key)) << key;
  EXPECT_EQ(j["Lbar"].size(), 4u);  // rows: N = 2 + 1 + 1
  EXPECT_TRUE(j["certificates"]["passed"].get<bool>());
  // |0.5 sin a - 0.5 sin b| <= 0.5 |a - b|: the Lipschitz sampling check must pass.
  EXPECT_TRUE(j["certificates"]["lipschitz"]["passed"].get<bool>());
  const auto cert = run_command("'" + kCli + "' certify '" + json + "'");
  EXPECT_EQ(cert.exit_code, 0) << cert.output;
  EXPECT_THAT(cert.output, HasSubstr("certificates: passed"));

  // Tampering with the gain must be caught by certify (a destabilising gain).
  nlohmann::json bad = j;
  for (auto& row : bad["Lbar"])
    for (auto& v : row) v = -10.0 * v.get<double>() - 5.0;
  const std::string badp = temp("small_bad.json");
  std::ofstream(badp) << bad.dump();
  const auto cert2 = run_command("'" + kCli + "' certify '" + badp + "'");
  EXPECT_EQ(cert2.exit_code, 1) << cert2.output;
  EXPECT_THAT(cert2.output, HasSubstr("certificates: FAILED"));

  const std::string sdpa = temp("small.dat-s");
  const auto ex = run_command("'" + kCli + "' export-sdpa '" + yaml + "' '" + sdpa + "'");
  EXPECT_EQ(ex.exit_code, 0) << ex.output;
  EXPECT_NO_THROW(filtersynth::synthesis::read_sdpa_file(sdpa));
  for (const auto& p : {yaml, json, badp, sdpa}) fs::remove(p);
}

// export-sdpa takes synth's overrides, so that a peer solver gets the SDP synth solves with the
// same flags. The expected file is built in-process from the problem file with the options set
// by hand (objective gamma, alpha 2, the hinf setting), so the test checks the command's
// plumbing, not the builder; with objective gamma the cost vector is gamma's unit vector.
TEST(Cli, ExportSdpaAppliesSynthsOverrides) {
  using namespace filtersynth::synthesis;
  const std::string yaml = write_temp("small_export.yaml", kSmallProblem);
  const std::string sdpa = temp("small_export.dat-s"), plain = temp("small_plain.dat-s");
  const auto ex = run_command("'" + kCli + "' export-sdpa '" + yaml + "' '" + sdpa +
                              "' --objective gamma --alpha 2 --setting hinf");
  ASSERT_EQ(ex.exit_code, 0) << ex.output;
  ProblemFile pf = read_problem_file(yaml);
  pf.options.objective = Objective::kGamma, pf.options.alpha = 2.0;
  std::ostringstream expected;
  write_sdpa(build_design_program(augment(pf.plant), pf.options).theorem->program.canonicalize(),
             expected);
  std::ifstream in(sdpa);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, expected.str());
  const SdpProblem p = read_sdpa_file(sdpa);
  EXPECT_EQ((p.c.array() != 0.0).count(), 1) << "min gamma: one variable carries the cost";
  EXPECT_DOUBLE_EQ(p.c.cwiseAbs().maxCoeff(), 1.0);
  ASSERT_EQ(run_command("'" + kCli + "' export-sdpa '" + yaml + "' '" + plain + "'").exit_code, 0);
  std::ifstream in2(plain);
  const std::string text2((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_NE(text2, text) << "the file's own objective (weighted) and alpha differ";
  const auto bad = run_command("'" + kCli + "' export-sdpa '" + yaml + "' '" + temp("bad.dat-s") +
                               "' --objective h2");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("has no h2 channel"));
  EXPECT_FALSE(fs::exists(temp("bad.dat-s"))) << "nothing half-written";
  for (const auto& f : {yaml, sdpa, plain}) fs::remove(f);
}

TEST(Cli, BadProblemFilesNameTheEntry) {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"plant: {A: [[1, 2], [3]], C: [[1, 0]], Cd: [[1, 0]]}",
       "plant.A: row 2 has 1 entries, 2 expected"},
      {"plant: {A: [[1]], C: [[1]], Cd: [[1]]}\nsupply: {setting: passivity}", "supply"},
      {"plant: {A: [[foo]], C: [[1]], Cd: [[1]]}", "a known name"},
      {"plant: {A: [[1/0]], C: [[1]], Cd: [[1]]}", "a finite value expected"},
      {"plant: {A: [[1]], C: [[1, 2]], Cd: [[1]]}", "C must be 1x1, found 1x2"},
      {"plant: {A: [[1]], C: [[1]], Cd: [[1]]}\ntuning: {alpha: -1}", "alpha"},
      {"plantt: {}", "unknown key"},
      {"plant: [", "valid YAML expected"},
  };
  for (const auto& c : cases) {
    const std::string yaml = write_temp("bad.yaml", c.text), json = temp("bad.json");
    fs::remove(json);
    const auto out = run_command("'" + kCli + "' synth '" + yaml + "' --json '" + json + "'");
    EXPECT_EQ(out.exit_code, 2) << c.text << "\n" << out.output;
    EXPECT_THAT(out.output, HasSubstr(c.expect)) << c.text;
    EXPECT_FALSE(fs::exists(json)) << "nothing half-written";
    fs::remove(yaml);
  }
}
