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

/// A number, or null where JSON has none (infinities, NaN, the +-1e300 "no bound" markers).
nlohmann::json json_number(double v);
/// Matrix as a list of rows.
nlohmann::json to_json(const Eigen::MatrixXd& m);
/// Vector as a flat list.
nlohmann::json vector_to_json(const Eigen::VectorXd& v);
/// status, message, objective, dual_bound, suboptimality, x, iterations, seconds, margins, history.
nlohmann::json to_json(const synthesis::SdpResult& r);

/// Parses JSON text; `source` names it in messages. Nesting, the number of values and duplicate
/// keys (which the library would silently resolve) are checked against `limits` while parsing.
/// @throws std::invalid_argument "SOURCE[:LINE]: what was expected, what was found".
nlohmann::json parse_json_text(const std::string& text, const std::string& source,
                               const synthesis::InputLimits& limits = {});
/// Reads (a regular file: see read_input_file) and parses a JSON file as parse_json_text does.
nlohmann::json read_json_file(const std::string& path, const synthesis::InputLimits& limits = {});

/// A matrix written by to_json (a list of equally long rows of finite numbers; [] is 0 x 0),
/// with rows and columns at most limits.max_matrix_size (checked before allocating).
/// @throws std::invalid_argument "NAME: what was expected, what was found".
synthesis::Matrix matrix_from_json(const nlohmann::json& j, const std::string& name,
                                   const synthesis::InputLimits& limits = {});
/// j[name] as a matrix of `rows` x `cols` (-1: any; [] stands for every empty shape).
/// @throws std::invalid_argument "NAME: a RxC matrix expected, ... found" when missing,
/// malformed or of another shape.
synthesis::Matrix get_matrix(const nlohmann::json& j, const char* name, long rows = -1,
                             long cols = -1);
/// j[name] as a finite number. @throws std::invalid_argument when missing or not one.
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
/// Every matrix is checked against the dimensions (Abar N x N, Cbar p x N, Gbar N x ., H p x .,
/// Lbar N x p with N = nx + nw + nf).
/// @throws std::invalid_argument "key: what was expected, what was found" (callers prefix the
/// file name).
FilterData filter_data_from_result(const nlohmann::json& result,
                                   const synthesis::InputLimits& limits = {});

/// What `filtersynth certify` re-checks: the augmented system, the supply rate, the tuning and
/// the design's matrices, read back from a result JSON.
struct CertifyInput {
  synthesis::AugmentedSystem system;  ///< Abar, Cbar, Bbar1, Dbar1, Gbar, H, U1, U2, Cd, C2, X0.
  synthesis::SupplyRate supply;       ///< setting name, Q, S, R0, Rg.
  synthesis::DesignOptions options;   ///< alpha and decay_rate (the rest is unused by certify).
  synthesis::Matrix Lbar, P1, P2, R1;
  double gamma = 0.0, lambda1 = 0.0, lambda2 = 0.0;
};
/// Reads a CertifyInput, checking every shape against the dimensions (N = nx + nw + nf states,
/// p outputs: Abar N x N, Lbar N x p, P1 and P2 N x N, R1 N x p, Q nz x nz, ...) and every
/// number for finiteness, so that a wrong-size or non-finite matrix is refused instead of
/// certified. @throws std::invalid_argument "key: what was expected, what was found".
CertifyInput certify_input_from_result(const nlohmann::json& result,
                                       const synthesis::InputLimits& limits = {});

}  // namespace filtersynth::io
