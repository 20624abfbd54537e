#pragma once
// The files a sweep leaves in DIR, written from the finished points' rows alone, so that a local
// run, an MPI run and a resumed run of the same plan give the same files (the timing columns
// `seconds` and `wall_seconds` aside):
// - sweep.csv: one line per finished point, in point order (docs/sweeps.md lists the columns);
// - sweep.json: the plan's plants and grid, and the same rows as objects;
// - gamma_vs_alpha.dat/.png: min over lambda of gamma against alpha, one curve per setting (one
//   panel per plant when there are several);
// - with several plants, best_gamma.dat/.png: the best gamma per setting for each plant.

#include "sweep_plan.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <map>
#include <string>

namespace filtersynth::cli {

/// Writes the files above into `dir` (atomically; the pictures only when gnuplot runs).
/// `rows` maps a point index to its row (point_row). @throws std::runtime_error naming the file
/// that cannot be written.
void write_sweep_outputs(const SweepPlan& plan, const std::string& dir,
                         const std::map<size_t, nlohmann::json>& rows);

/// `text` as a gnuplot single-quoted string ('' stands for a quote inside).
/// @throws std::invalid_argument when it holds a line break, which gnuplot cannot quote.
std::string gnuplot_quote(const std::string& text);

}  // namespace filtersynth::cli
