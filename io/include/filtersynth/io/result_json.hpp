#pragma once
// The result format: JSON forms of solver results and of Theorem-1 designs (matrices are lists
// of rows), and the readers that take a design back from its JSON. The CLI writes these files;
// certify, codegen, the examples, tests and benchmarks read them through this header alone.

#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/lmi/solver.hpp"
#include "filtersynth/theorem1/design.hpp"

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace filtersynth::io {

/// Matrix as a list of rows.
nlohmann::json to_json(const Eigen::MatrixXd& m);
/// Vector as a flat list.
nlohmann::json vector_to_json(const Eigen::VectorXd& v);
/// status, message, objective, dual_bound, suboptimality, x, iterations, seconds, margins, history.
nlohmann::json to_json(const synthesis::SdpResult& r);

/// Parses a JSON file. @throws std::invalid_argument naming the path when it cannot be read or
/// parsed.
nlohmann::json read_json_file(const std::string& path);

/// A matrix written by to_json (a list of equally long rows of numbers; [] is 0 x 0).
/// @throws std::invalid_argument naming `name`, the row and what was found.
synthesis::Matrix matrix_from_json(const nlohmann::json& j, const std::string& name);
/// j[name] as a matrix. @throws std::invalid_argument when missing or malformed.
synthesis::Matrix get_matrix(const nlohmann::json& j, const char* name);
/// j[name] as a number. @throws std::invalid_argument when missing or not a number.
double get_number(const nlohmann::json& j, const char* name);

/// The certificates of a design (closed-loop poles, H-infinity, dissipativity, J2, settling,
/// LMI (29) re-check) as written under "certificates".
nlohmann::json certificates_json(const synthesis::Certificates& c);

/// Adds what the code generator needs from the problem file besides the matrices: the
/// nonlinearities' expressions with the constants they use ("nonlinearity") and the state labels.
void add_problem_context(nlohmann::json& j, const synthesis::ProblemFile& pf);

/// The self-contained result JSON: status, gamma, objective, setting with Q, S, R, alpha,
/// lambdas, Lbar, L, K1, K2, P1, P2, R1, every matrix of LMI (29) and the certificates.
nlohmann::json design_to_json(const synthesis::Design& d, const synthesis::AugmentedSystem& sys,
                              const synthesis::DesignOptions& options,
                              const std::string& problem_path, const std::string& problem_sha256);

/// The plant matrices the filter (21) needs (A, G, B, C, H, D, W, Bf, Df), the gain Lbar, the
/// nonlinearities and the state labels, read back from a result JSON (from its augmented
/// matrices and dimensions): what the runtime ADFT filter and the generated one are built from.
struct FilterData {
  synthesis::Plant plant;
  synthesis::Matrix Lbar;
  std::vector<std::string> g_text,
      h_text;  ///< Expressions in x1..xnx (empty without nonlinearity).
  std::map<std::string, double> constants;  ///< Names they use.
  synthesis::VectorFunction g, h;           ///< Compiled from g_text, h_text.
  synthesis::StateLabels labels;
};
/// @throws std::invalid_argument naming what is missing or malformed.
FilterData filter_data_from_result(const nlohmann::json& result);

}  // namespace filtersynth::io
