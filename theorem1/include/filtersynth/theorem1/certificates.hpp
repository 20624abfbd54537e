#pragma once
// The certificates of a design, computed from the gain alone and independently of the LMI
// solver: closed-loop poles, the H-infinity norm against gamma, (Q, S, R)-dissipativity, the
// guaranteed cost J2 against X(0)'P1 X(0), the settling time and LMI (29) re-evaluated from its
// formula. The norm and the Lyapunov solves are SLICOT's (analysis/slicot.hpp); the project's
// own routines cross-check them in the tests (docs/theorem1.md, "Certificates").

#include "filtersynth/analysis/lti_analysis.hpp"
#include "filtersynth/theorem1/design_options.hpp"

#include <vector>

namespace filtersynth::synthesis {

/// Certificates written into every result (computed after the solve, from the gain alone).
struct Certificates {
  Vector poles_real, poles_imag;  ///< Eigenvalues of Abar - Lbar Cbar.
  double slowest_pole = 0.0;      ///< max Re (1/s); < 0 means stable.
  bool stable = false;
  HinfNorm hinf;  ///< Of the linear error system dbar -> z_d (SLICOT AB13DD).
  double hinf_squared = 0.0;
  bool hinf_within_gamma = false;  ///< hinf^2 <= gamma (meaningful for "hinf").
  DissipativityCheck dissipativity;
  double j2 = 0.0;          ///< Exact J2 from X(0) (linear part; SLICOT SB03MD), or 0 without X(0).
  double cost_bound = 0.0;  ///< X(0)' P1 X(0).
  bool j2_within_bound = false;
  double settling_time = -1.0;      ///< s; -1 if not settled within the horizon.
  double gain_norm = 0.0;           ///< ||Lbar||_2 (user's units).
  double lmi_condition = 0.0;       ///< cond of -(29) at the solution after Jacobi scaling.
  double lmi_max_eigenvalue = 0.0;  ///< Largest eigenvalue of Jacobi-scaled (29) (< 0 passes).
  RegionCheck regions;              ///< Every closed-loop pole against DesignOptions::regions.
  H2Check h2;                       ///< Exact ||T_h||_2^2 of the H2 channel against its bounds.
  bool passed = false;  ///< stable && dissipativity && J2 && LMI && regions && H2 checks.
};

/// Certificates of an arbitrary gain for sys (user's units) against the supply rate and gamma,
/// the options' regions (every pole; unobservable modes exempt when observable_part_only) and
/// H2 channel (exact norm against `h2_claimed`, the solve's tr Z, when > 0, and the channel's
/// bound).
Certificates certify(const AugmentedSystem& sys, const DesignOptions& options,
                     const SupplyRate& supply, const Matrix& Lbar, const Matrix& P1,
                     const Matrix& P2, const Matrix& R1, double gamma, double lambda1,
                     double lambda2, double h2_claimed = 0.0);

/// Time after which ||x_idx(t)|| <= fraction ||x_idx(0)|| for the rest of [0, horizon], for
/// x' = A x, x(0) = x0 (exact steps by the matrix exponential, dt = horizon / 6000); -1 if never.
double settling_time(const Matrix& A, const Vector& x0, const std::vector<int>& idx,
                     double fraction, double horizon);

}  // namespace filtersynth::synthesis
