#pragma once
// The one Jacobi (diagonal) scaling of the project, and the one definiteness test built on it.
//
// For a symmetric M, D = diag(|M_ii|)^{-1/2} (1 where M_ii = 0) gives the congruence D M D, which
// has M's inertia (Sylvester) and a unit diagonal: the test "M < 0" is decided on D M D, whose
// eigenvalues are not drowned by entries spanning decades. The Schur complements of the
// back-ends use the same D for their factorisations.

#include <Eigen/Dense>

namespace filtersynth::synthesis {

/// D_i = |d_i|^{-1/2} for d_i != 0 and finite, else 1 (d is a matrix diagonal).
Eigen::VectorXd jacobi_scaling(const Eigen::VectorXd& diagonal);

/// The eigenvalue extremes of D M D (M symmetrised), D = jacobi_scaling(M.diagonal()).
struct JacobiScaledSpectrum {
  double max_eigenvalue = 0.0;  ///< lambda_max(D M D): < 0 iff M < 0.
  double min_eigenvalue = 0.0;  ///< lambda_min(D M D).
  /// |lambda_min| / |lambda_max|: the condition number of -D M D when M < 0.
  double frobenius_norm = 0.0;  ///< ||D M D||_F, the scale of its rounding errors.
  [[nodiscard]] double condition() const;
};
JacobiScaledSpectrum jacobi_scaled_spectrum(const Eigen::MatrixXd& M);

/// The project's definition of "an LMI F < 0 holds strictly at a point": the largest eigenvalue
/// of F, or of its Jacobi-scaled form, lies below the rounding level of its evaluation (see
/// LmiMargin in solver.hpp for how the levels are computed). Every check of an LMI -- the solver
/// results, the design certificates, `filtersynth certify` -- goes through this.
bool strictly_negative(double max_eigenvalue, double rounding, double scaled_max_eigenvalue,
                       double scaled_rounding);
/// The same test for a matrix evaluated densely from a formula: lambda_max(D M D) below
/// kRoundingFactor * eps * ||D M D||_F.
bool strictly_negative(const JacobiScaledSpectrum& s);

/// Rounding levels are this many machine epsilons times a Frobenius norm (see LmiMargin).
inline constexpr double kRoundingFactor = 64.0;

}  // namespace filtersynth::synthesis
