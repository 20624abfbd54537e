#include "scaling.hpp"

#include <cmath>

namespace filtersynth::synthesis::internal {
namespace {

using InnerIt = Eigen::SparseMatrix<double>::InnerIterator;

// Powers of two keep the scaling exact in floating point.
double pow2_round(double v) {
  return std::exp2(std::round(std::log2(v)));
}

}  // namespace

Scaling identity_scaling(const SdpProblem& p) {
  Scaling sc;
  for (const auto& b : p.blocks) sc.d.push_back(Eigen::VectorXd::Ones(b.size));
  sc.s = Eigen::VectorXd::Ones(p.num_variables());
  return sc;
}

Scaling equilibrate(const SdpProblem& p, int passes) {
  Scaling sc = identity_scaling(p);
  const int m = p.num_variables();
  for (int pass = 0; pass < passes; ++pass) {
    for (size_t j = 0; j < p.blocks.size(); ++j) {
      const SdpBlock& b = p.blocks[j];
      Eigen::VectorXd& d = sc.d[j];
      Eigen::VectorXd rmax = Eigen::VectorXd::Zero(b.size);
      for (int i = 0; i <= m; ++i) {
        const double si = i < m ? sc.s[i] : 1.0;
        for (InnerIt it(b.data, i); it; ++it) {
          const auto [r, c] = SdpBlock::unpack_index(it.row());
          const double v = std::abs(it.value()) * d[r] * d[c] * si;
          rmax[r] = std::max(rmax[r], v);
          rmax[c] = std::max(rmax[c], v);
        }
      }
      for (int a = 0; a < b.size; ++a)
        if (rmax[a] > 0.0) d[a] /= std::sqrt(rmax[a]);
    }
    Eigen::VectorXd vmax = Eigen::VectorXd::Zero(m);
    for (size_t j = 0; j < p.blocks.size(); ++j) {
      const SdpBlock& b = p.blocks[j];
      for (int i = 0; i < m; ++i) {
        for (InnerIt it(b.data, i); it; ++it) {
          const auto [r, c] = SdpBlock::unpack_index(it.row());
          vmax[i] = std::max(vmax[i], std::abs(it.value()) * sc.d[j][r] * sc.d[j][c] * sc.s[i]);
        }
      }
    }
    for (int i = 0; i < m; ++i)
      if (vmax[i] > 0.0) sc.s[i] /= std::sqrt(vmax[i]);
  }
  for (auto& d : sc.d) d = d.unaryExpr([](double v) { return pow2_round(v); });
  sc.s = sc.s.unaryExpr([](double v) { return pow2_round(v); });
  const double cmax = (p.c.array() * sc.s.array()).abs().maxCoeff();
  sc.sigma = (m > 0 && cmax > 0.0) ? pow2_round(1.0 / cmax) : 1.0;
  return sc;
}

SdpProblem apply_scaling(const SdpProblem& p, const Scaling& sc) {
  SdpProblem out = p;
  const int m = p.num_variables();
  out.c = sc.sigma * (p.c.array() * sc.s.array()).matrix();
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    Eigen::SparseMatrix<double>& A = out.blocks[j].data;
    for (int i = 0; i <= m; ++i) {
      const double si = i < m ? sc.s[i] : 1.0;
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, i); it; ++it) {
        const auto [r, c] = SdpBlock::unpack_index(it.row());
        it.valueRef() *= sc.d[j][r] * sc.d[j][c] * si;
      }
    }
  }
  return out;
}

}  // namespace filtersynth::synthesis::internal
