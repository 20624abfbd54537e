// filtersynth's Ipopt log-det back-end against CSDP, SDPA and DSDP on the same SDPA files, in one
// run on this machine: per-problem wall times, the ratio to the fastest peer and the objective
// differences. The set: LMIs shaped like Theorem 1 (random plants, augmented state n = 4..32,
// H-infinity preset, alpha = 1, lambda = 1, objective gamma + X0'P1 X0 with X0 = ones: min gamma
// alone has its infimum 0 at infinite gain, which no solver attains), plus any .dat-s files
// given as arguments.
//
// Usage: sdp_benchmark [--sizes 4,8,16,24,32] [--time-limit SECONDS] [--out DIR] [FILE.dat-s ...]

#include "filtersynth/synthesis/ipopt_logdet_solver.hpp"
#include "filtersynth/synthesis/sdpa.hpp"
#include "support/reference_solvers.hpp"
#include "thm1_shaped.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace filtersynth;

int main(int argc, char** argv) {
  std::vector<int> sizes{4, 8, 16, 24, 32};
  std::string out = (fs::temp_directory_path() / "filtersynth_bench").string();
  std::vector<std::string> files;
  double time_limit = 300.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string tok; std::getline(ss, tok, ',');) sizes.push_back(std::stoi(tok));
    } else if (!std::strcmp(argv[i], "--time-limit") && i + 1 < argc) {
      time_limit = std::stod(argv[++i]);
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else {
      files.push_back(argv[i]);
    }
  }
  fs::create_directories(out);
  for (int n : sizes) {
    auto t1 = synthesis::build_theorem1(benchmarks::random_theorem1_plant(n, 1000u + unsigned(n)), 1.0, 1.0, 1.0);
    const synthesis::Matrix x0 = synthesis::Matrix::Ones(n, 1);
    t1->program.minimize(synthesis::Expr(t1->gamma) + synthesis::Matrix(x0.transpose()) * t1->P1 * x0);
    const std::string f = out + "/thm1_n" + std::to_string(n) + ".dat-s";
    synthesis::write_sdpa_file(t1->program.canonicalize(), f);
    files.push_back(f);
  }
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    return fs::file_size(a) < fs::file_size(b);
  });
  std::printf("%-22s %6s %6s | %10s %10s %10s %10s | %8s | %-18s %10s\n", "problem", "vars", "rows", "filtersynth", "csdp", "sdpa",
              "dsdp", "ratio", "status", "max|dobj|");
  std::vector<double> ratios;
  for (const auto& f : files) {
    const synthesis::SdpProblem p = synthesis::read_sdpa_file(f);
    int rows = 0;
    for (const auto& b : p.blocks) rows += b.size;
    synthesis::IpoptLogDetSolver::Options o;
    o.time_limit = time_limit;
    const synthesis::SdpResult r = synthesis::IpoptLogDetSolver(o).solve(p);
    const testing::ReferenceAnswer refs[3] = {testing::run_csdp(f), testing::run_sdpa(f), testing::run_dsdp(f)};
    double fastest = std::numeric_limits<double>::infinity(), dobj = 0.0;
    for (const auto& a : refs) {
      if (a.status != testing::ReferenceAnswer::Status::kOptimal) continue;
      fastest = std::min(fastest, a.seconds);
      if (r.is_success()) dobj = std::max(dobj, std::abs(a.objective - r.objective) / std::max(1.0, std::abs(a.objective)));
    }
    auto cell = [](const testing::ReferenceAnswer& a) {
      char buf[32];
      if (a.status == testing::ReferenceAnswer::Status::kOptimal) std::snprintf(buf, sizeof buf, "%10.3f", a.seconds);
      else std::snprintf(buf, sizeof buf, "%10s", "fail");
      return std::string(buf);
    };
    const double ratio = r.seconds / fastest;
    if (std::isfinite(ratio)) ratios.push_back(ratio);
    std::printf("%-22s %6d %6d | %10.3f %s %s %s | %8.2f | %-18s %10.2e\n", fs::path(f).filename().string().c_str(),
                p.num_variables(), rows, r.seconds, cell(refs[0]).c_str(), cell(refs[1]).c_str(), cell(refs[2]).c_str(), ratio,
                synthesis::to_string(r.status).c_str(), dobj);
  }
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    const double median = ratios.size() % 2 ? ratios[ratios.size() / 2]
                                             : 0.5 * (ratios[ratios.size() / 2 - 1] + ratios[ratios.size() / 2]);
    std::printf("median time ratio filtersynth / fastest of (csdp, sdpa, dsdp): %.2f over %zu problems\n", median, ratios.size());
  }
  std::printf("(times are wall seconds of whole solver runs, the peers as command-line programs reading the same file;\n"
              " ratio = filtersynth / fastest peer that reported an optimum; max|dobj| = largest relative objective difference)\n");
  return 0;
}
