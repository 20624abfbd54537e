#include "filtersynth/testing/reference_solvers.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>

namespace filtersynth::testing {
namespace {

std::optional<double> find_number(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex(pattern)))
    return std::strtod(m[1].str().c_str(), nullptr);
  return std::nullopt;
}

const char* kNumber = "([-+]?[0-9]*\\.?[0-9]+(?:[eE][-+]?[0-9]+)?)";

}  // namespace

CommandOutput run_command(const std::string& command) {
  CommandOutput out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.output.append(buf.data(), n);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

namespace {
// A reference solver that spins (dsdp5 on a cut file name did, for 18 minutes) must fail its
// test, not run into CI's time limit: every run is wrapped in timeout(1). Far above the slowest
// reference solve in the benchmark (CSDP, 3 s at n = 32).
const char* kTimeLimit = "timeout 600 ";

template <class F>
ReferenceAnswer timed(const std::string& name, const std::string& cmd, F&& parse) {
  ReferenceAnswer a;
  a.solver = name;
  const auto t0 = std::chrono::steady_clock::now();
  const CommandOutput o = run_command(cmd);
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  a.raw = o.output;
  parse(o, a);
  return a;
}
}  // namespace

// CSDP's primal is max tr(F0 X); its dual, min c'y, is filtersynth's problem. Exit codes: 0 solved,
// 1 primal infeasible (our problem unbounded), 2 dual infeasible (ours infeasible), 3 partial
// success.
ReferenceAnswer run_csdp(const std::string& file) {
  return timed(
      "csdp", std::string(kTimeLimit) + "csdp '" + file + "'",
      [](const CommandOutput& o, ReferenceAnswer& a) {
        if (o.exit_code == 0 || o.exit_code == 3) {
          if (auto v = find_number(o.output, std::string("Dual objective value: ") + kNumber)) {
            a.status = ReferenceAnswer::Status::kOptimal;
            a.objective = *v;
          }
        } else if (o.exit_code == 2) {
          a.status = ReferenceAnswer::Status::kInfeasible;
        } else if (o.exit_code == 1) {
          a.status = ReferenceAnswer::Status::kUnbounded;
        }
      });
}

// SDPA's primal is filtersynth's problem (min c'x); phase pdOPT means optimal. The parameters are
// SDPA's defaults with the accuracies epsilonStar, epsilonDash tightened from 1e-7 to 1e-9 and the
// objective bounds widened from 1e5 to 1e12.
ReferenceAnswer run_sdpa(const std::string& file) {
  const std::string param = file + ".param";
  if (FILE* f = std::fopen(param.c_str(), "w")) {
    std::fputs(
        "100 unsigned int maxIteration;\n1.0E-9 double 0.0 < epsilonStar;\n1.0E2 double 0.0 < "
        "lambdaStar;\n"
        "2.0 double 1.0 < omegaStar;\n-1.0E12 double lowerBound;\n1.0E12 double upperBound;\n"
        "0.1 double 0.0 <= betaStar < 1.0;\n0.2 double 0.0 <= betaBar < 1.0, betaStar <= betaBar;\n"
        "0.9 double 0.0 < gammaStar < 1.0;\n1.0E-9 double 0.0 < epsilonDash;\n"
        "%+8.3e char* xPrint\n%+8.3e char* XPrint\n%+8.3e char* YPrint\n%+10.16e char* infPrint\n",
        f);
    std::fclose(f);
  }
  return timed(
      "sdpa", std::string(kTimeLimit) + "sdpa -ds '" + file + "' -o /dev/null -p '" + param + "'",
      [](const CommandOutput& o, ReferenceAnswer& a) {
        // SDPA often ends with "pdFEAS" when its own gap test stalls near 1e-7; a relative
        // gap below 1e-6 is accepted as optimal for the 1e-6 comparisons made here.
        const auto rel_gap = find_number(o.output, std::string("relative gap = ") + kNumber);
        const bool near_optimal =
            o.output.find("pdFEAS") != std::string::npos && rel_gap && std::abs(*rel_gap) <= 1e-6;
        if (o.output.find("pdOPT") != std::string::npos || near_optimal) {
          if (auto v = find_number(o.output, std::string("objValPrimal = ") + kNumber)) {
            a.status = ReferenceAnswer::Status::kOptimal;
            a.objective = *v;
          }
        } else if (o.output.find("pINF") != std::string::npos) {
          a.status = ReferenceAnswer::Status::kInfeasible;
        } else if (o.output.find("dINF") != std::string::npos ||
                   o.output.find("pUNBD") != std::string::npos) {
          a.status = ReferenceAnswer::Status::kUnbounded;
        }
      });
}

namespace {
// dsdp5 copies its file argument into a 100-character buffer: a longer path is cut, the cut name
// does not open, and the run reports nothing (or, seen in CI, spins). Longer paths are passed
// through a short symbolic link in the temporary directory.
constexpr size_t kDsdpMaxPath = 99;

// A short name for `file` that dsdp5 can open, and removes its link when it goes.
class DsdpPath {
 public:
  explicit DsdpPath(const std::string& file) : path_(std::filesystem::absolute(file)) {
    if (path_.string().size() <= kDsdpMaxPath) return;
    static int counter = 0;
    link_ = std::filesystem::temp_directory_path() /
            ("fs_dsdp_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".dat-s");
    std::filesystem::remove(link_);
    std::filesystem::create_symlink(path_, link_);
  }
  ~DsdpPath() {
    std::error_code ignored;
    if (!link_.empty()) std::filesystem::remove(link_, ignored);
  }
  DsdpPath(const DsdpPath&) = delete;
  DsdpPath& operator=(const DsdpPath&) = delete;
  std::string str() const { return (link_.empty() ? path_ : link_).string(); }

 private:
  std::filesystem::path path_, link_;
};
}  // namespace

// DSDP maximises b'y with b = -c, so filtersynth's objective is minus its "DSDP Solution". It
// appends a summary to results-dsdp-5.8 in its working directory, so it runs in the temporary one
// (from the source tree it had left that file in the repository).
ReferenceAnswer run_dsdp(const std::string& file) {
  const DsdpPath short_path(file);
  const std::string cmd = "cd '" + std::filesystem::temp_directory_path().string() + "' && " +
                          kTimeLimit + "dsdp5 '" + short_path.str() + "' -gaptol 1e-9";
  return timed("dsdp", cmd, [](const CommandOutput& o, ReferenceAnswer& a) {
    if (o.output.find("DSDP Converged") != std::string::npos) {
      if (auto v = find_number(o.output, std::string("DSDP Solution: *") + kNumber)) {
        a.status = ReferenceAnswer::Status::kOptimal;
        a.objective = -*v;
      }
    } else if (o.output.find("Infeasible") != std::string::npos &&
               o.output.find("Dual Infeasible") != std::string::npos) {
      a.status = ReferenceAnswer::Status::kInfeasible;
    }
  });
}

}  // namespace filtersynth::testing
