// filtersynth's Ipopt log-det back-end against CSDP, SDPA and DSDP on the same SDPA files, in one
// run on this machine: per-problem wall times, the ratio to the fastest peer and the objective
// differences. Two families:
//   thm1_n*     LMIs shaped like Theorem 1 (random plants, augmented state n = 4..32, H-infinity
//               preset, alpha = 1, lambda = 1, objective gamma + X0'P1 X0 with X0 = ones: min gamma
//               alone has its infimum 0 at infinite gain, which no solver attains);
//   random_sdp_* dense random SDPs with strictly feasible primal and dual (tests/support), m
//               variables in one N x N block: the well-posed case;
// plus any .dat-s files given as arguments. The column "barrier" is filtersynth with the
// primal-dual endgame switched off (the barrier path alone), measured in the same run.
//
// Usage: sdp_benchmark [--sizes 4,8,16,24,32] [--random 20x20,50x30,100x40,200x60]
//                      [--time-limit SECONDS] [--out DIR] [FILE.dat-s ...]

#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/solvers/csdp_solver.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/reference_solvers.hpp"
#include "filtersynth/testing/sdp_examples.hpp"
#include "filtersynth/testing/thm1_shaped.hpp"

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
  std::vector<std::pair<int, int>> randoms{{20, 20}, {50, 30}, {100, 40}, {200, 60}};
  std::string out = (fs::temp_directory_path() / "filtersynth_bench").string();
  std::vector<std::string> files;
  double time_limit = 300.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string tok; std::getline(ss, tok, ',');) sizes.push_back(std::stoi(tok));
    } else if (!std::strcmp(argv[i], "--random") && i + 1 < argc) {
      randoms.clear();
      std::stringstream ss(argv[++i]);
      for (std::string tok; std::getline(ss, tok, ',');) {
        const size_t x = tok.find('x');
        if (x == std::string::npos) {
          std::fprintf(stderr, "--random: MxN pairs expected (e.g. 50x30), '%s' given\n",
                       tok.c_str());
          return 2;
        }
        randoms.emplace_back(std::stoi(tok.substr(0, x)), std::stoi(tok.substr(x + 1)));
      }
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
    auto t1 = synthesis::build_theorem1(benchmarks::random_theorem1_plant(n, 1000u + unsigned(n)),
                                        1.0, 1.0, 1.0);
    const synthesis::Matrix x0 = synthesis::Matrix::Ones(n, 1);
    t1->program.minimize(synthesis::Expr(t1->gamma) +
                         synthesis::Matrix(x0.transpose()) * t1->P1 * x0);
    const std::string f = out + "/thm1_n" + std::to_string(n) + ".dat-s";
    synthesis::write_sdpa_file(t1->program.canonicalize(), f);
    files.push_back(f);
  }
  for (const auto& [m, N] : randoms) {
    const auto ex = testing::random_sdp(m, N, 7u);
    const std::string f = out + "/" + ex.name + ".dat-s";
    synthesis::write_sdpa_file(ex.program->canonicalize(), f);
    files.push_back(f);
  }
  std::printf("%-22s %6s %6s | %10s %10s | %10s %10s %10s | %8s | %-18s %10s\n", "problem", "vars",
              "rows", "filtersynth", "barrier", "csdp", "sdpa", "dsdp", "ratio", "status",
              "max|dobj|");
  std::vector<std::pair<std::string, double>> family_ratios;  // (family, ratio) per problem
  for (const auto& f : files) {
    const synthesis::SdpProblem p = synthesis::read_sdpa_file(f);
    int rows = 0;
    for (const auto& b : p.blocks) rows += b.size;
    synthesis::IpoptLogDetSolver::Options o;
    o.time_limit = time_limit;
    const synthesis::SdpResult r = synthesis::IpoptLogDetSolver(o).solve(p);
    synthesis::IpoptLogDetSolver::Options ob = o;
    ob.primal_dual_endgame = false;
    const synthesis::SdpResult rb = synthesis::IpoptLogDetSolver(ob).solve(p);
    const synthesis::SdpResult rc = synthesis::CsdpSolver().solve(p);  // CSDP as a library
    const testing::ReferenceAnswer refs[3] = {testing::run_csdp(f), testing::run_sdpa(f),
                                              testing::run_dsdp(f)};
    double fastest = std::numeric_limits<double>::infinity(), dobj = 0.0;
    for (const auto& a : refs) {
      if (a.status != testing::ReferenceAnswer::Status::kOptimal) continue;
      fastest = std::min(fastest, a.seconds);
      if (r.is_success())
        dobj = std::max(dobj,
                        std::abs(a.objective - r.objective) / std::max(1.0, std::abs(a.objective)));
    }
    auto cell = [](const testing::ReferenceAnswer& a) {
      char buf[32];
      if (a.status == testing::ReferenceAnswer::Status::kOptimal)
        std::snprintf(buf, sizeof buf, "%10.3f", a.seconds);
      else
        std::snprintf(buf, sizeof buf, "%10s", "fail");
      return std::string(buf);
    };
    const double ratio = r.seconds / fastest;
    const std::string name = fs::path(f).filename().string();
    if (std::isfinite(ratio)) {
      family_ratios.emplace_back(name.rfind("thm1_", 0) == 0        ? "thm1"
                                 : name.rfind("random_sdp", 0) == 0 ? "random"
                                                                    : "files",
                                 ratio);
    }
    std::printf("%-22s %6d %6d | %10.3f %10.3f | %s %s %s | %8.2f | %-18s %10.2e\n", name.c_str(),
                p.num_variables(), rows, r.seconds, rb.seconds, cell(refs[0]).c_str(),
                cell(refs[1]).c_str(), cell(refs[2]).c_str(), ratio,
                synthesis::to_string(r.status).c_str(), dobj);
    std::printf(
        "%-22s %6s %6s   (barrier alone: %s, %d iterations; with endgame: %d iterations;"
        " --solver csdp: %s in %.3f s, objective %.10e)\n",
        "", "", "", synthesis::to_string(rb.status).c_str(), rb.iterations, r.iterations,
        synthesis::to_string(rc.status).c_str(), rc.seconds, rc.objective);
  }
  auto median_of = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::vector<double> ratios;
  for (const auto& fr : family_ratios) ratios.push_back(fr.second);
  for (const char* fam : {"thm1", "random", "files"}) {
    std::vector<double> v;
    for (const auto& [f, x] : family_ratios)
      if (f == fam) v.push_back(x);
    if (!v.empty())
      std::printf("median time ratio on %s: %.2f over %zu problems\n", fam, median_of(v), v.size());
  }
  if (!ratios.empty()) {
    const double median = median_of(ratios);
    std::printf(
        "median time ratio filtersynth / fastest of (csdp, sdpa, dsdp): %.2f over %zu problems\n",
        median, ratios.size());
  }
  std::printf(
      "(times are wall seconds of whole solver runs, the peers as command-line programs reading "
      "the same file;\n"
      " ratio = filtersynth / fastest peer that reported an optimum; max|dobj| = largest relative "
      "objective difference)\n");
  return 0;
}
