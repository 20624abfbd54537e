#include "result_json.hpp"

#include <fstream>
#include <stdexcept>

#include <cmath>

namespace filtersynth::cli {
namespace {
// JSON has no infinity: unbounded values are written as null.
nlohmann::json number(double v) { return std::isfinite(v) && std::abs(v) < 1e299 ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json vector_to_json(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json to_json(const synthesis::SdpResult& r) {
  nlohmann::json j;
  j["status"] = synthesis::to_string(r.status);
  j["message"] = r.message;
  j["objective"] = number(r.objective);
  j["dual_bound"] = number(r.dual_bound);
  j["suboptimality"] = number(r.suboptimality);
  j["x"] = vector_to_json(r.x);
  j["iterations"] = r.iterations;
  j["seconds"] = r.seconds;
  nlohmann::json margins = nlohmann::json::array();
  for (const auto& m : r.margins) {
    margins.push_back({{"name", m.name}, {"max_eigenvalue", m.max_eigenvalue}, {"rounding", m.rounding},
                       {"binding_block", m.binding_block}});
  }
  j["margins"] = margins;
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& h : r.history) {
    hist.push_back({{"phase", h.phase}, {"t", h.t}, {"objective", h.objective}, {"gap_bound", number(h.gap_bound)},
                    {"inner_iterations", h.inner_iterations}});
  }
  j["history"] = hist;
  return j;
}

int exit_status(synthesis::SolutionStatus s) {
  switch (s) {
    case synthesis::SolutionStatus::kSolved:
    case synthesis::SolutionStatus::kSolvedInaccurate:
    case synthesis::SolutionStatus::kInfeasible:
    case synthesis::SolutionStatus::kUnbounded: return 0;
    case synthesis::SolutionStatus::kInvalidInput: return 2;
    default: return 3;
  }
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace filtersynth::cli
