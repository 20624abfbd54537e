#include "sweep_command.hpp"

#include "atomic_file.hpp"
#include "gnuplot.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace filtersynth::cli {
namespace {

using nlohmann::json;

struct Point {
  std::string setting;  // "hinf", "passive" or "dissipative"
  double theta = 1.0, alpha = 0.0, lambda = 0.0;
  std::string json_path;
};

// "hinf,passive,dissipative:0.5" -> settings with their theta.
std::vector<std::pair<std::string, double>> parse_settings(const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    const std::string name = item.substr(0, colon);
    double theta = name == "passive" ? 0.0 : 1.0;
    if (colon != std::string::npos) {
      try {
        theta = std::stod(item.substr(colon + 1));
      } catch (const std::exception&) {
        throw std::invalid_argument("sweep: --settings entry '" + item +
                                    "': theta must be a number");
      }
    } else if (name == "dissipative") {
      theta = 0.5;
    }
    if (name != "hinf" && name != "passive" && name != "dissipative")
      throw std::invalid_argument("sweep: --settings entry '" + item +
                                  "': hinf, passive or dissipative[:theta] expected");
    if (!(theta >= 0 && theta <= 1))
      throw std::invalid_argument("sweep: theta in [0, 1] expected in '" + item + "'");
    out.emplace_back(name, theta);
  }
  if (out.empty()) throw std::invalid_argument("sweep: --settings is empty");
  return out;
}

std::vector<double> log_grid(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(n == 1 ? a : a * std::pow(b / a, double(i) / (n - 1)));
  return v;
}

std::string self_exe() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0)
    throw std::runtime_error("sweep: cannot find the filtersynth executable (/proc/self/exe)");
  buf[n] = '\0';
  return buf;
}

pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed");
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (FILE* f = std::freopen(log.c_str(), "w", stdout)) (void)f;
    if (FILE* f = std::freopen(log.c_str(), "a", stderr)) (void)f;
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

void progress(size_t done, size_t total) {
  const int width = 40;
  const int fill = total ? int(width * done / total) : width;
  std::fprintf(stderr, "\rsweep [%s%s] %zu/%zu", std::string(size_t(fill), '#').c_str(),
               std::string(size_t(width - fill), '.').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

void add_sweep_command(CLI::App& app, int* exit_code) {
  struct Args {
    std::string problem, out, settings = "hinf,passive,dissipative:0.5";
    double alpha_min = 0.1, alpha_max = 100, lambda_min = 1e-3, lambda_max = 1;
    int alphas = 20, lambdas = 5, jobs = 0;
    double time_limit = 300;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Grid over settings x alpha x lambda (lambda1 = lambda2), in parallel processes");
  cmd->add_option("problem", a->problem, "YAML problem file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "Output directory")->required();
  cmd->add_option("--settings", a->settings, "Comma list: hinf, passive, dissipative[:theta]");
  cmd->add_option("--alpha-min", a->alpha_min)->check(CLI::PositiveNumber);
  cmd->add_option("--alpha-max", a->alpha_max)->check(CLI::PositiveNumber);
  cmd->add_option("--alphas", a->alphas, "Number of alpha values (log-spaced)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--lambda-min", a->lambda_min)->check(CLI::PositiveNumber);
  cmd->add_option("--lambda-max", a->lambda_max)->check(CLI::PositiveNumber);
  cmd->add_option("--lambdas", a->lambdas, "Number of lambda values (log-spaced)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--jobs", a->jobs, "Parallel solves (default: the number of cores)");
  cmd->add_option("--time-limit", a->time_limit, "Solver time limit per point, s")
      ->check(CLI::PositiveNumber);
  cmd->callback([a, exit_code] {
    if (a->alpha_max < a->alpha_min || a->lambda_max < a->lambda_min)
      throw std::invalid_argument("sweep: the grid bounds must satisfy min <= max");
    const auto settings = parse_settings(a->settings);
    namespace fs = std::filesystem;
    fs::create_directories(fs::path(a->out) / "runs");
    std::vector<Point> pts;
    for (const auto& [name, theta] : settings)
      for (double al : log_grid(a->alpha_min, a->alpha_max, a->alphas))
        for (double la : log_grid(a->lambda_min, a->lambda_max, a->lambdas)) {
          Point p{name, theta, al, la, ""};
          p.json_path =
              (fs::path(a->out) / "runs" / ("run" + std::to_string(pts.size()) + ".json")).string();
          pts.push_back(p);
        }
    const std::string exe = self_exe();
    const int jobs = a->jobs > 0 ? a->jobs : std::max(1, int(std::thread::hardware_concurrency()));
    std::map<pid_t, size_t> running;
    std::vector<int> codes(pts.size(), -1);
    size_t next = 0, done = 0;
    progress(0, pts.size());
    while (done < pts.size()) {
      while (int(running.size()) < jobs && next < pts.size()) {
        const Point& p = pts[next];
        char buf[64];
        std::vector<std::string> args{"synth",     a->problem,  "--json",
                                      p.json_path, "--setting", p.setting};
        std::snprintf(buf, sizeof buf, "%.17g", p.theta), args.insert(args.end(), {"--theta", buf});
        std::snprintf(buf, sizeof buf, "%.17g", p.alpha), args.insert(args.end(), {"--alpha", buf});
        std::snprintf(buf, sizeof buf, "%.17g", p.lambda),
            args.insert(args.end(), {"--lambda1", buf, "--lambda2", buf});
        std::snprintf(buf, sizeof buf, "%.17g", a->time_limit),
            args.insert(args.end(), {"--time-limit", buf});
        running[spawn(exe, args, p.json_path + ".log")] = next;
        ++next;
      }
      int status = 0;
      const pid_t pid = wait(&status);
      if (pid < 0) throw std::runtime_error("sweep: wait failed");
      auto it = running.find(pid);
      if (it == running.end()) continue;
      codes[it->second] = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
      running.erase(it);
      progress(++done, pts.size());
    }
    // Collect.
    json all = json::array();
    std::ostringstream csv;
    csv << "setting,theta,alpha,lambda,status,usable,gamma,objective,certificates_passed,hinf_"
           "squared,gain_norm,slowest_pole,seconds,reason\n";
    std::map<std::string, std::map<double, double>>
        best;  // setting label -> alpha -> min gamma over lambda
    int usable = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      const Point& p = pts[k];
      json r;
      std::ifstream in(p.json_path);
      if (in) {
        try {
          in >> r;
        } catch (const json::exception&) {
          r = json::object();
        }
      }
      json row = {{"setting", p.setting},
                  {"theta", p.theta},
                  {"alpha", p.alpha},
                  {"lambda", p.lambda},
                  {"exit_code", codes[k]}};
      const std::string status =
          r.value("status", std::string(codes[k] == 2 ? "invalid-input" : "no-result"));
      std::string reason = r.value("message", std::string());
      if (!in) {
        std::ifstream lg(p.json_path + ".log");
        std::getline(lg, reason);
      }
      const bool ok = r.value("usable", false);
      usable += ok;
      auto num = [&](const json& j, const std::vector<std::string>& path) -> double {
        const json* q = &j;
        for (const auto& key : path) {
          if (!q->is_object() || !q->contains(key) || (*q)[key].is_null()) return NAN;
          q = &(*q)[key];
        }
        return q->is_number() ? q->get<double>() : NAN;
      };
      const double gamma = num(r, {"gamma"}), obj = num(r, {"objective"}),
                   h2 = num(r, {"certificates", "hinf", "squared"});
      const double gn = num(r, {"certificates", "gain_norm"}),
                   sp = num(r, {"certificates", "closed_loop", "slowest_pole"});
      const double secs = num(r, {"seconds"});
      const bool cert = r.contains("certificates") && r["certificates"].value("passed", false);
      row.update({{"status", status},
                  {"usable", ok},
                  {"gamma", gamma},
                  {"objective", obj},
                  {"certificates_passed", cert},
                  {"hinf_squared", h2},
                  {"gain_norm", gn},
                  {"slowest_pole", sp},
                  {"seconds", secs},
                  {"reason", reason}});
      all.push_back(row);
      std::string clean = reason;
      for (char& ch : clean)
        if (ch == ',' || ch == '\n' || ch == '"') ch = ';';
      char line[512];
      std::snprintf(line, sizeof line, "%s,%g,%.6g,%.6g,%s,%d,%.9g,%.9g,%d,%.6g,%.6g,%.6g,%.3f,",
                    p.setting.c_str(), p.theta, p.alpha, p.lambda, status.c_str(), int(ok), gamma,
                    obj, int(cert), h2, gn, sp, secs);
      csv << line << clean << "\n";
      if (ok && std::isfinite(gamma)) {
        char label[64];
        std::snprintf(label, sizeof label, "%s(theta=%g)", p.setting.c_str(), p.theta);
        auto& m = best[label];
        m[p.alpha] = m.count(p.alpha) ? std::min(m[p.alpha], gamma) : gamma;
      }
    }
    write_file_atomically(a->out + "/sweep.csv", csv.str());
    write_file_atomically(a->out + "/sweep.json",
                          json{{"problem", a->problem}, {"points", all}}.dump(2) + "\n");
    // Plot: min over lambda of gamma against alpha, one curve per setting.
    std::ostringstream dat;
    std::vector<std::string> labels;
    for (const auto& [label, m] : best) {
      labels.push_back(label);
      for (const auto& [al, g] : m) dat << al << " " << g << "\n";
      dat << "\n\n";
    }
    write_file_atomically(a->out + "/gamma_vs_alpha.dat", dat.str());
    if (!labels.empty()) {
      const std::string png = a->out + "/gamma_vs_alpha.png", tmp = png + ".tmp";
      std::ostringstream gp;
      gp << "set terminal pngcairo size 900,600 noenhanced\nset output '" << tmp
         << "'\nset logscale xy\nset grid\n"
         << "set xlabel 'alpha'\nset ylabel 'gamma (min over lambda, usable designs)'\nset key "
            "outside right\nplot ";
      for (size_t i = 0; i < labels.size(); ++i)
        gp << (i ? ", " : "") << "'" << a->out << "/gamma_vs_alpha.dat' index " << i
           << " using 1:2 with linespoints lw 2 title '" << labels[i] << "'";
      gp << "\n";
      plot_with_gnuplot(gp.str(), tmp, png);
    }
    std::printf(
        "sweep: %zu points, %d usable; results in %s (sweep.csv, sweep.json, gamma_vs_alpha.png)\n",
        pts.size(), usable, a->out.c_str());
    *exit_code = 0;
  });
}

}  // namespace filtersynth::cli
