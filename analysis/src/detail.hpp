#pragma once
// Helpers shared by the project's own routines (lti_analysis.cpp) and the SLICOT wrapper
// (slicot.cpp): both codes reject the same inputs with the same message, and sample the same
// frequencies where they sample at all.

#include "filtersynth/lmi/expression.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <stdexcept>
#include <string>

namespace filtersynth::synthesis::detail {

// Throws std::invalid_argument unless (A, B, C, D) have consistent sizes and finite entries.
inline void check_system(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D) {
  const auto n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != C.rows() ||
      D.cols() != B.cols()) {
    throw std::invalid_argument("system (A, B, C, D): inconsistent sizes A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", B " +
                                std::to_string(B.rows()) + "x" + std::to_string(B.cols()) + ", C " +
                                std::to_string(C.rows()) + "x" + std::to_string(C.cols()) + ", D " +
                                std::to_string(D.rows()) + "x" + std::to_string(D.cols()));
  }
  if (!A.allFinite() || !B.allFinite() || !C.allFinite() || !D.allFinite())
    throw std::invalid_argument("system (A, B, C, D): NaN or Inf entry");
}

// Largest singular value (0 for an empty matrix).
inline double sigma_max(const Eigen::MatrixXcd& G) {
  if (G.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0);
}

// Eigenvalues of A (none for an empty A, which Eigen's solver does not accept).
inline Eigen::VectorXcd poles(const Matrix& A) {
  if (A.rows() == 0) return Eigen::VectorXcd(0);
  return Eigen::EigenSolver<Matrix>(A, false).eigenvalues();
}

// Every pole strictly in the left half-plane (a NaN pole counts as not): the norms and costs are
// finite only then.
inline bool hurwitz(const Eigen::VectorXcd& lam) {
  for (auto l : lam)
    if (!(l.real() < 0)) return false;
  return true;
}

// Frequencies (rad/s) worth sampling sigma_max(G(jw)) at: 0, the poles' magnitudes and imaginary
// parts, and a log grid with per_decade points from 1e-3 min |pole| to 1e3 max |pole|.
inline std::vector<double> guard_frequencies(const Eigen::VectorXcd& lam, int per_decade) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  std::vector<double> w{0.0};
  for (auto l : lam) {
    const double m = std::abs(l);
    if (m > 0) lo = std::min(lo, m), hi = std::max(hi, m);
    w.push_back(m);
    w.push_back(std::abs(l.imag()));
  }
  if (!(hi > 0)) lo = hi = 1.0;
  const double a = std::log10(lo) - 3, b = std::log10(hi) + 3;
  const int k = std::max(2, int(std::ceil((b - a) * per_decade)));
  for (int i = 0; i <= k; ++i) w.push_back(std::pow(10.0, a + (b - a) * i / k));
  return w;
}

}  // namespace filtersynth::synthesis::detail
