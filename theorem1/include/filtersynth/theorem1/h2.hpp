#pragma once
// The H2 (noise) channel of the error system (23): white noise wn (intensity Wn) through Bn and
// measurement noise v (intensity V), X' = A_c X + Bn wn - Lbar v, and a bound on the steady-state
// covariance trace E||Cz X||^2 = ||T_h||_2^2. LMIs (H1)-(H3) of docs/regions_h2.md, section 3,
// share Theorem 1's slack P2 (so Lbar = P2^{-1} R1 stays the gain) and use their own Lyapunov
// matrix Xh, or Theorem 1's P1 when `common_lyapunov`.

#include "filtersynth/theorem1/lmi29.hpp"
#include "filtersynth/theorem1/plant.hpp"

#include <optional>

namespace filtersynth::synthesis {

/// The H2 channel in the user's units. Empty matrices take the defaults given.
struct H2Channel {
  Matrix noise_input;            ///< Bn, N x k (augmented coordinates); empty: Ebar = [0; E; 0].
  Matrix noise_intensity;        ///< Wn, k x k, positive semidefinite; empty: I.
  Matrix measurement_intensity;  ///< V, p x p, positive semidefinite; empty: 0.
  /// Cz, nh x N or nh x (nx + nw) (padded with zeros for the fault states); no rows: no channel.
  Matrix output;
  double bound = 0.0;            ///< > 0: impose ||T_h||_2^2 < bound (a variance).
  bool common_lyapunov = false;  ///< Xh = P1 (mixed H2/H-infinity with one Lyapunov matrix).
  double epsilon = 0.0;          ///< Dilation scalar of (H1); 0: Theorem 1's alpha.
  /// True when the channel has outputs.
  bool enabled() const { return output.rows() > 0; }
};

/// The channel with the defaults filled in and Cz padded to N columns, checked against sys.
/// @throws std::invalid_argument naming the field, the expected and the found size, or a
///         matrix that is not positive semidefinite.
H2Channel resolve_h2(const H2Channel& channel, const AugmentedSystem& sys);

/// A resolved channel in solver units (X = T Xs, y = Sy^{-1} ys, docs/theorem1.md "Units"),
/// with Cz divided by sqrt(kappa) and the bound by kappa (the supply scaling).
H2Channel scale_h2(const H2Channel& resolved, const Units& units, double kappa);

/// Bw = [Bn Wn^{1/2}, -Lbar V^{1/2}]: the closed loop's noise input matrix for unit intensity.
Matrix h2_noise_matrix(const H2Channel& resolved, const Matrix& Lbar);

/// The variables of the H2 channel in a Theorem 1 program.
struct H2Variables {
  Expr Xh;       ///< Its Lyapunov matrix (a new variable, or P1).
  Variable Z;    ///< (k + p) x (k + p); tr Z bounds ||T_h||_2^2.
  Expr trace_Z;  ///< tr Z (1 x 1).
  /// Xh as a variable when it is separate; empty when it is P1 (common Lyapunov matrix).
  std::optional<Variable> own_Xh;
};

/// Adds (H1) "h2.lyapunov", Xh > 0 "h2.Xh>0" (separate only), (H2) "h2.covariance" and, with a
/// bound, (H3) "h2.bound" to t, for a scaled, resolved channel; eps > 0.
/// @throws std::invalid_argument on sizes or eps <= 0.
H2Variables add_h2_lmis(Theorem1Program& t, const Matrix& Abar, const Matrix& Cbar,
                        const H2Channel& scaled, double eps);

/// Exact ||T_h||_2^2 = tr(Cz Sigma Cz') of the closed loop with gain Lbar (A_c Sigma + Sigma A_c'
/// + Bw Bw' = 0, solved by SLICOT SB03MD), in the units of sys and the channel; +inf if A_c is
/// not Hurwitz.
double closed_loop_h2_squared(const AugmentedSystem& sys, const Matrix& Lbar,
                              const H2Channel& resolved);

/// Certificate of the H2 channel.
struct H2Check {
  bool enabled = false;
  double squared = 0.0;  ///< Exact ||T_h||_2^2 (Lyapunov equation).
  double claimed = 0.0;  ///< The solve's bound tr Z (0: not known).
  double imposed = 0.0;  ///< The channel's bound (0: none).
  bool passed = true;  ///< squared <= claimed (if known) and < imposed (if any), to 1e-6 relative.
};

}  // namespace filtersynth::synthesis
