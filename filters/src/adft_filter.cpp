#include "filtersynth/filters/adft_filter.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace filtersynth::filters {

AdftFilter::AdftFilter(const synthesis::Plant& plant, const Eigen::MatrixXd& Lbar, StateFunction g, StateFunction h)
    : p_(plant), L_(Lbar), g_(std::move(g)), h_(std::move(h)) {
  p_.validate();
  const int N = p_.n_aug();
  if (L_.rows() != N || L_.cols() != p_.p())
    throw std::invalid_argument("ADFT filter: Lbar must be " + std::to_string(N) + "x" + std::to_string(p_.p()) + ", found " +
                                std::to_string(L_.rows()) + "x" + std::to_string(L_.cols()));
  if (!L_.allFinite()) throw std::invalid_argument("ADFT filter: Lbar contains NaN or Inf");
  if (p_.G.cols() > 0 && !g_) throw std::invalid_argument("ADFT filter: G has columns but no function g was given");
  if (p_.H.cols() > 0 && !h_) throw std::invalid_argument("ADFT filter: H has columns but no function h was given");
  x_ = Eigen::VectorXd::Zero(N);
  const synthesis::AugmentedSystem sys = synthesis::augment(p_);
  rho_ = Eigen::EigenSolver<Eigen::MatrixXd>(sys.Abar - L_ * sys.Cbar, false).eigenvalues().cwiseAbs().maxCoeff();
}

int AdftFilter::substeps(double dt) const { return std::max(1, int(std::ceil(rho_ * dt / 1.5))); }

void AdftFilter::reset(const Eigen::VectorXd& x0) {
  if (x0.size() != x_.size()) throw std::invalid_argument("ADFT filter: reset state must have " + std::to_string(x_.size()) + " entries");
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
  const int nx = p_.nx(), nw = p_.nw(), nf = p_.nf();
  const Eigen::VectorXd x = s.head(nx), w = s.segment(nx, nw), wf = s.tail(nf);
  const Eigen::VectorXd innov = y - predicted_output(s);
  Eigen::VectorXd ds(s.size());
  Eigen::VectorXd dx = p_.A * x + p_.B * w + p_.Bf * wf;
  if (p_.G.cols() > 0) dx += p_.G * g_(x);
  ds.head(nx) = dx;
  ds.segment(nx, nw) = p_.W * w;
  ds.tail(nf).setZero();
  ds += L_ * innov;
  return ds;
}

void AdftFilter::step(const Eigen::VectorXd& y, double dt) {
  const int n = substeps(dt);
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd k1 = derivative(x_, y);
    const Eigen::VectorXd k2 = derivative(x_ + 0.5 * h * k1, y);
    const Eigen::VectorXd k3 = derivative(x_ + 0.5 * h * k2, y);
    const Eigen::VectorXd k4 = derivative(x_ + h * k3, y);
    x_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

}  // namespace filtersynth::filters
