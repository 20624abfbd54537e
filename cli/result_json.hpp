#pragma once
// JSON forms of solver results (matrices are lists of rows), and the command-line exit status.

#include "filtersynth/synthesis/solver.hpp"

#include <nlohmann/json.hpp>

namespace filtersynth::cli {

/// Matrix as a list of rows.
nlohmann::json to_json(const Eigen::MatrixXd& m);
/// Vector as a flat list.
nlohmann::json vector_to_json(const Eigen::VectorXd& v);
/// status, message, objective, dual_bound, suboptimality, x, iterations, seconds, margins, history.
nlohmann::json to_json(const synthesis::SdpResult& r);

/// Parses a JSON file. @throws std::invalid_argument naming the path when it cannot be read or parsed.
nlohmann::json read_json_file(const std::string& path);

/// 0 when the solver gave a definitive answer (solved, solved-inaccurate, infeasible, unbounded);
/// 3 for iteration-limit or numerical-error; 2 for invalid input.
int exit_status(synthesis::SolutionStatus s);

}  // namespace filtersynth::cli
