#include "filtersynth/filters/adft_filter.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <stdexcept>

namespace filtersynth::filters {

AdftContinuous adft_continuous(const synthesis::Plant& plant, const Eigen::MatrixXd& Lbar) {
  plant.validate();
  const synthesis::AugmentedSystem sys = synthesis::augment(plant);
  const int N = plant.n_aug(), p = plant.p();
  if (Lbar.rows() != N || Lbar.cols() != p)
    throw std::invalid_argument("ADFT filter: Lbar must be " + std::to_string(N) + "x" +
                                std::to_string(p) + ", found " + std::to_string(Lbar.rows()) + "x" +
                                std::to_string(Lbar.cols()));
  if (!Lbar.allFinite()) throw std::invalid_argument("ADFT filter: Lbar contains NaN or Inf");
  const Eigen::Index ng = plant.G.cols(), nh = plant.H.cols();
  AdftContinuous c;
  c.M = sys.Abar - Lbar * sys.Cbar;
  c.Gc.resize(N, p + ng + nh);
  c.Gc << Lbar, sys.Gbar, -Lbar * plant.H;
  return c;
}

namespace {

// Powers of two d with D^-1 M D balanced (row and column norms of each off-diagonal part within a
// factor of 2): the Parlett-Reinsch iteration of LAPACK's gebal, without permutations. A power-of-
// two similarity is exact, and the exponential of a balanced matrix needs fewer squarings (the
// filter's M mixes rad, rad/s and m/s^2, with entries from 1e-20 to 1e4).
Eigen::VectorXd balancing(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  Eigen::MatrixXd A = M;
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i)),
             r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double f = 1.0;
      while (c < r / 2 && f < 1e150) f *= 2, c *= 4;
      while (c >= r * 2 && f > 1e-150) f /= 2, c /= 4;
      if ((c + r) / f < 0.95 * s) {
        d[i] *= f, A.row(i) /= f, A.col(i) *= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

}  // namespace

AdftDiscretisation discretise(const AdftContinuous& c, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("ADFT filter: step dt must be a finite number > 0 s, found " +
                                std::to_string(dt));
  const Eigen::Index N = c.M.rows(), m = c.Gc.cols();
  // In long double (64-bit mantissa on x86-64), then rounded: the INS filter's slow modes turn an
  // error of 1e-15 in Phi into 1e-12 rad along a 300 s run (docs/codegen.md).
  using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::VectorXd d = balancing(c.M);
  const Eigen::VectorXd di = d.cwiseInverse();
  MatrixL Z = MatrixL::Zero(N + m, N + m);
  Z.topLeftCorner(N, N) =
      (di.asDiagonal() * c.M * d.asDiagonal()).cast<long double>() * static_cast<long double>(dt);
  Z.topRightCorner(N, m) =
      (di.asDiagonal() * c.Gc).cast<long double>() * static_cast<long double>(dt);
  const MatrixL E = Z.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(N, N).cast<double>(),
                        Gamma = E.topRightCorner(N, m).cast<double>();
  return {dt, d.asDiagonal() * Phi * di.asDiagonal(), d.asDiagonal() * Gamma};
}

AdftFilter::AdftFilter(const synthesis::Plant& plant, const Eigen::MatrixXd& Lbar, StateFunction g,
                       StateFunction h)
    : p_(plant), g_(std::move(g)), h_(std::move(h)), cont_(adft_continuous(plant, Lbar)) {
  if (p_.G.cols() > 0 && !g_)
    throw std::invalid_argument("ADFT filter: G has columns but no function g was given");
  if (p_.H.cols() > 0 && !h_)
    throw std::invalid_argument("ADFT filter: H has columns but no function h was given");
  x_ = Eigen::VectorXd::Zero(p_.n_aug());
}

void AdftFilter::reset(const Eigen::VectorXd& x0) {
  if (x0.size() != x_.size())
    throw std::invalid_argument("ADFT filter: reset state must have " + std::to_string(x_.size()) +
                                " entries");
  x_ = x0;
}

Eigen::VectorXd AdftFilter::predicted_output(const Eigen::VectorXd& s) const {
  const int nx = p_.nx(), nw = p_.nw(), nf = p_.nf();
  const Eigen::VectorXd x = s.head(nx);
  Eigen::VectorXd yh = p_.C * x + p_.D * s.segment(nx, nw) + p_.Df * s.tail(nf);
  if (p_.H.cols() > 0) yh += p_.H * h_(x);
  return yh;
}

Eigen::VectorXd AdftFilter::derivative(const Eigen::VectorXd& s, const Eigen::VectorXd& y) const {
  return cont_.M * s + cont_.Gc * inputs(s, y);
}

Eigen::VectorXd AdftFilter::inputs(const Eigen::VectorXd& s, const Eigen::VectorXd& y) const {
  const Eigen::Index p = y.size(), ng = p_.G.cols(), nh = p_.H.cols();
  Eigen::VectorXd u(p + ng + nh);
  u.head(p) = y;
  const Eigen::VectorXd x = s.head(p_.nx());
  if (ng > 0) u.segment(p, ng) = g_(x);
  if (nh > 0) u.tail(nh) = h_(x);
  return u;
}

void AdftFilter::step(const Eigen::VectorXd& y, double dt) {
  if (y.size() != p_.p())
    throw std::invalid_argument("ADFT filter: y must have " + std::to_string(p_.p()) +
                                " entries, found " + std::to_string(y.size()));
  if (dt != disc_.dt) disc_ = discretise(cont_, dt);
  x_ = disc_.Phi * x_ + disc_.Gamma * inputs(x_, y);
}

}  // namespace filtersynth::filters
