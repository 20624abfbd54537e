#pragma once
// A well-conditioned P1 among (nearly) equally optimal designs (issue 11; docs/theorem1.md, "A
// well-conditioned P1"). Theorem-1 LMIs have zero-cost recession directions (P1 -> P1 + tX along
// a Lyapunov direction), so a solver's optimal point can carry P1 with eigenvalues spread over
// twenty decades, which no user can reuse. With the objective held within a relative slack of
// the design's, two SDPs on the same LMIs pick a better-conditioned P1 (P1u: the user's units):
//   (a) t* = min t          s.t. LMIs, f <= f_d (1 + slack),  P1u <= t I
//   (b) nu* = max nu        s.t. LMIs, f <= f_d (1 + slack),  nu I <= P1u <= h t* I
// so that cond(P1u) <= h t* / nu*. In the solver's units (X = T Xs, P1s = kappa P1v) the user's
// P1u - t I is congruent to T (P1u - t I) T = kappa P1v - t T^2, which is what is written.

#include "filtersynth/theorem1/design.hpp"

namespace filtersynth::synthesis {

/// Condition number lambda_max / lambda_min of a symmetric matrix; +inf when the double-precision
/// eigensolver finds lambda_min <= 0 (indefinite or singular to working accuracy).
double condition_number(const Matrix& symmetric);

/// Headroom h of stage (b): P1u may grow to h times stage (a)'s smallest lambda_max, which
/// leaves room to raise lambda_min. Measured on the INS design (paper.yaml, slack 1e-3): h = 1
/// leaves stage (b) no interior; cond(P1u) 3.9e11 at h = 3, 1.3e12 at 10, 4.3e12 at 100.
constexpr double kConditioningHeadroom = 3.0;

/// The design d (from synthesize with `options`) with P1 reconditioned as in the file comment,
/// or d itself (a note appended to its message) when d is not usable, a stage finds no strictly
/// feasible point, or the new P1 is not better conditioned. The returned design's variables and
/// gain come from stage (b)'s point (so L changes), with all certificates recomputed; its status
/// is d's, except that a `solved` d becomes `solved-inaccurate` if its objective grew beyond
/// rounding (it is then within options.condition_slack of the certified optimum, not within the
/// solver's tolerance). The message names both condition numbers.
Design condition_p1(const AugmentedSystem& sys, const DesignOptions& options,
                    const SdpSolver& solver, const Design& d);

}  // namespace filtersynth::synthesis
