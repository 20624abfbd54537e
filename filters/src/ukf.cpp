#include "filtersynth/filters/ukf.hpp"

#include <stdexcept>

namespace filtersynth::filters {
namespace {

bool is_spd(const Eigen::MatrixXd& M) {
  if ((M - M.transpose()).norm() > 1e-12 * (1 + M.norm())) return false;
  return Eigen::LLT<Eigen::MatrixXd>(M).info() == Eigen::Success;
}

}  // namespace

Ukf::Ukf(UkfModel model) : m_(std::move(model)) {
  const auto n = m_.P0.rows();
  if (!m_.f || !m_.h) throw std::invalid_argument("UKF: f and h must be given");
  if (n < 1 || m_.P0.cols() != n || m_.Q.rows() != n || m_.Q.cols() != n)
    throw std::invalid_argument("UKF: P0 and Q must be n x n with n >= 1");
  if (m_.R.rows() < 1 || m_.R.cols() != m_.R.rows())
    throw std::invalid_argument("UKF: R must be square and non-empty");
  if (!is_spd(m_.P0)) throw std::invalid_argument("UKF: P0 must be symmetric positive definite");
  if (!is_spd(m_.R)) throw std::invalid_argument("UKF: R must be symmetric positive definite");
  if (!(m_.alpha > 0)) throw std::invalid_argument("UKF: alpha must be > 0");
  lambda_ = m_.alpha * m_.alpha * (double(n) + m_.kappa) - double(n);
  if (!(double(n) + lambda_ > 0))
    throw std::invalid_argument("UKF: n + lambda must be > 0 (choose alpha, kappa)");
  wm_ = Eigen::VectorXd::Constant(2 * n + 1, 0.5 / (double(n) + lambda_));
  wc_ = wm_;
  wm_[0] = lambda_ / (double(n) + lambda_);
  wc_[0] = wm_[0] + (1 - m_.alpha * m_.alpha + m_.beta);
  x_ = Eigen::VectorXd::Zero(n);
  P_ = m_.P0;
}

void Ukf::reset(const Eigen::VectorXd& x0) {
  if (x0.size() != x_.size())
    throw std::invalid_argument("UKF: reset state must have " + std::to_string(x_.size()) +
                                " entries");
  x_ = x0, P_ = m_.P0, healthy_ = true;
}

bool Ukf::sqrt_cov(const Eigen::MatrixXd& P, Eigen::MatrixXd* S) {
  Eigen::MatrixXd Ps = 0.5 * (P + P.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(Ps);
  if (llt.info() != Eigen::Success) {
    ++repairs_;
    Ps.diagonal().array() += 1e-12 * Ps.diagonal().cwiseAbs().maxCoeff() + 1e-300;
    llt.compute(Ps);
    if (llt.info() != Eigen::Success) return false;
  }
  *S = llt.matrixL();
  return true;
}

void Ukf::step(const Eigen::VectorXd& y, double dt) {
  if (!healthy_) return;
  const auto n = x_.size(), p = m_.R.rows();
  Eigen::MatrixXd S;
  if (!sqrt_cov(P_, &S)) {
    healthy_ = false;
    return;
  }
  const double c = std::sqrt(double(n) + lambda_);
  Eigen::MatrixXd X(n, 2 * n + 1);
  X.col(0) = x_;
  for (Eigen::Index i = 0; i < n; ++i)
    X.col(1 + i) = x_ + c * S.col(i), X.col(1 + n + i) = x_ - c * S.col(i);
  // Predict: RK4 per sigma point.
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const Eigen::VectorXd x = X.col(j);
    const Eigen::VectorXd k1 = m_.f(x), k2 = m_.f(x + 0.5 * dt * k1), k3 = m_.f(x + 0.5 * dt * k2),
                          k4 = m_.f(x + dt * k3);
    X.col(j) = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  Eigen::VectorXd xp = X * wm_;
  Eigen::MatrixXd Pp = m_.Q * dt;
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    Pp += wc_[j] * (X.col(j) - xp) * (X.col(j) - xp).transpose();
  // Update with re-drawn sigma points around the prediction.
  if (!sqrt_cov(Pp, &S)) {
    healthy_ = false;
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i)
    X.col(1 + i) = xp + c * S.col(i), X.col(1 + n + i) = xp - c * S.col(i);
  X.col(0) = xp;
  Eigen::MatrixXd Y(p, X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j) Y.col(j) = m_.h(X.col(j));
  const Eigen::VectorXd yp = Y * wm_;
  Eigen::MatrixXd Pyy = m_.R, Pxy = Eigen::MatrixXd::Zero(n, p);
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    Pyy += wc_[j] * (Y.col(j) - yp) * (Y.col(j) - yp).transpose();
    Pxy += wc_[j] * (X.col(j) - xp) * (Y.col(j) - yp).transpose();
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Pyy);
  if (ldlt.info() != Eigen::Success) {
    healthy_ = false;
    return;
  }
  const Eigen::MatrixXd K = ldlt.solve(Pxy.transpose()).transpose();
  x_ = xp + K * (y - yp);
  P_ = Pp - K * Pyy * K.transpose();
  if (!x_.allFinite() || !P_.allFinite()) healthy_ = false;
}

}  // namespace filtersynth::filters
