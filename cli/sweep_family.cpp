#include "sweep_family.hpp"

#include "atomic_file.hpp"

#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/io/scalar_expression.hpp"
#include "filtersynth/theorem1/plant.hpp"
#include "filtersynth/theorem1/supply_rates.hpp"

#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace filtersynth::cli {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxPlants = 10000;

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw std::invalid_argument(file + ": " + key + ": " + what);
}

bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) ||
         std::string(" _.+-=[]()/*^:").find(c) != std::string::npos;
}

// Names go into CSV cells, gnuplot strings and data files: no commas, quotes or line breaks.
std::string clean_name(std::string s) {
  for (char& c : s)
    if (!name_char(c)) c = '_';
  return s;
}

std::string scalar_text(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsScalar()) fail(file, key, "a number or an expression expected");
  return n.as<std::string>();
}

// A family constant's values: a list of expressions, or {from, to, count, spacing: linear|log}.
// Each value as (expression for the problem file, text for the plant's name).
std::vector<std::pair<std::string, std::string>> constant_values(const YAML::Node& n,
                                                                 const std::string& file,
                                                                 const std::string& key) {
  std::vector<std::pair<std::string, std::string>> out;
  if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string t = scalar_text(n[i], file, key + "[" + std::to_string(i) + "]");
      out.emplace_back(t, t);
    }
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (k != "from" && k != "to" && k != "count" && k != "spacing")
        fail(file, key + "." + k, "unknown key (from, to, count, spacing)");
    }
    if (!n["from"] || !n["to"] || !n["count"]) fail(file, key, "from, to and count expected");
    double a = 0, b = 0, count = 0;
    try {
      a = synthesis::evaluate_expression(scalar_text(n["from"], file, key + ".from"));
      b = synthesis::evaluate_expression(scalar_text(n["to"], file, key + ".to"));
      count = synthesis::evaluate_expression(scalar_text(n["count"], file, key + ".count"));
    } catch (const std::invalid_argument& e) {
      fail(file, key, e.what());
    }
    const std::string spacing =
        n["spacing"] ? scalar_text(n["spacing"], file, key + ".spacing") : "linear";
    if (spacing != "linear" && spacing != "log")
      fail(file, key + ".spacing", "linear or log expected, found '" + spacing + "'");
    if (!(count >= 1 && count <= double(kMaxPlants) && count == std::floor(count)))
      fail(file, key + ".count", "an integer in 1.." + std::to_string(kMaxPlants) + " expected");
    if (!std::isfinite(a) || !std::isfinite(b) || (spacing == "log" && !(a > 0 && b > 0)))
      fail(file, key,
           spacing == "log" ? "finite positive from and to expected"
                            : "finite from and to expected");
    const int m = int(count);
    const std::vector<double> v = spacing == "log" ? log_grid(a, b, m) : [&] {
      std::vector<double> w;
      for (int i = 0; i < m; ++i) w.push_back(m == 1 ? a : a + (b - a) * double(i) / (m - 1));
      return w;
    }();
    for (double x : v) {
      char expr[32], shown[32];
      std::snprintf(expr, sizeof expr, "%.17g", x);
      std::snprintf(shown, sizeof shown, "%g", x);
      out.emplace_back(expr, shown);
    }
  } else {
    fail(file, key, "a list of values or {from, to, count, spacing} expected");
  }
  if (out.empty()) fail(file, key, "no values");
  return out;
}

std::string entry_problem(const YAML::Node& e, const std::string& file, const std::string& key) {
  if (!e.IsMap() || !e["problem"]) fail(file, key, "a mapping with `problem: FILE` expected");
  fs::path p = scalar_text(e["problem"], file, key + ".problem");
  if (p.is_relative()) p = fs::absolute(file).parent_path() / p;
  p = p.lexically_normal();
  if (!fs::is_regular_file(p)) fail(file, key + ".problem", "no such file " + p.string());
  return p.string();
}

std::string entry_name(const YAML::Node& e, const std::string& file, const std::string& key,
                       const std::string& source) {
  if (!e["name"]) return clean_name(fs::path(source).stem().string());
  const std::string name = scalar_text(e["name"], file, key + ".name");
  if (name.empty() || name.size() > 100 || clean_name(name) != name)
    fail(file, key + ".name",
         "1 to 100 letters, digits or " + std::string(" _.+-=[]()/*^:") + " expected");
  return name;
}

void check_keys(const YAML::Node& e, const std::string& file, const std::string& key) {
  for (const auto& kv : e) {
    const std::string k = kv.first.as<std::string>();
    if (k != "problem" && k != "name" && k != "constants")
      fail(file, key + "." + k, "unknown key (problem, name, constants)");
  }
}

// A family: every combination of its constants' values, the first constant varying slowest.
void add_family(const YAML::Node& e, const std::string& file, const std::string& key,
                std::vector<PlantSpec>* out) {
  check_keys(e, file, key);
  const std::string source = entry_problem(e, file, key), base = entry_name(e, file, key, source);
  const YAML::Node c = e["constants"];
  if (!c || !c.IsMap() || c.size() == 0)
    fail(file, key + ".constants", "a mapping `name: values` expected");
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> axes;
  for (const auto& kv : c) {
    const std::string name = kv.first.as<std::string>();
    axes.emplace_back(name, constant_values(kv.second, file, key + ".constants." + name));
  }
  std::vector<size_t> at(axes.size(), 0);
  for (;;) {
    PlantSpec s{base + "[", source, {}};
    for (size_t i = 0; i < axes.size(); ++i) {
      s.constants.emplace_back(axes[i].first, axes[i].second[at[i]].first);
      s.name += (i ? " " : "") + axes[i].first + "=" + axes[i].second[at[i]].second;
    }
    s.name = clean_name(s.name + "]");
    out->push_back(s);
    if (out->size() > kMaxPlants)
      fail(file, key, "more than " + std::to_string(kMaxPlants) + " plants");
    size_t i = axes.size();
    while (i > 0 && ++at[i - 1] == axes[i - 1].second.size()) at[--i] = 0;
    if (i == 0) return;
  }
}

// The plants of a plain `plants` entry (one plant, possibly with fixed overrides).
PlantSpec plant_entry(const YAML::Node& e, const std::string& file, const std::string& key) {
  check_keys(e, file, key);
  PlantSpec s;
  s.source = entry_problem(e, file, key);
  s.name = entry_name(e, file, key, s.source);
  if (const YAML::Node c = e["constants"]) {
    if (!c.IsMap()) fail(file, key + ".constants", "a mapping `name: expression` expected");
    for (const auto& kv : c)
      s.constants.emplace_back(
          kv.first.as<std::string>(),
          scalar_text(kv.second, file, key + ".constants." + kv.first.as<std::string>()));
  }
  return s;
}

// The source problem text with the given constants replaced, in place (later constants that use
// them see the new values).
std::string override_constants(const PlantSpec& s) {
  YAML::Node root = YAML::LoadFile(s.source);
  YAML::Node c = root["constants"];
  for (const auto& [k, v] : s.constants) {
    const YAML::Node& cc = c;
    if (!cc.IsMap() || !cc[k])
      throw std::invalid_argument(
          s.source + ": constants." + k + ": not defined, so plant '" + s.name +
          "' cannot override it (a family varies the file's own constants)");
    c[k] = v;
  }
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

void check_settings(const synthesis::ProblemFile& pf, const std::vector<SweepSetting>& settings,
                    const std::string& name) {
  const synthesis::AugmentedSystem sys = synthesis::augment(pf.plant);
  for (const auto& s : settings) {
    try {
      (void)synthesis::make_supply_rate(s.name, s.theta, int(sys.Cd.rows()), int(sys.Bbar1.cols()));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(pf.path + ": plant '" + name + "', setting " + s.name + ": " +
                                  e.what());
    }
  }
}

// Reads a variant's text through a temporary file; errors name the source and the plant.
synthesis::ProblemFile read_variant(const PlantSpec& s, const std::string& text) {
  std::string tmpl = (fs::temp_directory_path() / "filtersynth-plant-XXXXXX.yaml").string();
  const int fd = mkstemps(tmpl.data(), 5);
  if (fd < 0)
    throw std::runtime_error("sweep: cannot create a temporary file in " +
                             fs::temp_directory_path().string());
  ::close(fd);
  std::ofstream(tmpl, std::ios::binary) << text;
  try {
    synthesis::ProblemFile pf = synthesis::read_problem_file(tmpl);
    fs::remove(tmpl);
    return pf;
  } catch (const std::invalid_argument& e) {
    fs::remove(tmpl);
    std::string m = e.what();
    for (size_t at = m.find(tmpl); at != std::string::npos; at = m.find(tmpl))
      m.replace(at, tmpl.size(), s.source + " (plant '" + s.name + "')");
    throw std::invalid_argument(m);
  }
}

}  // namespace

bool is_sweep_file(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t at = line.find_first_not_of(" \t\r");
    if (at == std::string::npos || line[at] == '#') continue;
    return line.compare(at, 6, "sweep:") == 0;
  }
  return false;
}

std::vector<PlantSpec> read_sweep_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": not valid YAML (" + e.msg + ")");
  }
  if (!root.IsMap() || root.size() != 1 || !root["sweep"] || !root["sweep"].IsMap())
    fail(path, "sweep",
         "the only top-level key, a mapping with `plants` and/or `families`, expected");
  const YAML::Node sw = root["sweep"];
  std::vector<PlantSpec> out;
  for (const auto& kv : sw) {
    const std::string k = kv.first.as<std::string>();
    if (k != "plants" && k != "families")
      fail(path, "sweep." + k, "unknown key (plants, families)");
    if (!kv.second.IsSequence()) fail(path, "sweep." + k, "a list expected");
    for (size_t i = 0; i < kv.second.size(); ++i) {
      const std::string key = "sweep." + k + "[" + std::to_string(i) + "]";
      if (k == "plants")
        out.push_back(plant_entry(kv.second[i], path, key));
      else
        add_family(kv.second[i], path, key, &out);
      if (out.size() > kMaxPlants)
        fail(path, "sweep", "more than " + std::to_string(kMaxPlants) + " plants");
    }
  }
  if (out.empty()) fail(path, "sweep", "no plants");
  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < out.size(); ++i)
    if (!seen.emplace(out[i].name, i).second)
      fail(path, "sweep", "two plants are named '" + out[i].name + "'; give them distinct `name`s");
  return out;
}

PlantSpec plain_plant(const std::string& problem) {
  const std::string p = fs::absolute(problem).lexically_normal().string();
  return {clean_name(fs::path(p).stem().string()), p, {}};
}

std::vector<SweepPlant> check_plants(const std::vector<PlantSpec>& specs,
                                     const std::vector<SweepSetting>& settings,
                                     const std::string& dir, std::vector<std::string>* texts) {
  std::vector<SweepPlant> plants;
  std::map<std::string, std::string> checked;  // source -> sha256
  texts->clear();
  for (size_t k = 0; k < specs.size(); ++k) {
    const PlantSpec& s = specs[k];
    SweepPlant p{s.name, s.source, s.source, s.constants, ""};
    if (!checked.count(s.source)) {
      const synthesis::ProblemFile pf = synthesis::read_problem_file(s.source);
      check_settings(pf, settings, s.name);
      checked[s.source] = pf.sha256;
    }
    std::string text;
    if (s.constants.empty()) {
      p.sha256 = checked[s.source];
    } else {
      text = override_constants(s);
      const synthesis::ProblemFile pf = read_variant(s, text);
      check_settings(pf, settings, s.name);
      p.sha256 = pf.sha256;
      p.problem = (fs::absolute(dir) / "plants" / ("p" + std::to_string(k) + ".yaml"))
                      .lexically_normal()
                      .string();
    }
    plants.push_back(p);
    texts->push_back(text);
  }
  return plants;
}

void write_plant_files(const std::vector<SweepPlant>& plants,
                       const std::vector<std::string>& texts) {
  for (size_t k = 0; k < plants.size(); ++k) {
    if (texts[k].empty()) continue;
    fs::create_directories(fs::path(plants[k].problem).parent_path());
    write_file_atomically(plants[k].problem, texts[k]);
  }
}

void verify_plants(const SweepPlan& plan) {
  for (const auto& p : plan.plants) {
    const synthesis::ProblemFile pf = synthesis::read_problem_file(p.problem);
    if (pf.sha256 != p.sha256)
      throw std::invalid_argument(p.problem + ": changed since the sweep started (sha256 " +
                                  p.sha256.substr(0, 12) + "... in the journal, " +
                                  pf.sha256.substr(0, 12) +
                                  "... now); results would mix two problems");
    check_settings(pf, plan.settings, p.name);
  }
}

}  // namespace filtersynth::cli
