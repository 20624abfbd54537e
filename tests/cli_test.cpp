// The `filtersynth` executable: exit statuses, one-line errors, and the JSON it writes.
#include "filtersynth/synthesis/sdpa.hpp"
#include "support/reference_solvers.hpp"
#include "support/sdp_examples.hpp"

#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using filtersynth::testing::run_command;
using ::testing::HasSubstr;

const std::string kCli = FILTERSYNTH_CLI_PATH;

std::string temp(const std::string& name) { return (fs::temp_directory_path() / ("filtersynth_cli_" + name)).string(); }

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
  for (const char* key : {"status", "objective", "x", "iterations", "seconds", "margins"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "solved");
  EXPECT_NEAR(j["objective"].get<double>(), *ex.optimum, 1e-7 * *ex.optimum);
  EXPECT_EQ(j["x"].size(), size_t(ex.program->layout().num_scalars));
  EXPECT_LT(j["margins"][0]["max_eigenvalue"].get<double>(), 0.0);
  fs::remove(file);
  fs::remove(json);
}

TEST(Cli, InfeasibleIsReportedAsInfeasible) {
  auto ex = filtersynth::testing::contradictory_bounds();
  const std::string file = temp("infeasible.dat-s");
  filtersynth::synthesis::write_sdpa_file(ex.program->canonicalize(), file);
  const auto out = run_command("'" + kCli + "' sdp '" + file + "'");
  EXPECT_EQ(out.exit_code, 0) << out.output;
  EXPECT_THAT(out.output, HasSubstr("status: infeasible"));
  fs::remove(file);
}

TEST(Cli, BadInputGivesOneLineAndNonZeroStatus) {
  const std::string file = temp("bad.dat-s"), json = temp("bad.json");
  std::ofstream(file) << "1\n1\n2\n1\n0 1 3 1 1.0\n";
  fs::remove(json);
  auto out = run_command("'" + kCli + "' sdp '" + file + "' --json '" + json + "'");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_THAT(out.output, HasSubstr("filtersynth: error: " + file + ":5: entry (3,1) of block 1: indices in 1..2 expected"));
  EXPECT_FALSE(fs::exists(json)) << "nothing may be written on error";
  out = run_command("'" + kCli + "' sdp /nonexistent.dat-s");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_THAT(out.output, HasSubstr("cannot open"));
  out = run_command("'" + kCli + "' frobnicate");
  EXPECT_NE(out.exit_code, 0);
  fs::remove(file);
}

}  // namespace
