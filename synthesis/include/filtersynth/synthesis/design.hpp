#pragma once
// From a plant to a certified filter gain: supply-rate presets, LMI (29) in scaled units, the
// objective, the solve, gain recovery Lbar = P2^{-1} R1 (Theorem 1) and the certificates.
// docs/theorem1.md has the derivation and the decisions.

#include "filtersynth/synthesis/certificates.hpp"
#include "filtersynth/synthesis/plant.hpp"
#include "filtersynth/synthesis/solver.hpp"
#include "filtersynth/synthesis/theorem1.hpp"

#include <string>

namespace filtersynth::synthesis {

/// A (Q, S, R) supply rate with R = R0 + gamma Rg (Definition 4 subtracts gamma I).
struct SupplyRate {
  std::string setting = "hinf";  ///< "hinf", "passive", "dissipative" or "custom".
  double theta = 1.0;            ///< Family parameter (see make_supply_rate).
  Matrix Q, S, R0, Rg;
};

/// Presets for nz performance outputs and nd disturbances (notes, section 3):
///  - "hinf": Q = -I, S = 0, R = 2 gamma I (Remark 2), so ||z_d||^2 < gamma ||dbar||^2;
///  - "dissipative" with theta in [0, 1]: Q = -theta I, S = (1 - theta) S0, R = 2 gamma I, which is
///    "hinf" at theta = 1 and "passive" at theta = 0;
///  - "passive": theta = 0 (the literal Q = 0, S = I, R = 0 of Remark 2 makes the (5,5) block
///    +gamma I, never negative, and needs nz = nd; this is passivity with level gamma).
/// S0 defaults to the nz x nd matrix with ones on its diagonal.
/// @throws std::invalid_argument on an unknown setting, theta outside [0, 1] or a wrongly sized S0.
SupplyRate make_supply_rate(const std::string& setting, double theta, int nz, int nd, const Matrix& S0 = Matrix());

/// What to minimise.
enum class Objective {
  kGamma,     ///< gamma (the paper's Section 4).
  kCost,      ///< X(0)' P1 X(0), the guaranteed cost bound (28).
  kWeighted,  ///< w_gamma gamma + w_cost X(0)' P1 X(0).
};

/// "gamma", "cost", "weighted". @throws std::invalid_argument otherwise.
Objective parse_objective(const std::string& s);
std::string to_string(Objective o);

/// Everything that selects one design besides the plant.
struct DesignOptions {
  double alpha = 20.0, lambda1 = 0.013211, lambda2 = 0.013211;  ///< Section 4's values.
  SupplyRate supply;  ///< Empty Q means make_supply_rate("hinf", ...) for the plant's sizes.
  Objective objective = Objective::kGamma;
  double weight_gamma = 1.0, weight_cost = 1.0;
  /// sigma >= 0 (1/s): LMI (29) is written for Abar + sigma I, which certifies every closed-loop
  /// error pole left of -sigma (the linear part decays at least like exp(-sigma t)).
  double decay_rate = 0.0;
  Theorem1Options theorem;  ///< lambdas free, gain bound (in scaled units).
  Units units;              ///< Empty vectors: identity.
  /// kappa > 0: LMI (29) is solved in the exactly equivalent form with Cd, C2, S scaled by
  /// 1/sqrt(kappa), R0, lambda1, lambda2 by 1/kappa, whose solution is (P1, P2, R1, gamma)/kappa
  /// (the LMI is homogeneous of degree 1 in all of them together). It brings the variables to
  /// O(1) when the natural Lyapunov matrices are large (slow plants: the INS needs about 1e8).
  /// 0 means automatic_supply_scale() (measured on the INS problem: it made the solve worse,
  /// so the default is 1).
  double supply_scale = 1.0;
  /// Certificates: settling of the state indices `settle_states` to `settle_fraction` of their
  /// initial norm from X(0), simulated over `settle_horizon` seconds.
  std::vector<int> settle_states;
  double settle_fraction = 0.05, settle_horizon = 600.0;
  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// Certificates written into every result (computed after the solve, from the gain alone).
struct Certificates {
  Vector poles_real, poles_imag;       ///< Eigenvalues of Abar - Lbar Cbar.
  double slowest_pole = 0.0;           ///< max Re (1/s); < 0 means stable.
  bool stable = false;
  HinfNorm hinf;                       ///< Of the linear error system dbar -> z_d.
  double hinf_squared = 0.0;
  bool hinf_within_gamma = false;      ///< hinf^2 <= gamma (meaningful for "hinf").
  DissipativityCheck dissipativity;
  double j2 = 0.0;                     ///< Exact J2 from X(0) (linear part), or 0 without X(0).
  double cost_bound = 0.0;             ///< X(0)' P1 X(0).
  bool j2_within_bound = false;
  double settling_time = -1.0;         ///< s; -1 if not settled within the horizon.
  double gain_norm = 0.0;              ///< ||Lbar||_2 (user's units).
  double lmi_condition = 0.0;          ///< cond of -(29) at the solution after Jacobi scaling.
  double lmi_max_eigenvalue = 0.0;     ///< Largest eigenvalue of Jacobi-scaled (29) (< 0 passes).
  bool passed = false;                 ///< stable && dissipativity && J2 && LMI check.
};

/// A design: status, gamma, the variables and the gain, all in the user's units.
struct Design {
  SolutionStatus status = SolutionStatus::kNotSolved;
  std::string message;
  double gamma = 0.0, objective = 0.0, lambda1 = 0.0, lambda2 = 0.0;
  Matrix P1, P2, R1, Lbar, L, K1, K2;
  SupplyRate supply;
  Certificates certificates;
  int iterations = 0;
  double seconds = 0.0;
  double supply_scale = 1.0;  ///< The kappa used (DesignOptions::supply_scale).
  /// A strictly feasible point well inside LMI (29) in the program's scalar layout (SdpResult::
  /// interior; empty when none was found): the warm start for a nearby design (synthesize's last
  /// argument).
  Vector interior_point;
  /// The solver's point satisfies LMI (29) strictly (independently re-checked), even when the
  /// status is not solved because optimality could not be certified. Theorem 1's guarantees
  /// (stability, dissipativity at this gamma, J2 <= X(0)'P1 X(0)) hold at any feasible point.
  bool feasible = false;
  [[nodiscard]] bool is_success() const {
    return status == SolutionStatus::kSolved || status == SolutionStatus::kSolvedInaccurate;
  }
  /// A gain that can be deployed: solved, or a feasible point whose certificates all passed.
  [[nodiscard]] bool is_usable() const { return (is_success() || feasible) && certificates.passed; }
};

/// The Theorem1Matrices for sys in scaled units, with Abar shifted by sigma I.
Theorem1Matrices theorem1_matrices(const AugmentedSystem& scaled, const SupplyRate& supply, double decay_rate);

/// Largest eigenvalue of D^{-1} M D^{-1}, D = sqrt(|diag M|) (a congruence: same inertia as M),
/// and its condition number. How an external checker tests M < 0 when entries span decades.
std::pair<double, double> scaled_max_eigenvalue(const Matrix& M);

/// LMI (29) evaluated at (P1, P2, R1, gamma) in whatever units sys is in (dense, from the
/// formula, independent of the LMI builder); used by the certificates and `filtersynth certify`.
Matrix evaluate_lmi29(const Theorem1Matrices& m, const Matrix& P1, const Matrix& P2, const Matrix& R1, double gamma,
                      double alpha, double lambda1, double lambda2);

/// Default kappa for DesignOptions::supply_scale: 10^round(log10(1 / r^2)) with r the slowest
/// non-zero open-loop rate of Abar (scaled units) or the decay rate if smaller; at least 1.
double automatic_supply_scale(const AugmentedSystem& scaled, double decay_rate);

/// LMI (29) as solved by synthesize: in scaled units, with the supply scaling and the objective.
struct DesignProgram {
  DesignOptions options;  ///< With defaults filled in (supply rate, units).
  double kappa = 1.0;     ///< The supply scaling used.
  std::unique_ptr<Theorem1Program> theorem;
};
/// Builds the program synthesize solves (for export-sdpa and tests). @throws std::invalid_argument.
DesignProgram build_design_program(const AugmentedSystem& sys, const DesignOptions& options);

/// Builds and solves LMI (29) for sys with the options, recovers the gain and computes the
/// certificates. Never throws for numerical trouble (see Design::status); throws
/// std::invalid_argument for invalid input. `warm_start`: a previous Design::interior_point for the same
/// plant and units (other alpha, lambdas or supply rate), handed to SdpSolver::solve_from.
Design synthesize(const AugmentedSystem& sys, const DesignOptions& options, const SdpSolver& solver,
                  const Vector& warm_start = Vector());

/// Certificates of an arbitrary gain for sys (user's units) against the supply rate and gamma.
Certificates certify(const AugmentedSystem& sys, const DesignOptions& options, const SupplyRate& supply,
                     const Matrix& Lbar, const Matrix& P1, const Matrix& P2, const Matrix& R1, double gamma,
                     double lambda1, double lambda2);

/// Time after which ||x_idx(t)|| <= fraction ||x_idx(0)|| for the rest of [0, horizon], for
/// x' = A x, x(0) = x0 (exact steps by the matrix exponential, dt = horizon / 6000); -1 if never.
double settling_time(const Matrix& A, const Vector& x0, const std::vector<int>& idx, double fraction, double horizon);

}  // namespace filtersynth::synthesis
