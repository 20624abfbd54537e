#pragma once
// Certificates of a synthesised filter, computed from the closed-loop error system alone and
// independently of the LMI solver: stability, the H-infinity norm (Bruinsma-Steinbuch Hamiltonian
// bisection), a frequency-domain (Q, S, R)-dissipativity check, the guaranteed cost J2 from X(0)
// and a sampling check of the Lipschitz bounds (18)-(19).

#include "filtersynth/lmi/expression.hpp"

#include <complex>
#include <functional>

namespace filtersynth::synthesis {

/// Result of hinf_norm.
struct HinfNorm {
  double value = 0.0;           ///< ||G||_inf = sup_w sigma_max(G(jw)); +inf if A is not Hurwitz.
  double peak_frequency = 0.0;  ///< rad/s at which the supremum is (approximately) reached.
  double lower = 0.0, upper = 0.0;  ///< Bracket: lower is attained at peak_frequency.
  int iterations = 0;
  bool stable = true;  ///< False when A has an eigenvalue with Re >= 0.
};

/// G(jw) = C (jw I - A)^{-1} B + D.
Eigen::MatrixXcd frequency_response(const Matrix& A, const Matrix& B, const Matrix& C,
                                    const Matrix& D, double w);

/// H-infinity norm of (A, B, C, D) to relative accuracy tol by the Bruinsma-Steinbuch algorithm
/// (Systems & Control Letters 14, 1990): the Hamiltonian
///   H(g) = [A - B R^-1 D'C, -g B R^-1 B'; g C' S^-1 C, -(A - B R^-1 D'C)'],
///   R = D'D - g^2 I, S = DD' - g^2 I,
/// has an eigenvalue j w iff g is a singular value of G(jw); the lower bound is raised to the peak
/// of sigma_max at the midpoints of the imaginary-axis eigenvalues until none remain at
/// (1 + 2 tol) times it. A final check on a logarithmic grid (and the pole frequencies) guards
/// the imaginary-axis test. @throws std::invalid_argument on inconsistent sizes or NaN/Inf.
HinfNorm hinf_norm(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
                   double tol = 1e-10);

/// Frequency-domain (Q, S, R)-dissipativity of the stable system z = G(s) d (Definition 2 for
/// zero initial state): Pi(w) = G*QG + G*S + S'G + R - gamma I must be positive definite for all
/// w. Sampled on a grid; reports the smallest eigenvalue found.
struct DissipativityCheck {
  double min_eigenvalue = 0.0;  ///< min over the grid of lambda_min(Pi(w)).
  double at_frequency = 0.0;    ///< rad/s where it occurs.
  int frequencies = 0;          ///< Grid size.
  bool passed = false;          ///< min_eigenvalue > 0.
};

/// Samples Pi(w) at w = 0, the pole magnitudes, extra_frequencies and a log grid over
/// [1e-3 min |pole|, 1e3 max |pole|]. Rm is R - gamma I (nd x nd).
DissipativityCheck check_dissipativity(const Matrix& A, const Matrix& B, const Matrix& C,
                                       const Matrix& Q, const Matrix& S, const Matrix& Rm,
                                       const std::vector<double>& extra_frequencies = {});

/// J2 = int_0^inf ||C2 X(t)||^2 dt for X' = A X, X(0) = x0, computed exactly as x0' Wo x0 with
/// A' Wo + Wo A + C2'C2 = 0 (Kronecker form, A Hurwitz). Returns +inf if A is not Hurwitz.
double guaranteed_cost(const Matrix& A, const Matrix& C2, const Vector& x0);

/// ||G||_2^2 of G(s) = C (sI - A)^{-1} B: tr(C Wc C') with A Wc + Wc A' + B B' = 0 (Kronecker
/// form, A Hurwitz), the steady-state variance of C x for x' = A x + B w with unit white noise w.
/// Returns +inf if A is not Hurwitz. @throws std::invalid_argument on inconsistent sizes.
double h2_norm_squared(const Matrix& A, const Matrix& B, const Matrix& C);

/// Largest ratio ||f(x1) - f(x2)|| / ||U (x1 - x2)|| over `samples` random pairs in the box
/// [lower, upper] (uniform, seeded). A value <= 1 means the Lipschitz bound (18)/(19) held on
/// every sample; +inf means f changed where U (x1 - x2) = 0.
double lipschitz_ratio(const std::function<Vector(const Vector&)>& f, const Matrix& U,
                       const Vector& lower, const Vector& upper, int samples, unsigned seed);

}  // namespace filtersynth::synthesis
