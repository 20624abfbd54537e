#pragma once
// The shared set of SDP test problems. Every problem names where its answer comes from: a closed
// form written out here, or "reference" (CSDP, SDPA and DSDP are run on the exported SDPA file by
// reference_solvers_test). Every back-end runs the whole set (solver_test).

#include "filtersynth/lmi/program.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace filtersynth::testing {

enum class Expected { kOptimal, kFeasible, kInfeasible, kUnbounded };

struct SdpExample {
  std::string name;
  std::unique_ptr<synthesis::Program> program;
  Expected expected = Expected::kOptimal;
  std::optional<double> optimum;  ///< Known optimum (closed form), when there is one.
  std::string source;             ///< Where the answer comes from.
};

/// A'P + PA < 0, P > 0 for a stable A (feasible; no objective).
SdpExample lyapunov_feasibility(const Eigen::MatrixXd& A);
/// min t s.t. M - t I <= 0: optimum lambda_max(M) (computed by the caller's eigen-solver).
SdpExample max_eigenvalue(const Eigen::MatrixXd& M);
/// min lambda_max(A0 + x A1) with A0 = diag(1, -1), A1 = [0 1; 1 0]: sqrt(1 + x^2), optimum 1 at x
/// = 0.
SdpExample affine_eigenvalue();
/// Bounded-real lemma: min gamma s.t. P > 0, [A'P+PA, PB, C'; *, -gamma I, D'; *, *, -gamma I] < 0.
/// The optimum is the H-infinity norm of (A, B, C, D), which the caller provides in closed form.
SdpExample bounded_real(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, double hinf_norm,
                        const std::string& source);
/// 1/(s + a): H-infinity norm 1/a.
SdpExample first_order_hinf(double a);
/// wn^2/(s^2 + 2 zeta wn s + wn^2), zeta < 1/sqrt(2): peak 1/(2 zeta sqrt(1 - zeta^2)).
SdpExample second_order_hinf(double zeta, double wn);
/// A slow second-order system (wn = 1e-2 rad/s): the peak gain of the normalised form, data
/// spanning 1e-4..1 and an optimal P spanning 1e2..1e6. Harder scalings are discussed in
/// docs/solver.md ("Limits"): the barrier reports them as inaccurate or failed, never as solved.
SdpExample badly_scaled_hinf();
/// P > 0 and A'P + PA < 0 with unstable A: infeasible.
SdpExample unstable_lyapunov();
/// x >= 1 and x <= 0: infeasible even without strictness (so SDP solvers that treat every
/// inequality as non-strict agree).
SdpExample contradictory_bounds();
/// min -x s.t. x >= 0: unbounded below.
SdpExample unbounded_ray();
/// min x s.t. [-x 1; 1 -g] < 0, x >= 1: optimum 1, attained for every g > 1. The level g has
/// zero cost and only helps, so the optimal set is unbounded and the dual has no interior (the
/// degeneracy of a Theorem-1 gamma that the objective does not weigh); lmi/presolve.hpp
/// removes it.
SdpExample free_level();
/// min eps t s.t. [t 1; 1 x] >= 0, x <= 1: t = 1 / x = 1, optimum eps (closed form). With a tiny
/// eps an absolute gap test in the user's units (CSDP's 1 + |objective|) accepts t anywhere
/// within 1e-8 / eps of 1. Not in all_examples(): the csdp program itself fails it (1.3e-9 for
/// eps = 1e-9), so the reference-solver comparison could not use it.
SdpExample tiny_cost(double eps);
/// A random strictly feasible, dual strictly feasible SDP (bounded), answer from the reference
/// solvers.
SdpExample random_sdp(int num_vars, int block_size, unsigned seed);

/// The whole set (fresh programs each call).
std::vector<SdpExample> all_examples();

}  // namespace filtersynth::testing
