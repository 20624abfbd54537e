#pragma once
// What selects one Theorem-1 design besides the plant: tuning scalars, supply rate, objective,
// decay rate, units and the certificate settings.

#include "filtersynth/theorem1/h2.hpp"
#include "filtersynth/theorem1/lmi29.hpp"
#include "filtersynth/theorem1/observability.hpp"
#include "filtersynth/theorem1/plant.hpp"
#include "filtersynth/theorem1/regions.hpp"
#include "filtersynth/theorem1/supply_rates.hpp"

#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// What to minimise.
enum class Objective {
  kGamma,     ///< gamma (the paper's Section 4).
  kCost,      ///< X(0)' P1 X(0), the guaranteed cost bound (28).
  kWeighted,  ///< w_gamma gamma + w_cost X(0)' P1 X(0) + w_h2 tr Z (the H2 bound, if any).
  kH2,        ///< tr Z, the bound on ||T_h||_2^2 of the H2 channel (docs/regions_h2.md).
};

/// "gamma", "cost", "weighted", "h2". @throws std::invalid_argument otherwise.
Objective parse_objective(const std::string& s);
std::string to_string(Objective o);

/// Everything that selects one design besides the plant.
struct DesignOptions {
  double alpha = 20.0, lambda1 = 0.013211, lambda2 = 0.013211;  ///< Section 4's values.
  SupplyRate supply;  ///< Empty Q means make_supply_rate("hinf", ...) for the plant's sizes.
  Objective objective = Objective::kGamma;
  double weight_gamma = 1.0, weight_cost = 1.0;
  double weight_h2 = 1.0;  ///< Weight of tr Z in kWeighted (used with an H2 channel only).
  /// LMI regions for the closed-loop error poles, LMI (RD) of docs/regions_h2.md; a region's own
  /// epsilon, else region_epsilon, else alpha, is its dilation scalar.
  std::vector<LmiRegion> regions;
  double region_epsilon = 0.0;  ///< Default dilation scalar of the regions (0: alpha).
  H2Channel h2;                 ///< The noise channel (user units); no output rows: none.
  /// Regions and the decay rate apply to the observable part when the PBH test finds
  /// unobservable modes they would exclude (docs/regions_h2.md, section 4); false: to all modes.
  bool observable_part_only = true;
  ObservabilityThresholds observability;  ///< Of the PBH test (in the solver's units).
  std::vector<std::string> state_labels;  ///< Names of the N augmented states (reports).
  /// sigma >= 0 (1/s): LMI (29) is written for Abar + sigma I, which certifies every closed-loop
  /// error pole left of -sigma (the linear part decays at least like exp(-sigma t)).
  double decay_rate = 0.0;
  Theorem1Options theorem;  ///< lambdas free, gain bound (in scaled units).
  Units units;              ///< Empty vectors: identity.
  /// Solve in balanced_units(sys, units) (docs/theorem1.md, "Balanced units"): the solver's data
  /// then do not depend on the units the problem is written in; `units` is only the start.
  bool balance_units = true;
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
  /// After the solve, look among the points within condition_slack (relative) of its objective
  /// for the best-conditioned P1 in the user's units (condition_p1, docs/theorem1.md "A
  /// well-conditioned P1"): two more solves. The slack is needed because the set {objective <=
  /// optimum} has no interior; measured on the INS design, 1e-4 leaves none either, 1e-3 does
  /// (objective +0.1 %, cond(P1) from indefinite in double to 3.9e11).
  bool condition_p1 = false;
  double condition_slack = 1e-3;
  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

}  // namespace filtersynth::synthesis
