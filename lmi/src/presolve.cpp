#include "filtersynth/lmi/presolve.hpp"

namespace filtersynth::synthesis {
namespace {

bool enters_some_block(const SdpProblem& p, int i) {
  for (const auto& b : p.blocks)
    if (b.data.col(i).nonZeros() > 0) return true;
  return false;
}

std::string variable_name(const SdpProblem& p, int i) {
  return p.variable_names.empty() ? "x_" + std::to_string(i + 1) : p.variable_names[size_t(i)];
}

// The blocks restricted to the columns `kept` (and F0, the last column).
SdpBlock restrict_block(const SdpBlock& b, const std::vector<int>& kept, int m) {
  SdpBlock nb = b;
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k <= kept.size(); ++k) {
    const int src = k < kept.size() ? kept[k] : m;
    for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, src); it; ++it)
      t.emplace_back(int(it.row()), int(k), it.value());
  }
  nb.data.resize(b.data.rows(), Eigen::Index(kept.size() + 1));
  nb.data.setFromTriplets(t.begin(), t.end());
  return nb;
}

}  // namespace

Eigen::VectorXd Presolved::to_original(const Eigen::VectorXd& reduced) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(original_size);
  for (size_t k = 0; k < kept.size(); ++k) x[kept[k]] = reduced[Eigen::Index(k)];
  return x;
}

Eigen::VectorXd Presolved::to_reduced(const Eigen::VectorXd& original) const {
  if (original.size() != original_size) return {};
  Eigen::VectorXd x(Eigen::Index(kept.size()));
  for (size_t k = 0; k < kept.size(); ++k) x[Eigen::Index(k)] = original[kept[k]];
  return x;
}

Presolved presolve(const SdpProblem& p) {
  Presolved out;
  const int m = p.num_variables();
  out.original_size = m;
  for (int i = 0; i < m; ++i) {
    if (enters_some_block(p, i)) {
      out.kept.push_back(i);
    } else if (p.c[i] != 0.0) {
      out.unbounded = "variable " + variable_name(p, i) + " has cost " + std::to_string(p.c[i]) +
                      " and enters no constraint: the objective is unbounded below";
      return out;
    }
  }
  if (int(out.kept.size()) == m) {
    out.problem = p;
    return out;
  }
  out.problem.c.resize(Eigen::Index(out.kept.size()));
  for (size_t k = 0; k < out.kept.size(); ++k) out.problem.c[Eigen::Index(k)] = p.c[out.kept[k]];
  out.problem.c0 = p.c0;
  for (const auto& b : p.blocks) out.problem.blocks.push_back(restrict_block(b, out.kept, m));
  if (!p.variable_names.empty())
    for (int k : out.kept) out.problem.variable_names.push_back(p.variable_names[size_t(k)]);
  out.report = "removed " + std::to_string(m - int(out.kept.size())) +
               " variable(s) that enter no block and have no cost (fixed at 0)";
  return out;
}

}  // namespace filtersynth::synthesis
