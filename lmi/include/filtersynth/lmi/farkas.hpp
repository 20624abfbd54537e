#pragma once
// Certificates of infeasibility (Farkas) for F_j(x) = F_j0 + sum_i x_i F_ji < 0, checked in the
// user's data, independently of the back-end that found them.
//
// If Y_j >= 0 (not all 0), r_i = sum_j tr(Y_j F_ji) and b = sum_j tr(Y_j F_j0) > 0, then every
// x with F(x) < 0 has 0 > sum_j tr(Y_j F_j(x)) = b + r'x >= b - ||r|| ||x||, i.e. ||x|| > b/||r||:
// no strictly feasible point lies in the ball of radius b / ||r|| (everywhere, when r = 0). Since
// the canonical LMIs are strict, b >= 0 with r = 0 (to rounding) suffices: the certificate of a
// homogeneous LMI such as A'P + PA < 0, P > 0 with A unstable.

#include "filtersynth/lmi/sdp.hpp"

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// The independent check of a Farkas certificate (see the file comment).
struct FarkasCheck {
  double min_eigenvalue = 0.0;  ///< Smallest eigenvalue over the Y_j as given, before clipping.
  double value = 0.0;           ///< b = sum_j tr(Y_j F_j0), with Y clipped to Y >= 0, tr Y = 1.
  double residual = 0.0;        ///< ||r||_2, r_i = sum_j tr(Y_j F_ji), same Y.
  /// b / ||r||: no strictly feasible x with ||x|| below it (+inf when r = 0).
  double proven_radius = 0.0;
  /// With Y clipped to the PSD cone: b > 0 beyond rounding (a ball of radius b/||r|| holds no
  /// strictly feasible point), or b >= 0 with r at rounding level (no strictly feasible point).
  bool passed = false;
  /// Both at once: no strictly feasible x to working accuracy, however far out. What a path
  /// may stop on before its ball has grown. "r at rounding level" is tested per variable,
  /// |r_i| <= eps sum_j ||Y_j|| ||F_ji|| (a lumped test would let a variable with small
  /// coefficients carry a pairing that is real for it).
  bool everywhere = false;
  std::string summary;  ///< One line for messages.
};

/// Clips each Y_j to the PSD cone (eigenvalues below 0 set to 0), normalises sum_j tr(Y_j) to 1
/// and evaluates b, r in p's own data. Y_j: N x N (dense blocks) or N x 1 (diagonal blocks).
FarkasCheck check_farkas(const SdpProblem& p, std::vector<Eigen::MatrixXd>* Y);

/// Moves Y towards the subspace sum_j tr(Y_j F_ji) = 0 (Frobenius projection with the Gram matrix
/// of the F_ji, rounds times), keeping what stays PSD: a back-end's approximate certificate made
/// as exact as the arithmetic allows. Skipped (Y unchanged) above max_variables variables.
void refine_farkas(const SdpProblem& p, std::vector<Eigen::MatrixXd>* Y, int rounds = 2,
                   int max_variables = 1000);

}  // namespace filtersynth::synthesis
