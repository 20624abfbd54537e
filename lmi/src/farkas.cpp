#include "filtersynth/lmi/farkas.hpp"

#include "filtersynth/lmi/jacobi.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>

namespace filtersynth::synthesis {
namespace {

// tr(Y F) for a block's coefficient F (dense N x N) and Y (N x N, or N x 1 for diagonal blocks).
double inner(const SdpBlock& b, const Eigen::MatrixXd& Y, const Eigen::MatrixXd& F) {
  if (b.diagonal) return F.diagonal().dot(Y.col(0));
  return (F.array() * Y.array()).sum();
}

// r_i = sum_j tr(Y_j F_ji) and b = sum_j tr(Y_j F_j0).
void evaluate(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& Y, Eigen::VectorXd* r,
              double* b) {
  const int m = p.num_variables();
  *r = Eigen::VectorXd::Zero(m);
  *b = 0.0;
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    const SdpBlock& blk = p.blocks[j];
    *b += inner(blk, Y[j], blk.coefficient(m));
    for (int i = 0; i < m; ++i)
      if (blk.data.col(i).nonZeros() > 0) (*r)[i] += inner(blk, Y[j], blk.coefficient(i));
  }
}

// Y_j clipped to the PSD cone; returns the smallest eigenvalue seen before clipping.
double clip(const SdpProblem& p, std::vector<Eigen::MatrixXd>* Y) {
  double lo = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    Eigen::MatrixXd& y = (*Y)[j];
    if (p.blocks[j].diagonal) {
      lo = std::min(lo, y.col(0).minCoeff());
      y = y.cwiseMax(0.0);
      continue;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (y + y.transpose()));
    lo = std::min(lo, es.eigenvalues().minCoeff());
    y = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
        es.eigenvectors().transpose();
  }
  return lo;
}

// Whether every r_i is within rounding of its own terms: |r_i| <= eps sum_j ||Y_j|| ||F_ji||. A
// lumped test (||r|| against all coefficients at once) lets a variable with small coefficients
// carry a pairing that is real for it, and such a variable is what a far-out feasible point moves.
bool each_pairing_at_rounding(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& Y,
                              const Eigen::VectorXd& r, double eps) {
  const int m = p.num_variables();
  Eigen::VectorXd level = Eigen::VectorXd::Zero(m);
  for (size_t j = 0; j < p.blocks.size(); ++j)
    for (int i = 0; i < m; ++i)
      if (p.blocks[j].data.col(i).nonZeros() > 0)
        level[i] += Y[j].norm() * p.blocks[j].data.col(i).norm() * std::sqrt(2.0);
  return (r.array().abs() <= eps * level.array()).all();
}

double trace(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& Y) {
  double t = 0.0;
  for (size_t j = 0; j < p.blocks.size(); ++j)
    t += p.blocks[j].diagonal ? Y[j].col(0).sum() : Y[j].trace();
  return t;
}

}  // namespace

FarkasCheck check_farkas(const SdpProblem& p, std::vector<Eigen::MatrixXd>* Y) {
  FarkasCheck out;
  if (!Y || Y->size() != p.blocks.size()) {
    out.summary = "no certificate (wrong number of blocks)";
    return out;
  }
  out.min_eigenvalue = clip(p, Y);
  const double t = trace(p, *Y);
  if (!(t > 0.0) || !std::isfinite(t)) {
    out.summary = "no certificate (Y is 0 after clipping to the PSD cone)";
    return out;
  }
  for (auto& y : *Y) y /= t;
  Eigen::VectorXd r;
  evaluate(p, *Y, &r, &out.value);
  out.residual = r.norm();
  out.proven_radius =
      out.residual > 0.0 ? out.value / out.residual : std::numeric_limits<double>::infinity();
  // Rounding levels of b and of r: eps times the size of the terms summed.
  const int m = p.num_variables();
  double b_scale = 0.0, r_scale = 0.0;
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    const Eigen::SparseMatrix<double>& data = p.blocks[j].data;
    const double f0 = data.col(m).norm(), coefficients = data.leftCols(m).norm();
    b_scale += (*Y)[j].norm() * f0 * std::sqrt(2.0);
    r_scale += (*Y)[j].norm() * coefficients * std::sqrt(2.0);
  }
  const double eps = kRoundingFactor * std::numeric_limits<double>::epsilon();
  // Strong: b > 0 proves a ball of radius b/||r|| empty. Exact: b >= 0 with r at rounding level
  // proves every x infeasible for the strict LMI (tr(Y F(x)) = b + r'x would have to be < 0).
  const bool strong = out.value > eps * b_scale && out.proven_radius > 0.0;
  const bool exact = out.value >= -eps * b_scale && out.residual <= eps * r_scale &&
                     each_pairing_at_rounding(p, *Y, r, eps);
  out.passed = strong || exact;
  out.everywhere = strong && exact;
  char buf[240];
  if (exact) {
    std::snprintf(buf, sizeof buf,
                  "Farkas certificate: Y >= 0, tr Y = 1, ||A*(Y)|| = %.1e (rounding level), "
                  "tr(Y F0) = %.3e >= 0: no strictly feasible x",
                  out.residual, out.value);
  } else {
    std::snprintf(buf, sizeof buf,
                  "Farkas certificate: tr(Y F0) = %.3e > 0, ||A*(Y)|| = %.1e, so no strictly "
                  "feasible x with ||x|| < %.3e",
                  out.value, out.residual, out.proven_radius);
  }
  out.summary = out.passed ? buf : "Farkas certificate did not pass: tr(Y F0) <= 0";
  return out;
}

void refine_farkas(const SdpProblem& p, std::vector<Eigen::MatrixXd>* Y, int rounds,
                   int max_variables) {
  const int m = p.num_variables();
  if (m > max_variables || !Y || Y->size() != p.blocks.size()) return;
  // Gram matrix G_ik = sum_j tr(F_ji F_jk) of the constraint map (dense: m is moderate here).
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  for (const SdpBlock& b : p.blocks) {
    std::vector<Eigen::MatrixXd> F(static_cast<size_t>(m));
    for (int i = 0; i < m; ++i) F[size_t(i)] = b.coefficient(i);
    for (int i = 0; i < m; ++i)
      for (int k = i; k < m; ++k) {
        const double g = (F[size_t(i)].array() * F[size_t(k)].array()).sum();
        G(i, k) += g;
        if (k != i) G(k, i) += g;
      }
  }
  const Eigen::VectorXd D = jacobi_scaling(G.diagonal());
  Eigen::MatrixXd Gs = D.asDiagonal() * G * D.asDiagonal();
  Gs.diagonal().array() += 1e-12;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Gs);
  for (int round = 0; round < rounds; ++round) {
    Eigen::VectorXd r;
    double b = 0.0;
    evaluate(p, *Y, &r, &b);
    const Eigen::VectorXd z = D.asDiagonal() * ldlt.solve(D.asDiagonal() * r);
    if (!z.allFinite()) return;
    std::vector<Eigen::MatrixXd> Yn = *Y;
    for (size_t j = 0; j < p.blocks.size(); ++j) {
      Eigen::MatrixXd Az = Eigen::MatrixXd::Zero(p.blocks[j].size, p.blocks[j].size);
      for (int i = 0; i < m; ++i)
        if (z[i] != 0.0 && p.blocks[j].data.col(i).nonZeros() > 0)
          Az += z[i] * p.blocks[j].coefficient(i);
      Yn[j] -= p.blocks[j].diagonal ? Eigen::MatrixXd(Az.diagonal()) : Az;
    }
    *Y = std::move(Yn);
  }
}

}  // namespace filtersynth::synthesis
