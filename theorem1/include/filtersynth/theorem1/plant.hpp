#pragma once
// The plant of eqs. (14)-(15) with explicit fault channels, and the augmented error system (23).
//
//   x'  = A x + G g(x) + B w + Bf wf + B1 d        (14), fault through Bf instead of B
//   y   = C x + H h(x) + D w + Df wf + D1 d
//   w'  = W w + E delta                             (15), sensor errors (Gauss-Markov)
//   wf' = Ff v, v unknown, treated as a disturbance  (the d/dt wf part of dbar; Ff = I default)
//
// The paper writes the fault through B and D (all nw sensor-error channels); with every channel
// the fault integrators are unobservable and LMI (29) is infeasible, so the fault enters through
// its own nf columns (Bf = B e_k, Df = D e_k for a fault on sensor k; notes, section 2).
//
// Augmented error state X = [x~ (nx); w~ (nw); wf~ (nf)], N = nx + nw + nf, eq. (23):
//   Abar = [A B Bf; 0 W 0; 0 0 0],  Cbar = [C D Df],  Gbar = [G; 0; 0],
//   Bbar1 = [B1 0; 0 0; 0 Ff],     Dbar1 = [D1 0],    dbar = [d; v],
//   U1bar = [U1 0 0], U2bar = [U2 0 0] (the nonlinearities depend on x only).

#include "filtersynth/lmi/expression.hpp"

#include <optional>
#include <string>

namespace filtersynth::synthesis {

/// A plant in the form (14)-(15). Sizes: A nx x nx, G nx x ng, B nx x nw, C p x nx, H p x nh,
/// D p x nw, W nw x nw, E nw x ne, B1 nx x nd0, D1 p x nd0, Bf nx x nf, Df p x nf, U1 ng x nx,
/// U2 nh x nx, Ff nf x nf, 1x1 (a scale) or empty (identity), Cd nz x N or nz x (nx + nw) (then
/// padded with zeros for the fault states, as the paper prints it), C2 likewise, X0 N or nx + nw
/// entries (optional). Any of ng, nh, nw, nf, nz, n2 may be 0. Units are the user's (the INS uses
/// rad, rad/s, m/s^2).
struct Plant {
  Matrix A, G, B, C, H, D, W, E, B1, D1, Bf, Df, U1, U2, Cd, C2;
  /// The fault-rate input gain, wf' = Ff v: sizes the fault's rate of change against d in the
  /// supply rate while wf keeps the units Bf gives it. nf x nf, or 1x1 for the same scale on
  /// every fault rate; empty: I, the paper's d/dt wf.
  Matrix Ff;
  std::optional<Vector> X0;  ///< Initial error for the guaranteed cost (28).

  int nx() const { return int(A.rows()); }
  int nw() const { return int(W.rows()); }
  int nf() const { return int(Bf.cols()); }
  int p() const { return int(C.rows()); }
  /// Augmented error-state dimension N = nx + nw + nf.
  int n_aug() const { return nx() + nw() + nf(); }

  /// Checks sizes and finiteness. @throws std::invalid_argument naming the matrix, the expected
  /// and the found size.
  void validate() const;
};

/// The matrices of the augmented error system (23), in the user's units.
struct AugmentedSystem {
  Matrix Abar, Cbar, Gbar, H, Bbar1, Dbar1, Ebar, U1, U2, Cd, C2;
  std::optional<Vector> X0;
  int nx = 0, nw = 0, nf = 0;
};

/// Assembles (23) from a validated plant. @throws std::invalid_argument from Plant::validate.
AugmentedSystem augment(const Plant& plant);

/// A change of units X = T Xs, y = Sy^{-1} ys with diagonal T > 0, Sy > 0 (d, z and the
/// nonlinearity values keep their units). LMI (29) for the scaled system is the congruence
/// diag(T, T, I, ...)' (29) diag(T, T, I, ...) of the original with P1s = T P1 T, P2s = T P2 T,
/// R1s = T R1 Sy^{-1}, so feasibility and gamma are unchanged; Lbar = T Lbar_s Sy.
struct Units {
  Vector state;   ///< Diagonal of T (N entries, > 0): the typical size of each error state.
  Vector output;  ///< Diagonal of Sy^{-1} (p entries, > 0): the typical size of each output.

  /// Identity units for N states and p outputs.
  static Units identity(int n, int p);
  /// @throws std::invalid_argument if sizes do not match sys or an entry is not finite and > 0.
  void validate(const AugmentedSystem& sys) const;
};

/// The augmented system in scaled units (see Units). X0 is mapped to T^{-1} X0.
AugmentedSystem to_scaled(const AugmentedSystem& sys, const Units& units);

/// Units that balance sys (docs/theorem1.md, "Balanced units"): starting from `start`, each
/// output row of [Cbar Dbar1 H] gets 2-norm 1, and the state scales t minimise
///   sum_{i != j} Abar_ij^2 t_j^2 / t_i^2 + sum_i ||row_i [Bbar1 Gbar Ebar X0]||^2 / t_i^2
///     + sum_i ||col_i [Cbar; Cd; C2; U1; U2]||^2 t_i^2,
/// Osborne's balancing of Abar extended by the input and output matrices (a function strictly
/// convex in log t wherever every state has an input and an output term). Its minimiser does
/// not depend on `start`, so the solver sees the same data whatever units the user wrote:
/// balanced_units(to_scaled(sys, D), I) = D^{-1} balanced_units(sys, I), to the iteration's
/// tolerance. A state without an input or without an output term keeps its start unit.
Units balanced_units(const AugmentedSystem& sys, const Units& start);

/// Names for the filter state blocks [x^; w^; wf^], used by the code generator's accessors.
/// Empty entry lists mean "no per-entry accessors".
struct StateLabels {
  std::string state_block = "plant_state", disturbance_block = "disturbance", fault_block = "fault";
  std::vector<std::string> state, disturbance, fault;
};

}  // namespace filtersynth::synthesis
