#pragma once
// Theorem 1 of Cao, Guo & Chen (the seed paper): LMI (29) for the augmented error system (23),
//   X' = (Abar - Lbar Cbar) X + Gbar g(X) - Lbar H h(X) + (Bbar1 - Lbar Dbar1) dbar,
//   z_d = Cd X,  z_2 = C2 X,
// in general form (any dimensions, any supply rate (Q, S, R) with R affine in gamma).
//
// The (1,1) block is sym(P2 Abar - R1 Cbar) + lambda1 U1'U1 + lambda2 U2'U2, not the printed
// sym(P1 Abar - R1 Cbar): the proof adds 0 = 2 (X'P2 + alpha X'' P2)(A_c X - X' + ...), whose
// (X, X) term is sym(P2 A_c), and P2 A_c = P2 Abar - R1 Cbar holds only with R1 = P2 Lbar, the
// gain recovery Lbar = P2^{-1} R1 the theorem states. docs/theorem1.md has the derivation.
//
// Block layout (row/column order of (29)):
//   0: X (n)   1: X' (n)   2: g (ng)   3: h (nh)   4: dbar (nd)   5: z_d (Q_- rows)   6: z_2 (n2)

#include "filtersynth/lmi/program.hpp"
#include "filtersynth/theorem1/plant.hpp"
#include "filtersynth/theorem1/supply_rates.hpp"

#include <optional>

namespace filtersynth::synthesis {

/// The matrices that enter LMI (29). Sizes: Abar n x n, Cbar p x n, Gbar n x ng, H p x nh,
/// Bbar1 n x nd, Dbar1 p x nd, U1 ng x n, U2 nh x n, Cd nz x n, C2 n2 x n (C2 may have 0 rows),
/// Q nz x nz (negative semidefinite), S nz x nd, R = R0 + gamma * Rg (nd x nd, symmetric).
struct Theorem1Matrices {
  Matrix Abar, Cbar, Gbar, H, Bbar1, Dbar1, U1, U2, Cd, C2;
  Matrix Q, S, R0, Rg;

  /// Checks every size and symmetry and finiteness, and that Q is negative semidefinite.
  /// @throws std::invalid_argument naming the matrix, the expected and the found size.
  void validate() const;
};

/// Options of build_theorem1 beyond the paper's fixed-lambda LMI.
struct Theorem1Options {
  /// Make lambda1, lambda2 decision variables (> 0). They enter (29) linearly, so this is still
  /// an LMI; the paper fixes them. The parameters lambda1, lambda2 then only give start values.
  bool lambdas_free = false;
  /// If > 0: bound ||Lbar||_2 <= gain_bound by the sufficient pair of LMIs
  ///   P2 + P2' >= 2 mu I  (so sigma_min(P2) >= mu) and [-kappa mu I, R1; R1', -kappa mu I] <= 0
  /// (so ||R1|| <= kappa mu), with mu = gain_mu; then ||P2^-1 R1|| <= kappa.
  double gain_bound = 0.0;
  double gain_mu = 1.0;  ///< The mu above (> 0).
};

/// The decision variables and parameters of one Theorem 1 program.
struct Theorem1Program {
  /// Creates the variables for n augmented states and p outputs.
  Theorem1Program(int n, int p, double alpha_value, double lambda1_value, double lambda2_value,
                  bool lambdas_free);
  Program program;
  Variable P1;  ///< n x n symmetric, P1 > 0.
  Variable P2;  ///< n x n full (slack).
  Variable R1;  ///< n x p full; Lbar = P2^{-1} R1.
  Variable gamma;
  Parameter alpha, lambda1, lambda2;
  /// Scalar decision variables replacing lambda1, lambda2 when Theorem1Options::lambdas_free.
  std::optional<Variable> lambda1_var, lambda2_var;
  /// The factor Q_- with -Q = Q_-' Q_- (eigen-decomposition), as used in block (1,6).
  Matrix Qminus;
};

/// The factor Q_- of -Q = Q_-' Q_- (eq. (29)): diag(sqrt(mu)) V' from the eigen-decomposition
/// -Q = V diag(mu) V', rows with mu <= 1e-14 (1 + ||Q||) dropped; nz columns (0 rows if nz = 0).
Matrix qminus_factor(const Matrix& Q);

/// States of the error system (23) that nothing in LMI (29) excites: not reachable from the
/// columns of Gbar and Bbar1 through the sparsity graph of Abar (j -> i when Abar(i, j) != 0).
/// Structural, hence exact: Abar(U, not U) = 0, Gbar(U, :) = 0, Bbar1(U, :) = 0. In the paper's
/// INS these are the Gauss-Markov sensor-error states, which only E (the H2 noise) drives.
/// `inputs`: further input matrices (n rows each) whose columns excite states too, such as the
/// H2 channel's noise input.
std::vector<int> unexcited_states(const Theorem1Matrices& m,
                                  const std::vector<Matrix>& inputs = {});

/// Adds to t the unexcited-state face hint of build_theorem1 for a program that carries further
/// LMIs on the same slack P2: `inputs` are their input matrices (the H2 channel's noise input Bn,
/// in the program's units), `lyapunov` their own Lyapunov variables (the H2 channel's Xh, every
/// region's X), which move with P1 and P2 by the same t E X E'. In (H1) and the region LMIs (RD)
/// the rows U then change by the same kind of 2k x 2k matrix as (29)'s, with eps for alpha, and in
/// (H2) by +t E X E' (docs/theorem1.md, "Unexcited states"). Adds nothing without unexcited
/// states or when Abar(U, U) is not Hurwitz; presolve verifies the hint from the data.
void add_unexcited_face_hint(Theorem1Program& t, const Theorem1Matrices& m,
                             const std::vector<Matrix>& inputs,
                             const std::vector<Variable>& lyapunov);

/// Builds LMI (29) ("thm1") and P1 > 0 ("P1>0") with alpha, lambda1, lambda2 as parameters (their
/// values can be changed and the program re-solved). The objective is min gamma; callers may
/// replace it. With unexcited states U (unexcited_states) and M = Abar(U, U) Hurwitz, the program
/// carries the face hint P1, P2 -> + t E X E' (E the columns U of I, M'X + XM = -I): along it the
/// (X, X') rows of U in (29) change by (I2 (x) E) [sym(XM), a M'X; a XM, -2 a X] (I2 (x) E)' and
/// nothing else does, so it is a recession direction whenever that 2k x 2k matrix is negative
/// definite and the objective does not weigh P1 on U (gamma; X(0)'P1 X(0) with X(0) zero on U).
/// Presolve verifies it and then solves (29) on the excited states only, with the gain's rows U
/// zero (docs/theorem1.md, "Unexcited states"). @throws std::invalid_argument from
/// Theorem1Matrices::validate or on alpha <= 0, lambda <= 0.
std::unique_ptr<Theorem1Program> build_theorem1(const Theorem1Matrices& m, double alpha,
                                                double lambda1, double lambda2,
                                                const Theorem1Options& options = {});

/// The Theorem1Matrices for sys in scaled units, with Abar shifted by sigma I.
Theorem1Matrices theorem1_matrices(const AugmentedSystem& scaled, const SupplyRate& supply,
                                   double decay_rate);

/// LMI (29) evaluated at (P1, P2, R1, gamma) in whatever units sys is in (dense, from the
/// formula, independent of the LMI builder); used by the certificates and `filtersynth certify`.
Matrix evaluate_lmi29(const Theorem1Matrices& m, const Matrix& P1, const Matrix& P2,
                      const Matrix& R1, double gamma, double alpha, double lambda1, double lambda2);

}  // namespace filtersynth::synthesis
