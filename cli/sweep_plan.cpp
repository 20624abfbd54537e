#include "sweep_plan.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace filtersynth::cli {
namespace {

using nlohmann::json;

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

json plant_to_json(const SweepPlant& p) {
  json constants = json::array();
  for (const auto& [k, v] : p.constants) constants.push_back({k, v});
  return {{"name", p.name},
          {"problem", p.problem},
          {"source", p.source},
          {"constants", constants},
          {"sha256", p.sha256}};
}

// j[key] as T, or an error naming the journal and the key.
template <class T>
T field(const json& j, const std::string& key, const std::string& what) {
  if (!j.is_object() || !j.contains(key))
    throw std::invalid_argument(what + ": plan." + key + " missing");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw std::invalid_argument(what + ": plan." + key + " has the wrong type");
  }
}

}  // namespace

size_t point_count(const SweepPlan& plan) {
  return plan.plants.size() * plan.settings.size() * plan.alphas.size() * plan.lambdas.size();
}

SweepPoint point_at(const SweepPlan& plan, size_t index) {
  SweepPoint p;
  p.index = index;
  p.lambda = index % plan.lambdas.size();
  index /= plan.lambdas.size();
  p.alpha = index % plan.alphas.size();
  index /= plan.alphas.size();
  p.setting = index % plan.settings.size();
  p.plant = index / plan.settings.size();
  return p;
}

std::string point_result_path(const std::string& dir, size_t index) {
  return (std::filesystem::path(dir) / "runs" / ("run" + std::to_string(index) + ".json")).string();
}

std::vector<std::string> synth_arguments(const SweepPlan& plan, const SweepPoint& p,
                                         const std::string& json_path) {
  const SweepSetting& s = plan.settings[p.setting];
  const std::string lambda = number_text(plan.lambdas[p.lambda]);
  std::vector<std::string> args{"synth",        plan.plants[p.plant].problem,
                                "--json",       json_path,
                                "--setting",    s.name,
                                "--theta",      number_text(s.theta),
                                "--alpha",      number_text(plan.alphas[p.alpha]),
                                "--lambda1",    lambda,
                                "--lambda2",    lambda,
                                "--time-limit", number_text(plan.time_limit)};
  args.insert(args.end(), plan.synth_options.begin(), plan.synth_options.end());
  return args;
}

json plan_to_json(const SweepPlan& plan) {
  json plants = json::array(), settings = json::array();
  for (const auto& p : plan.plants) plants.push_back(plant_to_json(p));
  for (const auto& s : plan.settings) settings.push_back({{"name", s.name}, {"theta", s.theta}});
  return {{"plants", plants},
          {"settings", settings},
          {"alphas", plan.alphas},
          {"lambdas", plan.lambdas},
          {"time_limit", plan.time_limit},
          {"synth_options", plan.synth_options}};
}

SweepPlan plan_from_json(const json& j, const std::string& what) {
  SweepPlan plan;
  for (const json& p : field<json>(j, "plants", what)) {
    SweepPlant q;
    q.name = field<std::string>(p, "name", what);
    q.problem = field<std::string>(p, "problem", what);
    q.source = field<std::string>(p, "source", what);
    q.sha256 = field<std::string>(p, "sha256", what);
    for (const json& c : field<json>(p, "constants", what)) {
      if (!c.is_array() || c.size() != 2 || !c[0].is_string() || !c[1].is_string())
        throw std::invalid_argument(what +
                                    ": plan.plants.constants: [name, expression] pairs expected");
      q.constants.emplace_back(c[0].get<std::string>(), c[1].get<std::string>());
    }
    plan.plants.push_back(q);
  }
  for (const json& s : field<json>(j, "settings", what))
    plan.settings.push_back({field<std::string>(s, "name", what), field<double>(s, "theta", what)});
  plan.alphas = field<std::vector<double>>(j, "alphas", what);
  plan.lambdas = field<std::vector<double>>(j, "lambdas", what);
  plan.time_limit = field<double>(j, "time_limit", what);
  plan.synth_options = field<std::vector<std::string>>(j, "synth_options", what);
  if (plan.plants.empty() || plan.settings.empty() || plan.alphas.empty() || plan.lambdas.empty())
    throw std::invalid_argument(what + ": the plan has no points");
  return plan;
}

std::string plan_difference(const SweepPlan& a, const SweepPlan& b) {
  const json ja = plan_to_json(a), jb = plan_to_json(b);
  for (const auto& [key, value] : ja.items()) {
    if (value == jb.at(key)) continue;
    if (key != "plants" || value.size() != jb.at(key).size()) return key;
    for (size_t i = 0; i < value.size(); ++i)
      for (const auto& [k, v] : value[i].items())
        if (v != jb.at(key)[i].at(k)) return key + "[" + std::to_string(i) + "]." + k;
  }
  return "";
}

std::string plan_objective(const SweepPlan& plan) {
  const auto& o = plan.synth_options;
  for (size_t i = 0; i + 1 < o.size(); ++i)
    if (o[i] == "--objective") return o[i + 1] == "gamma" ? "gamma" : "file";
  return "file";
}

std::vector<double> log_grid(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(n == 1 ? a : a * std::pow(b / a, double(i) / (n - 1)));
  return v;
}

}  // namespace filtersynth::cli
