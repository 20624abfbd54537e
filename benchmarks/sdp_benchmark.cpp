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
// Usage: sdp_benchmark [--sizes 4,8,16,24,32] [--plants 3] [--random 20x20,50x30,100x40,200x60]
//                      [--time-limit SECONDS] [--no-barrier] [--out DIR] [FILE.dat-s ...]
// --plants K: K random plants per size (seeds 1000 + n + 97 k); --no-barrier skips the
// barrier-only column (a second full solve per problem).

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

namespace {

struct BenchOptions {
  std::vector<int> sizes{4, 8, 16, 24, 32};
  int plants = 3;
  std::vector<std::pair<int, int>> randoms{{20, 20}, {50, 30}, {100, 40}, {200, 60}};
  std::string out = (fs::temp_directory_path() / "filtersynth_bench").string();
  std::vector<std::string> files;
  double time_limit = 300.0;
  bool barrier = true;
  bool help = false;  ///< --help was given (usage printed)
};

constexpr const char* kUsage =
    "usage: sdp_benchmark [--sizes 4,8,16,24,32] [--plants 3] [--random 20x20,50x30,...]\n"
    "                     [--time-limit SECONDS] [--no-barrier] [--out DIR] [FILE.dat-s ...]\n";

// The whole of `text` as a number (convert: std::stoi or std::stod with its end position) that
// `ok` accepts, or std::invalid_argument naming the option, what was expected and what was found.
template <class Convert, class Accept>
auto whole_number(const std::string& option, const std::string& text, const char* expected,
                  Convert convert, Accept ok) {
  size_t used = 0;
  decltype(convert(text, &used)) v{};
  try {
    v = convert(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !ok(v))
    throw std::invalid_argument(option + ": " + expected + " expected, '" + text + "' given");
  return v;
}

int positive_int(const std::string& option, const std::string& text) {
  return whole_number(
      option, text, "a positive integer",
      [](const std::string& t, size_t* used) { return std::stoi(t, used); },
      [](int v) { return v >= 1; });
}

double positive_seconds(const std::string& option, const std::string& text) {
  return whole_number(
      option, text, "seconds > 0",
      [](const std::string& t, size_t* used) { return std::stod(t, used); },
      [](double v) { return v > 0.0 && std::isfinite(v); });
}

std::vector<int> int_list(const char* arg) {
  std::vector<int> v;
  std::stringstream ss(arg);
  for (std::string tok; std::getline(ss, tok, ',');) v.push_back(positive_int("--sizes", tok));
  return v;
}

// false (with a message) on a malformed --random list.
bool random_list(const char* arg, std::vector<std::pair<int, int>>* out) {
  out->clear();
  std::stringstream ss(arg);
  for (std::string tok; std::getline(ss, tok, ',');) {
    const size_t x = tok.find('x');
    if (x == std::string::npos) {
      std::fprintf(stderr, "--random: MxN pairs expected (e.g. 50x30), '%s' given\n", tok.c_str());
      return false;
    }
    out->emplace_back(positive_int("--random", tok.substr(0, x)),
                      positive_int("--random", tok.substr(x + 1)));
  }
  return true;
}

// false (with a message) on an unknown option, a missing value or a malformed number; --help
// prints the usage and also returns false (exit status 0, see main).
bool parse(int argc, char** argv, BenchOptions* o) {
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::fputs(kUsage, stdout);
      o->help = true;
      return false;
    }
    if (!std::strcmp(argv[i], "--sizes") && has_value) {
      o->sizes = int_list(argv[++i]);
    } else if (!std::strcmp(argv[i], "--plants") && has_value) {
      o->plants = positive_int("--plants", argv[++i]);
    } else if (!std::strcmp(argv[i], "--random") && has_value) {
      if (!random_list(argv[++i], &o->randoms)) return false;
    } else if (!std::strcmp(argv[i], "--time-limit") && has_value) {
      o->time_limit = positive_seconds("--time-limit", argv[++i]);
    } else if (!std::strcmp(argv[i], "--out") && has_value) {
      o->out = argv[++i];
    } else if (!std::strcmp(argv[i], "--no-barrier")) {
      o->barrier = false;
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "%s: unknown option or missing value\n%s", argv[i], kUsage);
      return false;
    } else {
      if (!fs::is_regular_file(argv[i])) {
        std::fprintf(stderr, "%s: an SDPA file expected, none found there\n", argv[i]);
        return false;
      }
      o->files.push_back(argv[i]);
    }
  }
  return true;
}

// The Theorem-1 family (objective gamma + X0'P1 X0, X0 = ones) and the random well-posed set.
void write_problems(BenchOptions* o) {
  fs::create_directories(o->out);
  for (int n : o->sizes) {
    for (int k = 0; k < o->plants; ++k) {
      const unsigned seed = 1000u + unsigned(n) + 97u * unsigned(k);
      auto t1 =
          synthesis::build_theorem1(benchmarks::random_theorem1_plant(n, seed), 1.0, 1.0, 1.0);
      const synthesis::Matrix x0 = synthesis::Matrix::Ones(n, 1);
      t1->program.minimize(synthesis::Expr(t1->gamma) +
                           synthesis::Matrix(x0.transpose()) * t1->P1 * x0);
      const std::string f = o->out + "/thm1_n" + std::to_string(n) +
                            (k == 0 ? std::string() : "_" + std::to_string(k)) + ".dat-s";
      synthesis::write_sdpa_file(t1->program.canonicalize(), f);
      o->files.push_back(f);
    }
  }
  for (const auto& [m, N] : o->randoms) {
    const auto ex = testing::random_sdp(m, N, 7u);
    const std::string f = o->out + "/" + ex.name + ".dat-s";
    synthesis::write_sdpa_file(ex.program->canonicalize(), f);
    o->files.push_back(f);
  }
}

std::string cell(const testing::ReferenceAnswer& a) {
  char buf[32];
  if (a.status == testing::ReferenceAnswer::Status::kOptimal)
    std::snprintf(buf, sizeof buf, "%10.3f", a.seconds);
  else
    std::snprintf(buf, sizeof buf, "%10s", "fail");
  return std::string(buf);
}

std::string family_of(const std::string& name) {
  return name.rfind("thm1_", 0) == 0        ? "thm1"
         : name.rfind("random_sdp", 0) == 0 ? "random"
                                            : "files";
}

// One row: filtersynth (default and barrier only), CSDP as a library, the three programs.
// Returns the time ratio to the fastest peer program that reported an optimum (inf if none).
double bench_row(const std::string& f, const BenchOptions& o) {
  const synthesis::SdpProblem p = synthesis::read_sdpa_file(f);
  int rows = 0;
  for (const auto& b : p.blocks) rows += b.size;
  synthesis::IpoptLogDetSolver::Options so;
  so.time_limit = o.time_limit;
  const synthesis::SdpResult r = synthesis::IpoptLogDetSolver(so).solve(p);
  synthesis::SdpResult rb;
  if (o.barrier) {
    synthesis::IpoptLogDetSolver::Options ob = so;
    ob.primal_dual_endgame = false;
    rb = synthesis::IpoptLogDetSolver(ob).solve(p);
  }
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
  const double ratio = r.seconds / fastest;
  std::printf("%-22s %6d %6d | %10.3f %10.3f | %s %s %s | %8.2f | %-18s %10.2e\n",
              fs::path(f).filename().string().c_str(), p.num_variables(), rows, r.seconds,
              o.barrier ? rb.seconds : 0.0, cell(refs[0]).c_str(), cell(refs[1]).c_str(),
              cell(refs[2]).c_str(), ratio, synthesis::to_string(r.status).c_str(), dobj);
  std::printf(
      "%-22s %6s %6s   (%d iterations, certified gap %.2e; barrier alone: %s, %d iterations;"
      " --solver csdp: %s in %.3f s, objective %.10e)\n",
      "", "", "", r.iterations, r.suboptimality,
      o.barrier ? synthesis::to_string(rb.status).c_str() : "not run", rb.iterations,
      synthesis::to_string(rc.status).c_str(), rc.seconds, rc.objective);
  return ratio;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void print_medians(const std::vector<std::pair<std::string, double>>& family_ratios) {
  std::vector<double> all;
  for (const char* fam : {"thm1", "random", "files"}) {
    std::vector<double> v;
    for (const auto& [f, x] : family_ratios)
      if (f == fam) v.push_back(x);
    all.insert(all.end(), v.begin(), v.end());
    if (!v.empty())
      std::printf("median time ratio on %s: %.2f over %zu problems\n", fam, median_of(v), v.size());
  }
  if (!all.empty())
    std::printf(
        "median time ratio filtersynth / fastest of (csdp, sdpa, dsdp): %.2f over %zu problems\n",
        median_of(all), all.size());
  std::printf(
      "(times are wall seconds of whole solver runs, the peers as command-line programs reading "
      "the same file;\n ratio = filtersynth / fastest peer that reported an optimum; max|dobj| = "
      "largest relative objective difference)\n");
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions o;
  try {
    if (!parse(argc, argv, &o)) return o.help ? 0 : 2;
    write_problems(&o);
    std::printf("%-22s %6s %6s | %10s %10s | %10s %10s %10s | %8s | %-18s %10s\n", "problem",
                "vars", "rows", "filtersynth", "barrier", "csdp", "sdpa", "dsdp", "ratio", "status",
                "max|dobj|");
    std::vector<std::pair<std::string, double>> family_ratios;
    for (const auto& f : o.files) {
      const double ratio = bench_row(f, o);
      if (std::isfinite(ratio))
        family_ratios.emplace_back(family_of(fs::path(f).filename().string()), ratio);
    }
    print_medians(family_ratios);
  } catch (const std::exception& e) {  // an unreadable SDPA file, an unwritable --out
    std::fprintf(stderr, "sdp_benchmark: %s\n", e.what());
    return 2;
  }
  return 0;
}
