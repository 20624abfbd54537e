#pragma once
// Tolerance helpers returning ::testing::AssertionResult; sizes, NaN and Inf are checked first.

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>

namespace filtersynth::testing {

/// |a - b| <= abs_tol + rel_tol * max(|a|, |b|) entry by entry.
inline ::testing::AssertionResult MatricesNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               double abs_tol, double rel_tol = 0.0) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure()
           << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  }
  if (!a.allFinite() || !b.allFinite())
    return ::testing::AssertionFailure() << "NaN or Inf present";
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double tol = abs_tol + rel_tol * std::max(std::abs(a(i, j)), std::abs(b(i, j)));
      if (std::abs(a(i, j) - b(i, j)) > tol) {
        return ::testing::AssertionFailure() << "entry (" << i << "," << j << "): " << a(i, j)
                                             << " vs " << b(i, j) << " (tolerance " << tol << ")";
      }
    }
  return ::testing::AssertionSuccess();
}

/// |a - b| <= abs_tol + rel_tol * max(|a|, |b|).
inline ::testing::AssertionResult ScalarsNear(double a, double b, double abs_tol, double rel_tol) {
  if (!std::isfinite(a) || !std::isfinite(b))
    return ::testing::AssertionFailure() << a << " or " << b << " not finite";
  const double tol = abs_tol + rel_tol * std::max(std::abs(a), std::abs(b));
  if (std::abs(a - b) > tol) {
    return ::testing::AssertionFailure()
           << a << " vs " << b << ": difference " << std::abs(a - b) << " > " << tol;
  }
  return ::testing::AssertionSuccess();
}

/// Largest eigenvalue of a symmetric matrix (Eigen's self-adjoint solver).
inline double MaxEigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

}  // namespace filtersynth::testing
