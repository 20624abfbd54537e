#pragma once
// From a plant to a certified filter gain: supply-rate presets, LMI (29) in scaled units, the
// objective, the solve, gain recovery Lbar = P2^{-1} R1 (Theorem 1) and the certificates.
// docs/theorem1.md has the derivation and the decisions.

#include "filtersynth/lmi/solver.hpp"
#include "filtersynth/theorem1/certificates.hpp"
#include "filtersynth/theorem1/lmi29.hpp"
#include "filtersynth/theorem1/plant.hpp"

#include <optional>
#include <string>

namespace filtersynth::synthesis {

/// A design: status, gamma, the variables and the gain, all in the user's units.
struct Design {
  SolutionStatus status = SolutionStatus::kNotSolved;
  std::string message;
  double gamma = 0.0, objective = 0.0, lambda1 = 0.0, lambda2 = 0.0;
  Matrix P1, P2, R1, Lbar, L, K1, K2;
  /// tr Z: the solve's bound on ||T_h||_2^2. 0 without an H2 channel, and for a channel with
  /// neither a bound nor a weight, which is reported (certificates.h2), not imposed.
  double h2_bound = 0.0;
  /// PBH report of (Abar, Cbar) in solver units, computed before the solve, with the notes on
  /// what the regions and the decay rate left to the unobservable modes.
  ObservabilityReport observability;
  SupplyRate supply;
  Certificates certificates;
  int iterations = 0;
  double seconds = 0.0;
  /// What presolve removed before the back-end saw LMI (29) (SdpResult::presolve; empty: nothing).
  std::string presolve;
  double supply_scale = 1.0;  ///< The kappa used (DesignOptions::supply_scale).
  /// The units the solve ran in (the problem's, balanced unless DesignOptions::balance_units is
  /// false): the "solver units" of the observability report and of the result JSON.
  Units units;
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

/// Default kappa for DesignOptions::supply_scale: 10^round(log10(1 / r^2)) with r the slowest
/// non-zero open-loop rate of Abar (scaled units) or the decay rate if smaller; at least 1.
double automatic_supply_scale(const AugmentedSystem& scaled, double decay_rate);

/// LMI (29) as solved by synthesize: in scaled units, with the supply scaling and the objective.
struct DesignProgram {
  DesignOptions options;  ///< With defaults filled in (supply rate, units).
  double kappa = 1.0;     ///< The supply scaling used.
  std::unique_ptr<Theorem1Program> theorem;
  ObservabilityReport observability;  ///< See Design::observability.
  std::optional<H2Variables> h2;      ///< The H2 channel's variables, if any.
};
/// Builds the program synthesize solves (for export-sdpa and tests). @throws std::invalid_argument.
DesignProgram build_design_program(const AugmentedSystem& sys, const DesignOptions& options);

/// The design at a solver result of dp's program (or of a program that extends it with more
/// LMIs and variables, such as condition_p1's): gain recovery Lbar = P2^-1 R1, the variables in the
/// user's units, the objective recomputed from them, and the certificates. Status and message
/// are the result's.
Design design_from_result(const AugmentedSystem& sys, const DesignProgram& dp,
                          const ProgramResult& r);

/// Builds and solves LMI (29) for sys with the options, recovers the gain and computes the
/// certificates. Never throws for numerical trouble (see Design::status); throws
/// std::invalid_argument for invalid input. With options.condition_p1 the design is then passed
/// through condition_p1 (conditioning.hpp). `warm_start`: a previous Design::interior_point for the
/// same plant and units (other alpha, lambdas or supply rate), handed to SdpSolver::solve_from.
Design synthesize(const AugmentedSystem& sys, const DesignOptions& options, const SdpSolver& solver,
                  const Vector& warm_start = Vector());

}  // namespace filtersynth::synthesis
