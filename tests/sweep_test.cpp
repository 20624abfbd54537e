// `filtersynth sweep`: an MPI run equals the local run column by column, a sweep killed with
// SIGKILL and resumed equals an uninterrupted one, a failing point is recorded and the sweep goes
// on, plant families, and the checks made before any child starts.
#include "filtersynth/testing/reference_solvers.hpp"

#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using filtersynth::testing::run_command;
using ::testing::HasSubstr;

const std::string kCli = FILTERSYNTH_CLI_PATH;
const std::string kPlant = std::string(FS_SWEEP_DATA) + "/small.yaml";
const std::string kScalar = std::string(FS_SWEEP_DATA) + "/scalar.yaml";
const std::string kMpiexec = FS_MPIEXEC;  // empty: built without MPI
// 3 settings x 5 alphas x 4 lambdas = 60 points of the small plant.
const std::string kGrid =
    " --settings hinf,passive,dissipative:0.5 --alpha-min 0.2 --alpha-max 20 --alphas 5"
    " --lambda-min 0.01 --lambda-max 1 --lambdas 4";
constexpr size_t kPoints = 60;
// 2 x 5 x 3 = 30 points for the kill test, which runs the sweep twice.
const std::string kKillGrid =
    " --settings hinf,dissipative:0.5 --alpha-min 0.2 --alpha-max 20 --alphas 5"
    " --lambda-min 0.01 --lambda-max 1 --lambdas 3";
constexpr size_t kKillPoints = 30;

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

// A fresh directory for one test.
std::string scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("filtersynth_sweep_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

// Every column of two sweep.csv files equal except the timings (seconds, wall_seconds).
::testing::AssertionResult same_results(const std::string& a, const std::string& b) {
  const auto x = read_csv(a), y = read_csv(b);
  if (x.empty() || x.size() != y.size())
    return ::testing::AssertionFailure()
           << a << " has " << x.size() << " lines, " << b << " " << y.size();
  const std::vector<std::string>& header = x[0];
  for (size_t r = 0; r < x.size(); ++r) {
    if (x[r].size() != header.size() || y[r].size() != header.size())
      return ::testing::AssertionFailure()
             << "line " << r + 1 << ": " << header.size() << " cells expected";
    for (size_t c = 0; c < header.size(); ++c) {
      if (header[c] == "seconds" || header[c] == "wall_seconds") continue;
      if (x[r][c] != y[r][c])
        return ::testing::AssertionFailure() << "line " << r + 1 << ", column " << header[c]
                                             << ": '" << x[r][c] << "' vs '" << y[r][c] << "'";
    }
  }
  return ::testing::AssertionSuccess();
}

size_t journal_rows(const std::string& dir) {
  std::ifstream in(dir + "/journal.jsonl");
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) n += !line.empty();
  return n > 0 ? n - 1 : 0;
}

std::string sweep(const std::string& problem, const std::string& dir, const std::string& extra) {
  return quoted(kCli) + " sweep " + quoted(problem) + " --out " + quoted(dir) + extra;
}

TEST(Sweep, MpiRunMatchesTheLocalRunColumnByColumn) {
  if (kMpiexec.empty()) GTEST_SKIP() << "built without MPI";
  const std::string local = scratch("mpi_local"), mpi = scratch("mpi_mpi");
  const auto a = run_command(sweep(kPlant, local, kGrid + " --jobs 2"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b =
      run_command("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + quoted(kMpiexec) +
                  " --oversubscribe --bind-to none -np 3 " + sweep(kPlant, mpi, kGrid + " --mpi"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_THAT(b.output, HasSubstr("rank 0 per point"));
  EXPECT_EQ(read_csv(local + "/sweep.csv").size(), kPoints + 1);
  EXPECT_TRUE(same_results(local + "/sweep.csv", mpi + "/sweep.csv"));
  EXPECT_EQ(slurp(local + "/gamma_vs_alpha.dat"), slurp(mpi + "/gamma_vs_alpha.dat"));
  auto points = [](const std::string& dir) {
    nlohmann::json j = nlohmann::json::parse(slurp(dir + "/sweep.json"));
    for (auto& p : j["points"]) p.erase("seconds"), p.erase("wall_seconds");
    return j;
  };
  EXPECT_EQ(points(local), points(mpi));
  size_t usable = 0;
  for (const auto& row : read_csv(local + "/sweep.csv")) usable += row[6] == "1";
  EXPECT_GT(usable, kPoints / 3) << "the comparison should cover solved points";
  fs::remove_all(local), fs::remove_all(mpi);
}

// Starts a sweep in a process group of its own, SIGKILLs the whole group once half of the
// points are in the journal, adds a torn line as a kill during a write would leave, resumes.
TEST(Sweep, ResumeAfterSigkillEqualsAnUninterruptedRun) {
  const std::string whole = scratch("kill_whole"), killed = scratch("kill_killed");
  const auto ref = run_command(sweep(kPlant, whole, kKillGrid + " --jobs 2"));
  ASSERT_EQ(ref.exit_code, 0) << ref.output;

  const std::vector<std::string> args = {
      "sh", "-c", "exec " + sweep(kPlant, killed, kKillGrid + " --jobs 2") + " >/dev/null 2>&1"};
  std::vector<char*> argv;
  for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, &attr, argv.data(), environ), 0);
  posix_spawnattr_destroy(&attr);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (journal_rows(killed) < kKillPoints / 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(-pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const size_t before = journal_rows(killed);
  ASSERT_GE(before, kKillPoints / 2);
  ASSERT_LT(before, kKillPoints) << "the kill came too late to test anything";
  std::ofstream(killed + "/journal.jsonl", std::ios::app) << "{\"index\": 7, \"status\": \"sol";

  const auto res = run_command(quoted(kCli) + " sweep --resume " + quoted(killed) + " --jobs 2");
  ASSERT_EQ(res.exit_code, 0) << res.output;
  EXPECT_THAT(res.output, HasSubstr("cut a torn last line"));
  EXPECT_THAT(res.output, HasSubstr(std::to_string(kKillPoints - before) + " solved in this run"));
  EXPECT_TRUE(same_results(whole + "/sweep.csv", killed + "/sweep.csv"));
  // Each point once in the journal: none lost, none solved twice.
  std::ifstream in(killed + "/journal.jsonl");
  std::string line;
  std::getline(in, line);
  std::set<size_t> seen;
  size_t lines = 0;
  while (std::getline(in, line))
    seen.insert(nlohmann::json::parse(line)["index"].get<size_t>()), ++lines;
  EXPECT_EQ(lines, kKillPoints);
  EXPECT_EQ(seen.size(), kKillPoints);
  fs::remove_all(whole), fs::remove_all(killed);
}

// A child that crashes (a wrapper kills itself with SIGSEGV for one point): the point is
// recorded with the reason, the other points are solved, sweep.csv has every row.
TEST(Sweep, AFailingPointIsRecordedAndTheSweepGoesOn) {
  const std::string dir = scratch("fail"), wrapper = dir + "/child.sh";
  std::ofstream(wrapper)
      << "#!/bin/sh\ncase \" $* \" in *\" --setting passive \"*\" --alpha 0.5 \"*)\n"
      << "  echo 'simulated crash' >&2; kill -SEGV $$;;\nesac\nexec " << quoted(kCli)
      << " \"$@\"\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  const auto out = run_command("FILTERSYNTH_SWEEP_CHILD=" + quoted(wrapper) + " " +
                               sweep(kPlant, dir + "/out",
                                     " --settings hinf,passive --alpha-min 0.5 --alpha-max 5 "
                                     "--alphas 2 --lambdas 1 --jobs 2"));
  ASSERT_EQ(out.exit_code, 0) << out.output;
  EXPECT_THAT(out.output, HasSubstr("4 of 4 points finished"));
  EXPECT_THAT(out.output, HasSubstr("1 without a result"));
  const auto csv = read_csv(dir + "/out/sweep.csv");
  ASSERT_EQ(csv.size(), 5u);
  EXPECT_EQ(csv[3][1], "passive");
  EXPECT_EQ(csv[3][5], "no-result");
  EXPECT_THAT(csv[3].back(), HasSubstr("simulated crash"));
  EXPECT_THAT(csv[3].back(), HasSubstr("signal 11"));
  for (size_t r : {1u, 2u, 4u}) EXPECT_NE(csv[r][5], "no-result") << csv[r].back();
  fs::remove_all(dir);
}

TEST(Sweep, InvalidInputIsRefusedBeforeAnythingIsWritten) {
  const std::string dir = scratch("invalid"), bad = dir + "/bad.yaml", out = dir + "/out";
  std::ofstream(bad) << "plant: {A: [[1, 2], [3]], C: [[1, 0]], Cd: [[1, 0]]}\n";
  auto r = run_command(sweep(bad, out, " --alphas 2 --lambdas 1"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("plant.A"));
  EXPECT_FALSE(fs::exists(out));
  r = run_command(quoted(kCli) + " sweep --resume " + quoted(out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no sweep journal"));
  // A finished sweep: a second fresh run into it, a different grid and a changed problem are
  // refused.
  const std::string plant = dir + "/plant.yaml";
  fs::copy_file(kPlant, plant);
  r = run_command(sweep(plant, out, " --settings hinf --alphas 1 --lambdas 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(sweep(plant, out, " --settings hinf --alphas 1 --lambdas 1"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--resume"));
  r = run_command(
      sweep(plant, out, " --settings hinf --alphas 2 --lambdas 1 --resume " + quoted(out)));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("belongs to another sweep: its alphas differs"));
  std::ofstream(plant, std::ios::app) << "# edited\n";
  r = run_command(quoted(kCli) + " sweep --resume " + quoted(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("changed since the sweep started"));
  fs::remove_all(dir);
}

TEST(Sweep, PlantFamiliesAreTaggedAndPlotted) {
  const std::string dir = scratch("family"), file = dir + "/family.yaml";
  std::ofstream(file) << "sweep:\n  plants:\n    - {problem: " << kPlant << ", name: nominal}\n"
                      << "  families:\n    - problem: " << kPlant << "\n      constants:\n"
                      << "        a: {from: 0.3, to: 0.9, count: 2}\n";
  const auto out =
      run_command(sweep(file, dir + "/out", " --settings hinf --alphas 2 --lambdas 1 --jobs 2"));
  ASSERT_EQ(out.exit_code, 0) << out.output;
  const auto csv = read_csv(dir + "/out/sweep.csv");
  ASSERT_EQ(csv.size(), 7u);
  EXPECT_EQ(csv[1][0], "nominal");
  EXPECT_EQ(csv[3][0], "small[a=0.3]");
  EXPECT_EQ(csv[5][0], "small[a=0.9]");
  EXPECT_THAT(slurp(dir + "/out/plants/p1.yaml"), HasSubstr("a: 0.29999999999999999"));
  EXPECT_TRUE(fs::exists(dir + "/out/best_gamma.dat"));
  EXPECT_NE(csv[1][7], csv[5][7]) << "a different plant gives a different gamma";
  std::ofstream(file) << "sweep:\n  families:\n    - problem: " << kPlant
                      << "\n      constants: {nope: [1, 2]}\n";
  const auto bad = run_command(sweep(file, dir + "/bad", " --alphas 1 --lambdas 1"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("constants.nope: not defined"));
  EXPECT_FALSE(fs::exists(dir + "/bad"));
  fs::remove_all(dir);
}

// The dissipativity level of tests/sweep/scalar.yaml's error system for the gain l, by the
// frequency-domain inequality (KYP lemma: for a stable system the strict LMI's infimum of gamma
// equals it), computed here independently of the LMI code: e' = -k e + [1, -2 l] d, k = 1 + l,
// z_d = -e, so G(jw) = g(w) [1, -2 l] with g = -1 / (jw + k), and Definition 4 with Q = -theta,
// S = (1 - theta) [1 0], R - gamma I = gamma I needs
//   gamma I > theta G*G - (1 - theta) (G* S0 + S0' G)   for every w.
// The largest eigenvalue of that Hermitian 2x2 matrix, maximised over w = k tan(phi) on a grid
// of phi in [0, pi/2).
double scalar_level(double l, double theta) {
  const double k = 1 + l, v[2] = {1, -2 * l};
  double worst = -INFINITY;
  for (int i = 0; i < 4000; ++i) {
    const double w = k * std::tan(i * M_PI / 2 / 4000);
    const std::complex<double> g = -1.0 / std::complex<double>(k, w);
    const std::complex<double> G[2] = {g * v[0], g * v[1]};
    std::complex<double> M[2][2];
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) M[r][c] = theta * std::conj(G[r]) * G[c];
    for (int r = 0; r < 2; ++r) {
      M[r][0] -= (1 - theta) * std::conj(G[r]);
      M[0][r] -= (1 - theta) * G[r];
    }
    const double a = M[0][0].real(), d = M[1][1].real();
    worst = std::max(worst, (a + d) / 2 + std::hypot((a - d) / 2, std::abs(M[0][1])));
  }
  return worst;
}

// min over stabilising l (> -1) of scalar_level: a coarse scan, then golden-section search.
double scalar_min_level(double theta) {
  double best = INFINITY, l0 = 0;
  for (double l = -0.9; l <= 5; l += 0.05)
    if (const double v = scalar_level(l, theta); v < best) best = v, l0 = l;
  double a = l0 - 0.05, b = l0 + 0.05;
  const double r = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 60; ++i) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (scalar_level(c, theta) < scalar_level(d, theta))
      b = d;
    else
      a = c;
  }
  return scalar_level((a + b) / 2, theta);
}

// The sweep minimises gamma by default, and on tests/sweep/scalar.yaml its three settings reach
// the optima known in closed form. Golden values, derived by hand from the frequency-domain
// inequality above (the worst frequency is w = 0 for every setting):
//  - hinf: gamma = max_w |G|^2 = (1 + 4 l^2) / (1 + l)^2, minimal at l = 1/4: gamma = 4/5;
//  - passive: gamma (gamma - 2/k) >= 4 l^2 / k^2 at w = 0, so gamma = (1 + sqrt(1 + 4 l^2)) /
//    (1 + l), minimal at l = 2/3 (sqrt(1 + 16/9) = 5/3): gamma = 8/5;
//  - dissipative(0.5): 6/5 at l = 3/7 (lambda_max of [[0.945, -0.51], [-0.51, 0.18]]), which
//    is the chord (4/5 + 8/5) / 2: LMI (29) is jointly affine in the variables and theta, so the
//    optimum is convex in theta and at most the chord; here it is the chord.
// scalar_min_level recomputes all three by brute force, as a check of the hand derivation.
TEST(Sweep, MinimisedGammaMatchesTheClosedForms) {
  const double golden[3] = {0.8, 1.6, 1.2}, thetas[3] = {1, 0, 0.5};
  for (int s = 0; s < 3; ++s)
    EXPECT_NEAR(scalar_min_level(thetas[s]), golden[s], 1e-6) << "theta " << thetas[s];
  const std::string dir = scratch("closed_form");
  const std::string grid =
      " --settings hinf,passive,dissipative:0.5 --alpha-min 0.01 --alpha-max 0.01 --alphas 1"
      " --lambdas 1 --jobs 2";
  auto r = run_command(sweep(kScalar, dir + "/gamma", grid));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto csv = read_csv(dir + "/gamma/sweep.csv");
  ASSERT_EQ(csv.size(), 4u);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(csv[s + 1][6], "1") << "usable: " << csv[s + 1].back();
    EXPECT_NEAR(std::stod(csv[s + 1][7]), golden[s], 2e-3 * golden[s]) << csv[s + 1][1];
  }
  EXPECT_THAT(slurp(dir + "/gamma/sweep.json"), HasSubstr("\"objective\": \"gamma\""));
  // --objective file keeps the file's objective (the guaranteed cost): gamma is then not
  // minimised, and comes out above the optimum.
  r = run_command(sweep(kScalar, dir + "/file", grid + " --objective file"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  csv = read_csv(dir + "/file/sweep.csv");
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_GT(std::stod(csv[1][7]), 1.01 * golden[0]);
  // A wrong value: one line naming the option, status 2, nothing written.
  r = run_command(sweep(kScalar, dir + "/bad", " --objective cost"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--objective"));
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
  fs::remove_all(dir);
}

}  // namespace
