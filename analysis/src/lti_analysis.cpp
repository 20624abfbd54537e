#include "filtersynth/analysis/lti_analysis.hpp"

#include "detail.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using detail::check_system;
using detail::guard_frequencies;
using detail::hurwitz;
using detail::poles;
using detail::sigma_max;

}  // namespace

Eigen::MatrixXcd frequency_response(const Matrix& A, const Matrix& B, const Matrix& C,
                                    const Matrix& D, double w) {
  const auto n = A.rows();
  Eigen::MatrixXcd M = -A.cast<std::complex<double>>();
  M.diagonal().array() += std::complex<double>(0.0, w);
  const Eigen::MatrixXcd X = M.partialPivLu().solve(B.cast<std::complex<double>>());
  (void)n;
  return C.cast<std::complex<double>>() * X + D.cast<std::complex<double>>();
}

HinfNorm hinf_norm(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double tol) {
  check_system(A, B, C, D);
  HinfNorm out;
  const auto n = A.rows(), m = B.cols(), p = C.rows();
  const Eigen::VectorXcd lam = poles(A);
  if (!hurwitz(lam)) {
    out.stable = false, out.value = out.lower = out.upper = kInf;
    return out;
  }
  const double dnorm = D.size() ? Eigen::JacobiSVD<Matrix>(D).singularValues()(0) : 0.0;
  if (n == 0 || m == 0 || p == 0) {
    out.value = out.lower = out.upper = dnorm;
    return out;
  }
  auto gain = [&](double w) { return sigma_max(frequency_response(A, B, C, D, w)); };

  // Initial lower bound (Bruinsma-Steinbuch, step 1): D, G(0), and the most resonant pole.
  double lb = std::max(dnorm, gain(0.0)), wpk = 0.0;
  {
    double best = -1.0, wp = 0.0;
    for (auto l : lam) {
      const double r = std::abs(l.imag() / l.real() / std::abs(l));
      if (l.imag() != 0.0 && r > best) best = r, wp = std::abs(l);
    }
    if (best < 0) {
      double mn = kInf;
      for (auto l : lam) mn = std::min(mn, std::abs(l));
      wp = mn;
    }
    const double gp = gain(wp);
    if (gp > lb) lb = gp, wpk = wp;
  }

  // Guard before every exit: the axis test can miss an eigenvalue that rounding pushed off the
  // axis, and is unreliable when g is close to ||D|| (R and S nearly singular: found by the
  // cross-check against SLICOT AB13DD in tests/slicot_test.cpp, a MIMO system with feedthrough
  // whose peak 0.2436 at 8.6 rad/s was missed for ||D|| = 0.2427). Raises lb when the grid
  // beats g.
  auto guard_raises = [&](double g) {
    double gmax = lb, wmax = wpk;
    for (double w : guard_frequencies(lam, 40)) {
      const double gw = gain(w);
      if (gw > gmax) gmax = gw, wmax = w;
    }
    if (!(gmax > g)) return false;
    lb = gmax, wpk = wmax;
    return true;
  };
  const Matrix I_m = Matrix::Identity(m, m), I_p = Matrix::Identity(p, p);
  const double scale = 1.0 + A.norm();
  for (int it = 0; it < 100; ++it) {
    out.iterations = it + 1;
    const double g = (1.0 + 2.0 * tol) * std::max(lb, 1e-300);
    const Matrix R = D.transpose() * D - g * g * I_m, S = D * D.transpose() - g * g * I_p;
    const Matrix Rinv = R.inverse(), Sinv = S.inverse();
    const Matrix Ah = A - B * Rinv * D.transpose() * C;
    Matrix Hm(2 * n, 2 * n);
    Hm << Ah, -g * B * Rinv * B.transpose(), g * C.transpose() * Sinv * C, -Ah.transpose();
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Matrix>(Hm, false).eigenvalues();
    std::vector<double> ws;
    const double hs = scale + Hm.norm();
    for (auto e : ev)
      if (std::abs(e.real()) <= 1e-10 * hs && e.imag() >= 0) ws.push_back(e.imag());
    std::sort(ws.begin(), ws.end());
    if (ws.empty()) {
      if (guard_raises(g)) continue;
      out.lower = lb, out.upper = g, out.value = lb, out.peak_frequency = wpk;
      return out;
    }
    if (ws.size() == 1) ws.insert(ws.begin(), 0.0);
    double best = lb, wbest = wpk;
    for (size_t i = 0; i + 1 < ws.size(); ++i) {
      const double w = 0.5 * (ws[i] + ws[i + 1]);
      const double gw = gain(w);
      if (gw > best) best = gw, wbest = w;
    }
    // Also evaluate at the crossing frequencies themselves (a single tangency has no midpoint).
    for (double w : ws) {
      const double gw = gain(w);
      if (gw > best) best = gw, wbest = w;
    }
    if (best <= lb) {
      // No progress: the crossings are within tol of the peak, or spurious (g near ||D||).
      if (guard_raises(g)) continue;
      out.lower = lb, out.upper = g, out.value = lb, out.peak_frequency = wpk;
      return out;
    }
    lb = best, wpk = wbest;
  }
  out.lower = lb, out.upper = kInf, out.value = lb, out.peak_frequency = wpk;
  return out;
}

DissipativityCheck check_dissipativity(const Matrix& A, const Matrix& B, const Matrix& C,
                                       const Matrix& Q, const Matrix& S, const Matrix& Rm,
                                       const std::vector<double>& extra) {
  check_system(A, B, C, Matrix::Zero(C.rows(), B.cols()));
  if (Q.rows() != C.rows() || Q.cols() != C.rows() || S.rows() != C.rows() ||
      S.cols() != B.cols() || Rm.rows() != B.cols() || Rm.cols() != B.cols())
    throw std::invalid_argument("check_dissipativity: Q must be nz x nz, S nz x nd and R nd x nd");
  DissipativityCheck out;
  std::vector<double> ws = guard_frequencies(poles(A), 20);
  ws.insert(ws.end(), extra.begin(), extra.end());
  const Eigen::MatrixXcd Qc = Q.cast<std::complex<double>>(), Sc = S.cast<std::complex<double>>(),
                         Rc = Rm.cast<std::complex<double>>();
  out.min_eigenvalue = kInf;
  for (double w : ws) {
    const Eigen::MatrixXcd G = frequency_response(A, B, C, Matrix::Zero(C.rows(), B.cols()), w);
    Eigen::MatrixXcd Pi = G.adjoint() * Qc * G + G.adjoint() * Sc + Sc.adjoint() * G + Rc;
    Pi = 0.5 * (Pi + Pi.adjoint()).eval();
    const double mn = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(Pi, Eigen::EigenvaluesOnly)
                          .eigenvalues()(0);
    if (mn < out.min_eigenvalue) out.min_eigenvalue = mn, out.at_frequency = w;
  }
  out.frequencies = int(ws.size());
  out.passed = out.min_eigenvalue > 0;
  return out;
}

double guaranteed_cost(const Matrix& A, const Matrix& C2, const Vector& x0) {
  const auto n = A.rows();
  if (A.cols() != n || C2.cols() != n || x0.size() != n)
    throw std::invalid_argument("guaranteed_cost: A must be n x n, C2 k x n and x0 of length n");
  if (!hurwitz(poles(A))) return kInf;
  // vec(A'W + WA) = (I kron A' + A' kron I) vec(W).
  const Matrix I = Matrix::Identity(n, n);
  Matrix K(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      K.block(i * n, j * n, n, n) = I(i, j) * A.transpose() + A(j, i) * I;
  const Matrix Q = C2.transpose() * C2;
  const Vector w = K.partialPivLu().solve(-Eigen::Map<const Vector>(Q.data(), n * n));
  const Eigen::Map<const Matrix> W(w.data(), n, n);
  return x0.dot(W * x0);
}

double h2_norm_squared(const Matrix& A, const Matrix& B, const Matrix& C) {
  const auto n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n)
    throw std::invalid_argument("h2_norm_squared: A must be n x n, B n x m and C p x n");
  if (!hurwitz(poles(A))) return kInf;
  // Wc of (A, B) is the observability Gramian of (A', B'): one guaranteed_cost solve per row of C.
  double total = 0.0;
  for (Eigen::Index i = 0; i < C.rows(); ++i)
    total += guaranteed_cost(A.transpose(), B.transpose(), Vector(C.row(i).transpose()));
  return total;
}

double lipschitz_ratio(const std::function<Vector(const Vector&)>& f, const Matrix& U,
                       const Vector& lower, const Vector& upper, int samples, unsigned seed) {
  if (lower.size() != upper.size() || U.cols() != lower.size())
    throw std::invalid_argument(
        "lipschitz_ratio: the box and U must have as many entries/columns as x");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto draw = [&] {
    Vector x(lower.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = lower[i] + (upper[i] - lower[i]) * u01(rng);
    return x;
  };
  double worst = 0.0;
  for (int k = 0; k < samples; ++k) {
    const Vector x1 = draw(), x2 = draw();
    const double num = (f(x1) - f(x2)).norm(), den = (U * (x1 - x2)).norm();
    if (den == 0.0) {
      if (num > 0.0) return kInf;
      continue;
    }
    worst = std::max(worst, num / den);
  }
  return worst;
}

}  // namespace filtersynth::synthesis
