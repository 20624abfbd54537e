#pragma once
// The certificates on SLICOT, the reference library of the field (the one behind MATLAB's and
// python-control's routines; Debian's libslicot-dev): AB13DD for the H-infinity norm, SB03MD for
// Lyapunov equations and SB02OD for algebraic Riccati equations. The header is Eigen-only; the
// Fortran calls live in analysis/src/slicot.cpp. The project's own routines (lti_analysis.hpp)
// solve the same problems by other algorithms and are kept as the independent cross-check in
// tests/slicot_test.cpp (docs/theorem1.md, "Certificates").

#include "filtersynth/analysis/lti_analysis.hpp"

#include <stdexcept>
#include <string>

namespace filtersynth::synthesis::slicot {

/// A SLICOT routine returned INFO != 0. what() names the routine, INFO and SLICOT's meaning of
/// it, e.g. "SLICOT SB02OD failed (INFO = 5): ...". INFO < 0 (an illegal argument) is a bug in
/// the wrapper.
class SlicotError : public std::runtime_error {
 public:
  /// @param routine SLICOT name ("AB13DD"); info its INFO; meaning SLICOT's description of it.
  SlicotError(const std::string& routine, int info, const std::string& meaning);
  /// The routine that failed, e.g. "SB03MD".
  const std::string& routine() const { return routine_; }
  /// Its INFO (> 0: numerical failure; < 0: -INFO is the position of an illegal argument).
  int info() const { return info_; }

 private:
  std::string routine_;
  int info_;
};

/// ||G||_inf of G(s) = C (sI - A)^-1 B + D by AB13DD (DICO = 'C', JOBE = 'I', EQUIL = 'S':
/// balanced first, which the solver's scaled units need),
/// to relative accuracy tol; same contract as synthesis::hinf_norm: +inf with stable = false if
/// A has an eigenvalue with Re >= 0. lower = value (attained at peak_frequency, rad/s; +inf when
/// the supremum is reached only as w -> inf), upper = (1 + tol) value (AB13DD's stopping rule),
/// iterations = 0 (not reported by AB13DD). @throws std::invalid_argument on inconsistent sizes
/// or NaN/Inf, SlicotError when AB13DD fails.
HinfNorm hinf_norm(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
                   double tol = 1e-10);

/// X with A' X + X A + Q = 0 (SB03MD, DICO = 'C', TRANA = 'N': Bartels-Stewart on the real Schur
/// form of A); Q symmetric n x n. Pass A' for A X + X A' + Q = 0. The solution is unique iff no
/// two eigenvalues of A sum to zero. @throws std::invalid_argument on bad sizes or NaN/Inf,
/// SlicotError otherwise (INFO = n + 1: A and -A' have (nearly) common eigenvalues).
Matrix lyapunov(const Matrix& A, const Matrix& Q);

/// J2 = x0' Wo x0 with A' Wo + Wo A + C2' C2 = 0 (SB03MD after TB01ID balancing): same contract as
/// synthesis::guaranteed_cost (+inf if A is not Hurwitz, also when SB03MD finds A so close to
/// the imaginary axis that A and -A' share eigenvalues numerically). @throws
/// std::invalid_argument on bad sizes.
double guaranteed_cost(const Matrix& A, const Matrix& C2, const Vector& x0);

/// ||G||_2^2 of C (sI - A)^-1 B as tr(C Wc C') with A Wc + Wc A' + B B' = 0 (TB01ID balancing,
/// then one SB03MD solve, TRANA = 'T'): same contract as synthesis::h2_norm_squared (+inf if A is
/// not Hurwitz).
/// @throws std::invalid_argument on bad sizes.
double h2_norm_squared(const Matrix& A, const Matrix& B, const Matrix& C);

/// Stabilising solution of the discrete-time algebraic Riccati equation
///   X = A' X A - A' X B (R + B' X B)^-1 B' X A + Q
/// (SB02OD, DICO = 'D', deflating subspaces of the symplectic pencil); Q symmetric n x n, R
/// symmetric m x m. For a Kalman filter pass A = Phi', B = C': X is then the a-priori
/// steady-state covariance. @throws std::invalid_argument on bad sizes, SlicotError when
/// SB02OD fails (e.g. no stabilising solution: INFO = 4 or 5).
Matrix dare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R);

/// Stabilising solution of the continuous-time algebraic Riccati equation
///   A' X + X A - X B R^-1 B' X + Q = 0
/// (SB02OD, DICO = 'C'); R symmetric positive definite. For the Kalman-Bucy filter pass A', C'.
/// @throws std::invalid_argument on bad sizes, SlicotError when SB02OD fails.
Matrix care(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R);

}  // namespace filtersynth::synthesis::slicot
