#include "sweep_output.hpp"

#include "atomic_file.hpp"
#include "filtersynth/lmi/input_limits.hpp"
#include "gnuplot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace filtersynth::cli {
namespace {

using nlohmann::json;

constexpr const char* kCsvHeader =
    "plant,setting,theta,alpha,lambda,status,usable,gamma,objective,certificates_passed,hinf_"
    "squared,gain_norm,"
    "slowest_pole,seconds,wall_seconds,reason\n";

double number(const json& row, const char* key) {
  const auto it = row.find(key);
  return it != row.end() && it->is_number() ? it->get<double>() : NAN;
}

bool flag(const json& row, const char* key) {
  const auto it = row.find(key);
  return it != row.end() && it->is_boolean() && it->get<bool>();
}

std::string text(const json& row, const char* key) {
  const auto it = row.find(key);
  return it != row.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string setting_label(const SweepSetting& s) {
  char label[96];
  std::snprintf(label, sizeof label, "%s(theta=%g)", s.name.c_str(), s.theta);
  return label;
}

std::string csv_line(const SweepPlan& plan, const SweepPoint& p, const json& row) {
  std::string reason = text(row, "reason");
  for (char& ch : reason)
    if (ch == ',' || ch == '\n' || ch == '\r' || ch == '"') ch = ';';
  const SweepSetting& s = plan.settings[p.setting];
  char line[1024];
  std::snprintf(
      line, sizeof line, "%s,%s,%g,%.6g,%.6g,%s,%d,%.9g,%.9g,%d,%.6g,%.6g,%.6g,%.3f,%.3f,",
      plan.plants[p.plant].name.c_str(), s.name.c_str(), s.theta, plan.alphas[p.alpha],
      plan.lambdas[p.lambda], text(row, "status").c_str(), int(flag(row, "usable")),
      number(row, "gamma"), number(row, "objective"), int(flag(row, "certificates_passed")),
      number(row, "hinf_squared"), number(row, "gain_norm"), number(row, "slowest_pole"),
      number(row, "seconds"), number(row, "wall_seconds"));
  return line + reason + "\n";
}

json json_row(const SweepPlan& plan, const SweepPoint& p, const json& row) {
  const SweepSetting& s = plan.settings[p.setting];
  json out = {{"plant", plan.plants[p.plant].name},
              {"setting", s.name},
              {"theta", s.theta},
              {"alpha", plan.alphas[p.alpha]},
              {"lambda", plan.lambdas[p.lambda]}};
  for (const char* key :
       {"exit_code", "status", "usable", "gamma", "objective", "certificates_passed",
        "hinf_squared", "gain_norm", "slowest_pole", "seconds", "wall_seconds", "reason"})
    out[key] = row.contains(key) ? row.at(key) : json(nullptr);
  return out;
}

json plan_summary(const SweepPlan& plan) {
  json plants = json::array(), settings = json::array();
  for (const auto& p : plan.plants) {
    json constants = json::object();
    for (const auto& [k, v] : p.constants) constants[k] = v;
    plants.push_back({{"name", p.name},
                      {"problem", p.problem},
                      {"source", p.source},
                      {"constants", constants},
                      {"sha256", p.sha256}});
  }
  for (const auto& s : plan.settings) settings.push_back({{"name", s.name}, {"theta", s.theta}});
  json j = {{"plants", plants},
            {"settings", settings},
            {"alphas", plan.alphas},
            {"lambdas", plan.lambdas},
            {"time_limit", plan.time_limit},
            {"synth_options", plan.synth_options},
            {"objective", plan_objective(plan)},
            {"points_planned", point_count(plan)}};
  if (plan.plants.size() == 1) j["problem"] = plan.plants[0].problem;
  return j;
}

// best[plant][setting][alpha index] = min over lambda of gamma among usable designs.
using Best = std::vector<std::vector<std::map<size_t, double>>>;

Best best_gammas(const SweepPlan& plan, const std::map<size_t, json>& rows) {
  Best best(plan.plants.size(), std::vector<std::map<size_t, double>>(plan.settings.size()));
  for (const auto& [index, row] : rows) {
    const double g = number(row, "gamma");
    if (!flag(row, "usable") || !std::isfinite(g)) continue;
    const SweepPoint p = point_at(plan, index);
    auto& m = best[p.plant][p.setting];
    const auto it = m.find(p.alpha);
    m[p.alpha] = it == m.end() ? g : std::min(it->second, g);
  }
  return best;
}

// gamma_vs_alpha: one curve per setting; one panel per plant when there are several.
void plot_gamma_vs_alpha(const SweepPlan& plan, const std::string& dir, const Best& best) {
  const std::string dat = dir + "/gamma_vs_alpha.dat", png = dir + "/gamma_vs_alpha.png",
                    tmp = png + ".tmp";
  std::ostringstream data, plots;
  size_t block = 0;
  bool any = false;
  const bool panels = plan.plants.size() > 1;
  for (size_t k = 0; k < plan.plants.size(); ++k) {
    std::ostringstream series;
    for (size_t s = 0; s < plan.settings.size(); ++s) {
      if (best[k][s].empty()) continue;
      for (const auto& [a, g] : best[k][s]) data << plan.alphas[a] << " " << g << "\n";
      data << "\n\n";
      series << (series.tellp() > 0 ? ", " : "") << gnuplot_quote(dat) << " index " << block++
             << " using 1:2 with linespoints lw 2 title "
             << gnuplot_quote(setting_label(plan.settings[s]));
    }
    any = any || series.tellp() > 0;
    if (panels) plots << "set title " << gnuplot_quote(plan.plants[k].name) << "\n";
    if (series.tellp() > 0)
      plots << "plot " << series.str() << "\n";
    else if (panels)
      plots << "set multiplot next\n";
  }
  write_file_atomically(dat, data.str());
  if (!any) return;
  const size_t n = plan.plants.size(), cols = size_t(std::ceil(std::sqrt(double(n)))),
               rows = (n + cols - 1) / cols;
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << (panels ? 600 * cols : 900) << ","
     << (panels ? 450 * rows : 600) << " noenhanced\nset output " << gnuplot_quote(tmp)
     << "\nset logscale xy\nset format y '%.0e'\nset grid\n"
     << "set xlabel 'alpha'\nset ylabel "
     << gnuplot_quote(plan_objective(plan) == "gamma"
                          ? "minimised gamma (min over lambda, usable designs)"
                          : "gamma of the file's objective (min over lambda, usable designs)")
     << "\n";
  if (panels)
    gp << "set key top left font ',8'\nset multiplot layout " << rows << "," << cols << "\n";
  else
    gp << "set key outside right\n";
  gp << plots.str() << (panels ? "unset multiplot\n" : "");
  plot_with_gnuplot(gp.str(), tmp, png);
}

// best_gamma: for each plant the best gamma of each setting over the whole alpha x lambda grid.
void plot_best_gamma(const SweepPlan& plan, const std::string& dir, const Best& best) {
  const std::string dat = dir + "/best_gamma.dat", png = dir + "/best_gamma.png",
                    tmp = png + ".tmp";
  std::ostringstream data, series;
  size_t block = 0;
  for (size_t s = 0; s < plan.settings.size(); ++s) {
    bool have = false;
    for (size_t k = 0; k < plan.plants.size(); ++k) {
      if (best[k][s].empty()) continue;
      double g = INFINITY;
      for (const auto& [a, v] : best[k][s]) g = std::min(g, v);
      data << k << " " << g << " \"" << plan.plants[k].name << "\"\n";
      have = true;
    }
    if (!have) continue;
    data << "\n\n";
    series << (series.tellp() > 0 ? ", " : "") << gnuplot_quote(dat) << " index " << block++
           << " using 1:2:xtic(3) with linespoints lw 2 title "
           << gnuplot_quote(setting_label(plan.settings[s]));
  }
  write_file_atomically(dat, data.str());
  if (series.tellp() == 0) return;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,600 noenhanced\nset output " << gnuplot_quote(tmp)
     << "\nset logscale y\nset grid\nset xtics rotate by -30\nset offsets 0.5, 0.5, 0, 0\n"
     << "set xlabel 'plant'\nset ylabel 'best gamma over alpha and lambda (usable designs)'\n"
     << "set key outside right\nplot " << series.str() << "\n";
  plot_with_gnuplot(gp.str(), tmp, png);
}

}  // namespace

std::string gnuplot_quote(const std::string& text) {
  if (text.find_first_of("\n\r") != std::string::npos)
    throw std::invalid_argument("sweep: " + filtersynth::synthesis::quoted_token(text) +
                                " holds a line break, which a gnuplot script cannot quote");
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void write_sweep_outputs(const SweepPlan& plan, const std::string& dir,
                         const std::map<size_t, json>& rows) {
  std::string csv = kCsvHeader;
  json points = json::array();
  for (const auto& [index, row] : rows) {
    const SweepPoint p = point_at(plan, index);
    csv += csv_line(plan, p, row);
    points.push_back(json_row(plan, p, row));
  }
  write_file_atomically(dir + "/sweep.csv", csv);
  json all = plan_summary(plan);
  all["points"] = points;
  write_file_atomically(dir + "/sweep.json", all.dump(2) + "\n");
  const Best best = best_gammas(plan, rows);
  plot_gamma_vs_alpha(plan, dir, best);
  if (plan.plants.size() > 1) plot_best_gamma(plan, dir, best);
}

}  // namespace filtersynth::cli
