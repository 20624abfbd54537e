#pragma once
// What a sweep solves: the plants, the supply-rate settings and the alpha x lambda grid, the
// points they make and the `synth` command line of each point. The plan is stored in the
// journal's header (sweep_journal.hpp), so a resumed sweep can check that it is the same sweep.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace filtersynth::cli {

/// One plant of a sweep: the problem file its `synth` children read.
struct SweepPlant {
  std::string name;     ///< Tag in sweep.csv and sweep.json ("small", "ins[lat=0.5]").
  std::string problem;  ///< Absolute path of the problem file the children read.
  std::string source;   ///< The file it comes from (== problem unless constants are overridden).
  /// Constants replaced in `source` (name, expression), in the file's order; empty for a plain
  /// file.
  std::vector<std::pair<std::string, std::string>> constants;
  std::string sha256;  ///< Of the bytes of `problem`, as the result JSON records it.
};

/// A supply-rate setting of the grid: hinf, passive or dissipative with its theta.
struct SweepSetting {
  std::string name;
  double theta = 1.0;
};

/// Everything that determines a sweep's points and their results.
struct SweepPlan {
  std::vector<SweepPlant> plants;
  std::vector<SweepSetting> settings;
  std::vector<double> alphas, lambdas;  ///< lambda1 = lambda2 = lambda.
  double time_limit = 300;              ///< Solver time limit per point, s.
  /// Passed unchanged to every `synth` child (e.g. {"--solver", "csdp"}).
  std::vector<std::string> synth_options;
};

/// One grid point. index = ((plant * S + setting) * A + alpha) * L + lambda, for S settings,
/// A alphas and L lambdas: the order of the rows in sweep.csv.
struct SweepPoint {
  size_t index = 0, plant = 0, setting = 0, alpha = 0, lambda = 0;
};

/// plants x settings x alphas x lambdas.
size_t point_count(const SweepPlan& plan);
/// The point with this index. Precondition: index < point_count(plan).
SweepPoint point_at(const SweepPlan& plan, size_t index);

/// The result JSON of a point, DIR/runs/run<index>.json (its log is the same name + ".log").
std::string point_result_path(const std::string& dir, size_t index);
/// The arguments of the `synth` child of a point (after the executable), writing `json_path`.
/// Numbers are written with 17 significant digits, so the child solves exactly the grid value.
std::vector<std::string> synth_arguments(const SweepPlan& plan, const SweepPoint& p,
                                         const std::string& json_path);

/// The plan as JSON, the journal's header. Equal plans give equal JSON.
nlohmann::json plan_to_json(const SweepPlan& plan);
/// Reads plan_to_json's form. @throws std::invalid_argument naming `what` and the bad key.
SweepPlan plan_from_json(const nlohmann::json& j, const std::string& what);
/// Empty when the plans agree, else which part differs ("alphas", "plants[1].sha256").
std::string plan_difference(const SweepPlan& a, const SweepPlan& b);

/// What the plan's points minimise: "gamma" when the children get `--objective gamma` (the
/// sweep's default), else "file" (each problem file's own objective).
std::string plan_objective(const SweepPlan& plan);

/// n log-spaced values from a to b (a alone when n = 1).
std::vector<double> log_grid(double a, double b, int n);

}  // namespace filtersynth::cli
