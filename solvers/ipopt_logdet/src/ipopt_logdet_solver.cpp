#include "filtersynth/solvers/ipopt_logdet_solver.hpp"

#include "filtersynth/lmi/jacobi.hpp"
#include "filtersynth/lmi/presolve.hpp"

#include "barrier.hpp"
#include "ipopt_centering.hpp"
#include "primal_dual.hpp"
#include "scaling.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

namespace filtersynth::synthesis {
namespace {

using Clock = std::chrono::steady_clock;
// Iterates beyond this fraction of the ball radius count as pressed against the ball; a pressed
// ball grows to kBallGrowth times the iterate's norm, a ball beyond kBallSlack times it shrinks
// to kBallShrinkTo times it.
constexpr double kBallActive = 0.5;
constexpr double kBallGrowth = 10.0;
constexpr double kBallSlack = 30.0;
constexpr double kBallShrinkTo = 3.0;
// A certified gap above this (relative) is no answer at all: numerical error, not inaccuracy.
constexpr double kLooseGap = 1e-4;
// A stalled primal-dual main iteration at a strictly feasible point is kept (classified:
// solved-inaccurate up to kLooseGap, numerical-error with its certified gap beyond) up to this
// relative gap. From scratch, the barrier path did no better on any Theorem-1 LMI where the stall
// was above kLooseGap: numerical-error with gaps of 0.5 to 12 (n = 8, 16) and iteration limits
// with gaps of 2e-2 to 19 (n = 24, 32), at 10-100x the time (docs/solver.md, "Limits"). Stop 11
// kept only stalls whose iterate had drifted (grown two-fold in norm); thm1_n16_2 stalled at 1.98x
// and paid 14 s for a gap of 11.7 instead of 2.6e-4.
constexpr double kStallKeep = 1e-1;
// Relative slack on the gap target when classifying (the target is met up to rounding).
constexpr double kGapSlack = 1e-7;
// The barrier path's endgame's sharper target (EndgameOptions::sharper_target), as a share of the
// relative target: the returned point is pulled into the interior (returned_point) at an objective
// cost that on the Theorem-1 family reaches 70 % of the relative target (thm1_n8: 1.5e-9 of
// 2.1e-9), so an iterate that just meets the target can leave a returned point that does not.
// While the gap still falls fast the iteration goes on to this share (kSharpenIterations at most).
// The main iteration asks instead what the returned point's gap would be (returned_gap), and its
// sharper target is the relative target itself (the absolute part can be met first).
constexpr double kSharpenShare = 0.25;
// The interior pull-back of the returned point (returned_point, pulled_inside): rooms, in the
// solver's rounding levels, from kMinPullRoom doubling up to kMaxPullRoom, and the bisections that
// refine the winner's (to within 2^(1/32) of the least room that passes). The objective cost of a
// pull is proportional to its room; on the Theorem-1 family (docs/solver.md, "Limits", stop 18) a
// fixed room of kReturnedPointRoom in the solver's units failed the user's check on thm1_n4 and
// thm1_n24, and rooms doubled without refinement cost up to twice the least.
constexpr double kMinPullRoom = 1.0;
constexpr double kMaxPullRoom = 64.0 * kReturnedPointRoom;
constexpr int kRoomBisections = 5;
// Phase I: a largest margin certified to lie within +-kPhase1Zero (scaled units) counts as 0.
constexpr double kPhase1Zero = 1e-8;
using internal::IpoptCentering;
using internal::kReturnCandidates;
using internal::LogDetBarrier;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Outcome of one run of the path-following loop.
struct Path {
  enum Kind { kCentre, kStopped, kIterationLimit, kTimeLimit, kFailed } kind = kFailed;
  Eigen::VectorXd x;
  double objective = 0.0;                                   // c'x (scaled units, without c0)
  double bound = -std::numeric_limits<double>::infinity();  // certified lower bound
  bool certified = false;
  double floor = 0.0;                    // rounding level of the last certified gap
  bool pressed = false;                  // the last centre lies against the ball
  bool at_ball = false;                  // ... and the ball has its largest allowed radius
  std::vector<Eigen::VectorXd> centres;  // every centre reached, in order
  std::vector<Eigen::MatrixXd> dual;     // the dual point Y_j of the last certified centre
  // Phase I: a passing Farkas certificate's empty ball, in solver units (0: none found).
  double farkas_radius = 0.0;
  std::vector<internal::DualCertificate> certificates;  // per iterate, runs without a ball
  std::string detail;
};

// The margin with the largest max eigenvalue (end() when there is none).
std::vector<LmiMargin>::const_iterator worst_margin(const std::vector<LmiMargin>& m) {
  return std::max_element(m.begin(), m.end(), [](const LmiMargin& a, const LmiMargin& b) {
    return a.max_eigenvalue < b.max_eigenvalue;
  });
}

struct PathContext {
  LogDetBarrier& barrier;
  IpoptCentering& centering;
  const IpoptLogDetSolver::Options& options;
  Clock::time_point start;
  SdpResult& result;
  std::vector<IterationRecord>& history;
  int phase;
  int* steps;         // centering steps used so far (shared by both phases)
  bool ball_follows;  // phase II: the ball grows when pressed and shrinks when loose
  // Set by an at_centre test that changed the ball: the next centering stays at the same weight
  // t. Raising t as well would only add rounding: past the weight where the certified gap is
  // below the test's tolerance, Ipopt spends its iteration limit on every centering (measured:
  // phase I of the all-five-channel INS LMI, four 100-iteration centerings, 4.5 of its 6.9 s).
  bool hold_weight = false;
};

// Ipopt's gradient tolerance in the Hessian-scaled variables (see IpoptCentering::run): there the
// gradient is comparable to the Newton decrement, so an absolute tolerance is meaningful.
constexpr double kCenteringTol = 1e-6;
// A path whose centerings go this many times in a row without a certificate and without moving
// the objective (relative kStallMove) has stalled: Ipopt spends its iteration limit at every
// larger t and nothing changes (measured: phase I of a weakly infeasible LMI, 10 x 100 Ipopt
// iterations at one margin). It ends as failed instead. A centering that ran into Ipopt's
// iteration limit counts already when it moved the objective by less than kCrawlMove: its Newton
// systems are too ill-conditioned to give a certificate at any later t either (measured: min gamma
// on the INS LMI, centres at ||x|| = 1e9 (scaled), seven more uncertified 100-iteration centerings
// that moved gamma by 5e-4 in all, 55 % of the solve).
constexpr int kStallCentres = 2;
constexpr double kStallMove = 1e-12;
constexpr double kCrawlMove = 1e-3;

// Counts the centerings in a row that neither certify nor move the objective.
struct StallWatch {
  static constexpr const char* kDetail =
      "stalled: centerings without a certificate or a change of the objective";
  int count = 0;
  double last = std::numeric_limits<double>::quiet_NaN();
  // true once kStallCentres such centerings follow each other; at_limit: Ipopt stopped at its
  // iteration limit.
  bool stalled(bool certified, bool at_limit, double objective) {
    const double move = at_limit ? kCrawlMove : kStallMove;
    const bool moved = !(std::abs(objective - last) <= move * std::max(1.0, std::abs(objective)));
    count = certified || moved ? 0 : count + 1;
    last = objective;
    return count >= kStallCentres;
  }
};

// A certified phase-II path whose best bound has not risen for this many centerings in a row,
// while its objective moved by less than kFlatMove of the remaining gap, has reached the point
// where rounding, not the weight t, limits the certificate: later centres' bounds only get worse
// (measured on the INS LMI: the gap grew from 1.5e-8 to 2e-1 (scaled) over seven more centerings,
// five of them at Ipopt's 100-iteration limit, half the solve's time, for an objective that moved
// 1e-10 relative). The path then ends at its centre, with the best certificate it holds.
constexpr int kFlatCentres = 2;
constexpr double kFlatMove = 1e-2;

// Counts the certified centerings in a row that neither raise the best bound nor move the
// objective by kFlatMove of the gap between them.
struct FlatWatch {
  int count = 0;
  double best_bound = -std::numeric_limits<double>::infinity();
  double last_objective = std::numeric_limits<double>::quiet_NaN();
  // true once kFlatCentres such centerings follow each other.
  bool flat(double bound, double objective) {
    const double gap = objective - best_bound;
    const bool raised = bound > best_bound;
    const bool moved = !(std::abs(objective - last_objective) <= kFlatMove * gap);
    count = raised || moved ? 0 : count + 1;
    best_bound = std::max(best_bound, bound);
    last_objective = objective;
    return count >= kFlatCentres;
  }
};

// sqrt(diag(H)) at x, the variable scaling handed to Ipopt; ones where the Hessian is unusable.
Eigen::VectorXd hessian_scaling(LogDetBarrier& barrier, const Eigen::VectorXd& x) {
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  Eigen::VectorXd d = Eigen::VectorXd::Ones(x.size());
  if (barrier.derivatives(x, &g, &H)) {
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (H(i, i) > 0.0 && std::isfinite(H(i, i))) d[i] = std::sqrt(H(i, i));
  }
  return d;
}

// Newton step dx solving H dx = -g, computed in Jacobi-scaled variables ((D H D) y = -D g,
// dx = D y, D = diag(H)^{-1/2}): the same step, factorised on a unit-diagonal matrix.
bool jacobi_newton_step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, Eigen::VectorXd* dx) {
  const Eigen::VectorXd D = jacobi_scaling(H.diagonal());
  Eigen::LDLT<Eigen::MatrixXd> ldlt(D.asDiagonal() * H * D.asDiagonal());
  if (ldlt.info() != Eigen::Success) return false;
  *dx = -(D.asDiagonal() * ldlt.solve(D.asDiagonal() * g)).eval();
  return true;
}

// Damped Newton steps on t c'x + phi(x) in Jacobi-scaled variables (Boyd & Vandenberghe,
// Algorithm 9.5, backtracking with alpha = 0.25, beta = 0.5), used when Ipopt stops short of the
// centre: on badly conditioned centerings its inertia correction regularises the Hessian and its
// steps stall. Stops at Newton decrement <= 1e-6 or after max_steps. Returns the steps taken.
int newton_polish(LogDetBarrier& barrier, const Eigen::VectorXd& c, double t, Eigen::VectorXd& x,
                  int max_steps) {
  int k = 0;
  for (; k < max_steps; ++k) {
    Eigen::VectorXd g;
    Eigen::MatrixXd H;
    double phi = 0.0;
    if (!barrier.value(x, &phi) || !barrier.derivatives(x, &g, &H)) break;
    g += t * c;
    Eigen::VectorXd dx;
    if (!jacobi_newton_step(H, g, &dx)) break;
    const double dec2 = -g.dot(dx);
    if (!(dec2 > 1e-12)) break;
    const double f0 = t * c.dot(x) + phi;
    double step = 1.0, f1 = 0.0;
    bool accepted = false;
    for (int ls = 0; ls < 60; ++ls, step *= 0.5) {
      const Eigen::VectorXd xn = x + step * dx;
      if (barrier.value(xn, &f1) && t * c.dot(xn) + f1 <= f0 - 0.25 * step * dec2) {
        x = xn;
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
  }
  return k;
}

// Initial weight: the larger of the t minimising || t c + grad phi(x) ||_{H^-1} (Boyd &
// Vandenberghe, 11.3.1) and theta / (10 |c'x|), which puts the first centre's duality-gap
// estimate theta/t at a tenth of the current objective. Without the second rule a small t sends
// the first centre of a conic (homogeneous) problem far out along its recession cone.
double initial_t(LogDetBarrier& barrier, const Eigen::VectorXd& c, const Eigen::VectorXd& x) {
  const double t_gap = barrier.theta() / (10.0 * std::max(std::abs(c.dot(x)), 1e-12));
  double t_ls = 0.0;
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  if (barrier.derivatives(x, &g, &H)) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    if (ldlt.info() == Eigen::Success) {
      const Eigen::VectorXd u = ldlt.solve(c);
      t_ls = -u.dot(g) / u.dot(c);
    }
  }
  const double t = std::isfinite(t_ls) ? std::max(t_ls, t_gap) : t_gap;
  return std::clamp(t, 1e-3, 1e12);
}

// The dual certificate of a centre x at weight t, from its Newton step (docs/solver.md, "Dual
// bound"): certified when every Y_j is positive definite and the gap is finite.
struct CentreCertificate {
  bool certified = false;
  double bound = -std::numeric_limits<double>::infinity();
  double residual = 0.0, decrement = 0.0, floor = 0.0;
  std::vector<Eigen::MatrixXd> dual;
};

CentreCertificate certify_centre(LogDetBarrier& barrier, const Eigen::VectorXd& c,
                                 const Eigen::VectorXd& x, double t) {
  CentreCertificate cc;
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  if (!barrier.derivatives(x, &g, &H)) return cc;
  g += t * c;
  Eigen::VectorXd dx;
  if (!jacobi_newton_step(H, g, &dx)) return cc;
  cc.decrement = std::sqrt(std::max(0.0, -g.dot(dx)));
  double gap = 0.0;
  cc.certified =
      barrier.dual_gap(c, dx, t, &gap, &cc.residual, &cc.floor, &cc.dual) && std::isfinite(gap);
  cc.bound = c.dot(x) - gap;
  return cc;
}

// Follows the central path of min c'x from the strictly feasible x0, starting at weight t0.
//   inner_stop(x): asked at every accepted Ipopt iterate (early exit, e.g. phase I success).
//   at_centre(path): asked after every certified centering; true ends the loop (kCentre).
template <class InnerStop, class AtCentre>
Path follow(PathContext& ctx, const Eigen::VectorXd& c, Eigen::VectorXd x, double t,
            const InnerStop& inner_stop, const AtCentre& at_centre) {
  const auto& o = ctx.options;
  Path path;
  std::function<bool(const Eigen::VectorXd&)> stop = inner_stop;
  int retries = 0;
  StallWatch stall;
  FlatWatch flat;
  for (;;) {
    if (*ctx.steps >= o.max_centering_steps) {
      path.kind = Path::kIterationLimit;
      path.x = x;
      return path;
    }
    const double remaining = o.time_limit - seconds_since(ctx.start);
    if (remaining <= 0.0) {
      path.kind = Path::kTimeLimit;
      path.x = x;
      return path;
    }
    ++*ctx.steps;
    const Eigen::VectorXd scaling = hessian_scaling(ctx.barrier, x);
    internal::CenteringResult cr =
        ctx.centering.run(c, t, x, scaling, kCenteringTol, o.max_inner_iterations, remaining, stop);
    x = cr.x;
    ctx.result.iterations += cr.iterations;
    if (!cr.converged && !cr.stopped)
      ctx.result.iterations += newton_polish(ctx.barrier, c, t, x, 30);
    path.x = x;
    path.objective = c.dot(x);
    auto record = [&](double gap_bound) {
      IterationRecord rec;
      rec.phase = ctx.phase;
      rec.t = t;
      rec.objective = path.objective;
      rec.gap_bound = gap_bound;
      rec.inner_iterations = cr.iterations;
      ctx.history.push_back(rec);
      return rec;
    };
    if (cr.stopped) {  // recorded too: the history shows every centering, also one cut short
      record(std::numeric_limits<double>::infinity());
      path.kind = Path::kStopped;
      return path;
    }
    // Pressed against the artificial ball: enlarge it and re-centre (docs/solver.md, "Bounded
    // iterates"). The ball must be inactive for the dual bound to bound the unrestricted problem.
    // In phase II only when the objective points outwards: a centre pressed by directions along
    // which the objective is flat (the barrier alone pushes it out) gains nothing from a bigger
    // ball, and growing it would chase the centre to max_variable_bound.
    const bool outward = ctx.phase == 1 || c.dot(x) < -1e-6 * c.norm() * x.norm();
    if (ctx.ball_follows && outward && x.norm() > kBallActive * ctx.barrier.radius() &&
        ctx.barrier.radius() < o.max_variable_bound) {
      ctx.barrier.set_radius(
          std::min(o.max_variable_bound, kBallGrowth * std::max(x.norm(), ctx.barrier.radius())));
      continue;
    }
    CentreCertificate cc = certify_centre(ctx.barrier, c, x, t);
    const bool certified = cc.certified;
    const double bound = cc.bound, floor = cc.floor;
    const IterationRecord rec =
        record(certified ? path.objective - bound : std::numeric_limits<double>::infinity());
    if (o.verbosity >= 1) {
      std::fprintf(stderr,
                   "phase %d  t %.3e  scaled obj %+.10e  gap %.3e  newton-dec %.2e  dual-res %.1e  "
                   "ipopt %d it (%s)\n",
                   ctx.phase, t, path.objective, rec.gap_bound, cc.decrement, cc.residual,
                   cr.iterations, cr.ipopt_status.c_str());
    }
    if (certified) {
      path.bound = std::max(path.bound, bound);
      path.certified = true;
      path.floor = floor;
      path.dual = std::move(cc.dual);
    }
    path.centres.push_back(x);
    if (ctx.phase == 2 && certified && flat.flat(bound, path.objective)) {
      if (o.verbosity >= 1)
        std::fprintf(stderr, "phase 2: stop, the bound has stopped rising (rounding-limited)\n");
      path.kind = Path::kCentre;
      return path;
    }
    const bool at_limit = !cr.converged && !cr.failed;
    if (stall.stalled(certified, at_limit, path.objective)) {
      path.kind = Path::kFailed, path.detail = StallWatch::kDetail;
      return path;
    }
    if (cr.failed && !certified) {
      if (retries++ < 2) continue;  // Ipopt gave up: one more try from the point it reached
      path.kind = Path::kFailed;
      path.detail = "Ipopt: " + cr.ipopt_status;
      return path;
    }
    path.pressed = x.norm() > kBallActive * ctx.barrier.radius();
    path.at_ball = path.pressed && ctx.barrier.radius() >= o.max_variable_bound;
    if (at_centre(path, certified, t)) {
      if (o.verbosity >= 1)
        std::fprintf(
            stderr,
            "phase %d: stop at this centre (certified %d, floor %.3e, pressed %d, at_ball %d)\n",
            ctx.phase, int(certified), path.floor, int(path.pressed), int(path.at_ball));
      path.kind = Path::kCentre;
      return path;
    }
    if (!certified && cc.decrement > 0.5 && retries++ < 2) continue;  // re-centre at the same t
    retries = 0;
    // A ball much larger than the iterate only weakens the bound (it costs R ||r||): shrink it.
    if (ctx.ball_follows && ctx.barrier.radius() > kBallSlack * x.norm() &&
        ctx.barrier.radius() > o.variable_bound) {
      ctx.barrier.set_radius(std::max(o.variable_bound, kBallShrinkTo * x.norm()));
    }
    if (!std::exchange(ctx.hold_weight, false)) t *= o.mu;
  }
}

// Runs the primal-dual endgame of one phase from the certified centre `centre` reached at weight
// t, with the solver's limits; `eo` brings the phase's stopping rule (gap_target, stop,
// min_radius, allow_ball_drop). The barrier's ball stays a constraint, with its multiplier at the
// centre: the dual of -log(R^2 - ||x||^2), z = 2 (R, -x) / (t (R^2 - ||x||^2)); phase II's endgame
// may drop the cone from its Newton system when it is far (kBallDropRatio), the iterates staying
// inside it.
internal::EndgameResult run_endgame(const PathContext& ctx, internal::EndgameOptions eo,
                                    const Eigen::VectorXd& c, const Path& centre, double t) {
  const Eigen::VectorXd& x = centre.x;
  const double R = ctx.barrier.radius(), slack = R * R - x.squaredNorm();
  if (slack > 0.0 && t > 0.0) {
    eo.ball_radius = R;
    eo.ball_dual.resize(x.size() + 1);
    eo.ball_dual[0] = R;
    eo.ball_dual.tail(x.size()) = -x;
    eo.ball_dual *= 2.0 / (t * slack);
  }
  eo.max_iterations = ctx.options.max_endgame_iterations;
  eo.time_limit = ctx.options.time_limit - seconds_since(ctx.start);
  eo.verbosity = ctx.options.verbosity;
  internal::EndgameResult eg = internal::primal_dual_endgame(ctx.barrier, c, x, centre.dual, eo);
  ctx.result.iterations += eg.iterations;
  if (eo.verbosity >= 1)
    std::fprintf(stderr, "phase %d endgame: %s after %d iterations\n", ctx.phase, eg.detail.c_str(),
                 eg.iterations);
  return eg;
}

// One history record per endgame run: t = 0 marks it (primal-dual steps have no barrier weight).
void record_endgame(std::vector<IterationRecord>& history, int phase,
                    const internal::EndgameResult& eg, double bound) {
  IterationRecord rec;
  rec.phase = phase;
  rec.t = 0.0;
  rec.objective = eg.objective;
  rec.gap_bound = eg.objective - bound;
  rec.inner_iterations = eg.iterations;
  history.push_back(rec);
}

}  // namespace

bool IpoptLogDetSolver::Options::is_valid(std::string* error) const {
  auto bad = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(rel_gap_tol >= 0.0) || !std::isfinite(rel_gap_tol))
    return bad("rel_gap_tol: finite value >= 0 expected");
  if (!(abs_gap_tol >= 0.0) || !std::isfinite(abs_gap_tol))
    return bad("abs_gap_tol: finite value >= 0 expected");
  if (rel_gap_tol == 0.0 && abs_gap_tol == 0.0)
    return bad("rel_gap_tol, abs_gap_tol: at least one must be > 0");
  if (!(mu > 1.0) || !std::isfinite(mu))
    return bad("mu: finite value > 1 expected, " + std::to_string(mu) + " given");
  if (max_centering_steps < 1) return bad("max_centering_steps: >= 1 expected");
  if (max_inner_iterations < 1) return bad("max_inner_iterations: >= 1 expected");
  if (max_endgame_iterations < 0) return bad("max_endgame_iterations: >= 0 expected");
  if (!(time_limit > 0.0)) return bad("time_limit: > 0 expected");
  if (scaling_passes < 0) return bad("scaling_passes: >= 0 expected");
  if (sparse_threshold < 1) return bad("sparse_threshold: >= 1 expected");
  if (!(sparse_density >= 0.0 && sparse_density <= 1.0))
    return bad("sparse_density: value in [0, 1] expected");
  if (!(variable_bound > 0.0) || !std::isfinite(variable_bound))
    return bad("variable_bound: finite value > 0 expected");
  if (!(max_variable_bound >= variable_bound) || !std::isfinite(max_variable_bound)) {
    return bad("max_variable_bound: finite value >= variable_bound expected");
  }
  return true;
}

namespace {

// Phase I's stopping margin: every block below -kPhase1Target I (scaled units).
constexpr double kPhase1Target = 1e-3;
// Ball growths phase I may spend on a weakly infeasible margin of 0 along an unbounded ray.
constexpr int kPhase1ZeroGrowths = 6;

// One solve, as named phases: presolve and scaling, phase I, phase II (path following with the
// primal-dual endgame), classification. Each phase either hands its point to the next or ends
// the solve with a status (finish()).
class LogDetRun {
 public:
  LogDetRun(const IpoptLogDetSolver::Options& options, const SdpProblem& user)
      : o_(options), user_(user), start_(Clock::now()) {
    res_.details = details_;
  }

  SdpResult run(const Eigen::VectorXd& hint) {
    if (!validate() || !presolve_and_scale()) return res_;
    if (o_.primal_dual_start && o_.primal_dual_endgame && hint.size() == 0) {
      Path pd;
      if (primal_dual_main(&pd)) return classify(std::move(pd));
    }
    Eigen::VectorXd x = start_point(hint);
    if (!phase1(x)) return res_;
    return classify(phase2(x));
  }

 private:
  const SdpResult& finish(SolutionStatus s, std::string msg) {
    res_.status = s;
    res_.message = std::move(msg);
    res_.seconds = seconds_since(start_);
    return res_;
  }
  Eigen::VectorXd to_user(const Eigen::VectorXd& xs) const {
    return pre_.to_original(sc_.s.cwiseProduct(xs));
  }
  internal::BarrierOptions barrier_options() const {
    return {o_.sparse_threshold, o_.sparse_density, o_.variable_bound};
  }
  PathContext context(LogDetBarrier& bar, IpoptCentering& cen, int phase) {
    return {bar, cen, o_, start_, res_, details_->history, phase, &steps_, phase == 2};
  }
  double gap_target(double obj_scaled) const {
    return o_.abs_gap_tol / sc_.sigma + relative_target(obj_scaled);
  }
  double relative_target(double obj_scaled) const {
    return o_.rel_gap_tol * std::abs(obj_scaled / sc_.sigma + user_.c0);
  }

  bool validate();
  bool presolve_and_scale();
  bool primal_dual_main(Path* out);
  Eigen::VectorXd start_point(const Eigen::VectorXd& hint) const;
  bool phase1(Eigen::VectorXd& x);
  Path follow_phase1(LogDetBarrier& bar, PathContext& ctx, const SdpProblem& p1,
                     const Eigen::VectorXd& x1, int* zero_growths);
  bool phase1_verdict(const Path& ph1, int zero_growths);
  Path keep_best_farkas(Path ph1, std::vector<Eigen::MatrixXd>& best, double radius) const;
  std::vector<LmiMargin> least_violated_margins(const Path& ph1) const;
  // A Farkas certificate's empty ball in solver units: ||x_user|| <= max_i s_i ||x_scaled||.
  double scaled_radius(double user_radius) const { return user_radius / sc_.s.maxCoeff(); }
  std::string farkas_certificate(const std::vector<Eigen::MatrixXd>& dual);
  FarkasCheck check_dual_as_farkas(const std::vector<Eigen::MatrixXd>& dual,
                                   std::vector<Eigen::MatrixXd>* Y) const;
  Path phase2(const Eigen::VectorXd& x);
  bool phase2_at_centre(const Path& p, bool certified, double t);
  void endgame_then_resume(PathContext& ctx, Path& ph2, double t_stop);
  std::pair<Eigen::VectorXd, bool> last_clear_centre(const Path& ph2) const;
  struct Returned {
    Eigen::VectorXd x;  // solver's variables
    double bound = 0.0, floor = 0.0;
  };
  Returned returned_point(const Path& ph2) const;
  bool clear_for_return(const Eigen::VectorXd& xs) const;
  std::optional<Eigen::VectorXd> steered_inside(const Eigen::VectorXd& xs) const;
  double returned_gap(const Eigen::VectorXd& x, const internal::EndgameResult& so_far) const;
  std::optional<Eigen::VectorXd> pulled_inside(const Eigen::VectorXd& xs,
                                               const std::vector<Eigen::VectorXd>& centres,
                                               std::vector<BlockMaxima>* maxima, bool refine) const;
  std::pair<double, double> bound_for(const Eigen::VectorXd& xs, const Path& ph2) const;
  std::pair<double, double> bound_over_ball(const internal::EndgameResult& eg) const;
  const Eigen::VectorXd* last_centre_clear_by(const std::vector<Eigen::VectorXd>& centres,
                                              double room) const;
  bool verified_recession_ray(const Path& ph2) const;
  SdpResult classify(Path ph2);
  SdpResult classify_certified(const Path& ph2);

  const IpoptLogDetSolver::Options& o_;
  const SdpProblem& user_;
  Clock::time_point start_;
  SdpResult res_;
  std::shared_ptr<IpoptLogDetDetails> details_ = std::make_shared<IpoptLogDetDetails>();
  Presolved pre_;
  internal::Scaling sc_;
  SdpProblem ps_;  // presolved and scaled: what the iterations see
  int steps_ = 0;
  double lambda0_ = 0.0;  // largest eigenvalue of F(start point), scaled
  // Phase II state shared by its stopping rule and the endgame hand-over.
  std::unique_ptr<LogDetBarrier> bar2_;
  bool handover_ = false, gave_up_certificate_ = false;
};

bool LogDetRun::validate() {
  std::string err;
  if (!o_.is_valid(&err)) return finish(SolutionStatus::kInvalidInput, "options: " + err), false;
  try {
    user_.validate();
  } catch (const std::invalid_argument& e) {
    return finish(SolutionStatus::kInvalidInput, e.what()), false;
  }
  return true;
}

bool LogDetRun::presolve_and_scale() {
  pre_ = presolve(user_, o_.facial_reduction);
  res_.presolve = pre_.report;
  if (!pre_.unbounded.empty()) return finish(SolutionStatus::kUnbounded, pre_.unbounded), false;
  sc_ = o_.scale ? internal::equilibrate(pre_.problem, o_.scaling_passes)
                 : internal::identity_scaling(pre_.problem);
  ps_ = internal::apply_scaling(pre_.problem, sc_);
  return true;
}

// Cold start of the infeasible primal-dual iteration, per block (SDPT3's infeaspt, with its
// primal X in the role of our dual Y and its dual slack Z in the role of our S):
//   S_j = eta_j I,  eta_j = max(10, sqrt N_j, ||F_j0||_F, max_i ||F_ji||_F),
//   Y_j = xi_j I,   xi_j = max(10, sqrt N_j, sqrt N_j max_i (1 + |c_i|) / (1 + ||F_ji||_F)).
void cold_start(const LogDetBarrier& bar, const Eigen::VectorXd& c, std::vector<Eigen::MatrixXd>* S,
                std::vector<Eigen::MatrixXd>* Y) {
  constexpr double kFloor = 10.0;
  const Eigen::Index m = c.size();
  for (int j = 0; j < bar.num_blocks(); ++j) {
    const Eigen::VectorXd norms = bar.coefficient_norms(j);  // F0 last
    const int N = bar.block_size(j);
    const double rootN = std::sqrt(double(N));
    double eta = std::max(kFloor, rootN), ratio = 0.0;
    for (Eigen::Index i = 0; i <= m; ++i) eta = std::max(eta, norms[i]);
    for (Eigen::Index i = 0; i < m; ++i)
      if (norms[i] > 0.0) ratio = std::max(ratio, (1.0 + std::abs(c[i])) / (1.0 + norms[i]));
    const double xi = std::max({kFloor, rootN, rootN * ratio});
    const Eigen::MatrixXd I = bar.block_is_diagonal(j)
                                  ? Eigen::MatrixXd(Eigen::MatrixXd::Ones(N, 1))
                                  : Eigen::MatrixXd(Eigen::MatrixXd::Identity(N, N));
    S->push_back(eta * I);
    Y->push_back(xi * I);
  }
}

// 0, or the hint in scaled variables when it is usable.
Eigen::VectorXd LogDetRun::start_point(const Eigen::VectorXd& hint) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ps_.num_variables());
  const Eigen::VectorXd h = hint.allFinite() ? pre_.to_reduced(hint) : Eigen::VectorXd();
  if (h.size() == x.size()) x = h.cwiseQuotient(sc_.s);
  if (x.norm() > o_.max_variable_bound) x.setZero();
  return x;
}

// The infeasible-start primal-dual iteration from the cold start (docs/solver.md, "Primal-dual
// main iteration"). true: it ended at a strictly feasible point with a certified gap (the bound
// holds over a ball of ten times the iterate's norm, Endgame::certify), at the target or, when it
// stalled short of it, at most kStallKeep (relative), and some iterate clears every block's
// rounding level kReturnedPointRoom-fold; *out then holds it for classification (solved-inaccurate
// up to kLooseGap, else numerical-error naming the certified gap). false: the barrier path solves
// from scratch (infeasible, unbounded, thin interior, a boundary optimum met from outside).
bool LogDetRun::primal_dual_main(Path* out) {
  internal::BarrierOptions bopt = barrier_options();
  bopt.radius = 0.0;
  bar2_ = std::make_unique<LogDetBarrier>(ps_, bopt);
  internal::EndgameOptions eo;
  std::vector<Eigen::MatrixXd> Y;
  cold_start(*bar2_, ps_.c, &eo.initial_slack, &Y);
  eo.gap_target = [&](double obj_scaled) { return sc_.sigma * gap_target(obj_scaled); };
  eo.sharper_target = [&](double obj_scaled) { return sc_.sigma * relative_target(obj_scaled); };
  eo.returned_gap = [this](const Eigen::VectorXd& x, const internal::EndgameResult& so_far) {
    return returned_gap(x, so_far);
  };
  eo.min_radius = o_.variable_bound;
  eo.max_iterations = o_.max_endgame_iterations;
  eo.time_limit = o_.time_limit - seconds_since(start_);
  eo.verbosity = o_.verbosity;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(ps_.num_variables());
  const internal::EndgameResult eg = internal::primal_dual_endgame(*bar2_, ps_.c, x0, Y, eo);
  res_.iterations += eg.iterations;
  record_endgame(details_->history, 2, eg, eg.bound);
  if (o_.verbosity >= 1)
    std::fprintf(stderr, "primal-dual main iteration: %s after %d iterations (feasible %d)\n",
                 eg.detail.c_str(), eg.iterations, int(eg.feasible));
  const double gap = (eg.objective - eg.bound) / sc_.sigma,
               objective = eg.objective / sc_.sigma + user_.c0;
  const bool usable = eg.feasible && eg.certified && !eg.iterates.empty() &&
                      (eg.converged || gap <= kStallKeep * std::max(1.0, std::abs(objective)));
  // An infeasible start meets a boundary optimum from outside: its first "feasible" iterates can
  // lie within rounding of the boundary (an H2 bound is tight at the optimum), where no check
  // can call them strictly feasible. The barrier path approaches from inside.
  if (!usable || !last_centre_clear_by(eg.iterates, kReturnedPointRoom)) return false;
  details_->interior = to_user(eg.iterates.front());  // its first strictly feasible iterate
  out->kind = Path::kCentre;
  out->x = eg.x;
  out->objective = eg.objective;
  out->bound = eg.bound;
  out->certified = eg.certified;
  out->floor = eg.floor;
  out->centres = eg.iterates;
  out->certificates = eg.certificates;
  return true;
}

// Phase I. A warm start skips it only when it is clear of the boundary (phase I's own target);
// one closer in is pushed inside from there. false: the solve ended (infeasible, limits, error).
bool LogDetRun::phase1(Eigen::VectorXd& x) {
  lambda0_ = -std::numeric_limits<double>::infinity();
  for (const auto& mg : compute_margins(ps_, x)) lambda0_ = std::max(lambda0_, mg.max_eigenvalue);
  const double skip_below = x.squaredNorm() > 0.0 ? -kPhase1Target : 0.0;
  if (lambda0_ < skip_below) return true;
  const int mr = ps_.num_variables();
  const SdpProblem p1 = margin_problem(ps_);  // phase I: from x, s = lambda0 + 1
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(mr + 1);
  x1.head(mr) = x;
  x1[mr] = std::max(lambda0_, 0.0) + 1.0;
  // A small ball keeps the phase-I point moderate (phase I is often unbounded below: scaling a
  // homogeneous LMI up improves its margin); it grows tenfold while a centre presses against it.
  internal::BarrierOptions bopt1 = barrier_options();
  bopt1.radius =
      std::min(o_.max_variable_bound, std::max(o_.phase1_bound, kBallGrowth * (1.0 + x1.norm())));
  LogDetBarrier bar1(p1, bopt1);
  IpoptCentering cen1(bar1, o_.verbosity);
  PathContext ctx = context(bar1, cen1, 1);
  int zero_growths = 0;
  const Path ph1 = follow_phase1(bar1, ctx, p1, x1, &zero_growths);
  if (!phase1_verdict(ph1, zero_growths)) return false;
  x = ph1.x.head(mr);
  return true;
}

// Phase I's path: stops at the first point with margin below -kPhase1Target, or at a certified
// verdict. As in phase II, the path hands over to the primal-dual endgame at its first certified
// centre that is not yet feasible; if the endgame does not reach a feasible point (an infeasible
// or marginal problem), the Ipopt path resumes from the hand-over centre and decides, with its
// infeasibility tests, as without the endgame.
Path LogDetRun::follow_phase1(LogDetBarrier& bar1, PathContext& ctx, const SdpProblem& p1,
                              const Eigen::VectorXd& x1, int* zero_growths) {
  const int mr = ps_.num_variables();
  auto feasible_enough = [mr](const Eigen::VectorXd& xv) { return xv[mr] < -kPhase1Target; };
  double best_radius = 0.0;                  // of the best Farkas certificate met on the way
  std::vector<Eigen::MatrixXd> best_farkas;  // its dual
  auto at_centre = [&](const Path& p, bool certified, double) {
    if (p.objective < 0.0) return true;  // strictly feasible
    // Infeasibility needs a bound clear of rounding; a gap at rounding level around 0 means the
    // best margin is 0 to working accuracy.
    const bool positive = certified && p.bound > 10.0 * p.floor;
    const bool zero = certified && p.objective - p.bound <= kPhase1Zero + 10.0 * p.floor &&
                      p.objective <= kPhase1Zero;
    if (!positive && !zero) return false;
    if (!p.pressed || p.at_ball) return true;  // certified, or nothing within the largest ball
    // A margin of 0 along an unbounded ray (weak infeasibility) presses the ball however large it
    // is: a few growths tell it apart from a feasible point further out, unless the centre's dual
    // already proves that there is none (each growth costs a full centering).
    if (zero && !positive && (*zero_growths)++ >= kPhase1ZeroGrowths) return true;
    std::vector<Eigen::MatrixXd> Y;
    const FarkasCheck fc = check_dual_as_farkas(p.dual, &Y);
    if (fc.everywhere) return true;
    if (fc.passed && fc.proven_radius > best_radius)
      best_radius = fc.proven_radius, best_farkas = p.dual;
    if (fc.passed && scaled_radius(fc.proven_radius) >= o_.phase1_bound) return true;
    bar1.set_radius(std::min(o_.max_variable_bound, kBallGrowth * bar1.radius()));
    // A centre whose dual already proves a ball empty needs no larger t: the bigger ball alone
    // is what the next centering tests.
    ctx.hold_weight = fc.passed;
    return false;
  };
  bool handed_over = false;
  double t_stop = 0.0;
  Path ph1 = follow(ctx, p1.c, x1, initial_t(bar1, p1.c, x1), feasible_enough,
                    [&](const Path& p, bool certified, double t) {
                      t_stop = t;
                      handed_over = o_.primal_dual_endgame && certified && !p.dual.empty() &&
                                    !(p.objective < 0.0) && !p.pressed;
                      return handed_over || at_centre(p, certified, t);
                    });
  if (!handed_over) return keep_best_farkas(ph1, best_farkas, best_radius);
  internal::EndgameOptions eo;
  eo.gap_target = [](double) { return kPhase1Zero; };
  eo.stop = feasible_enough;
  const internal::EndgameResult eg = run_endgame(ctx, eo, p1.c, ph1, t_stop);
  record_endgame(details_->history, 1, eg, ph1.bound);
  if (!eg.stopped)
    return keep_best_farkas(follow(ctx, p1.c, ph1.x, t_stop * o_.mu, feasible_enough, at_centre),
                            best_farkas, best_radius);
  ph1.x = eg.x;
  ph1.objective = eg.objective;
  ph1.kind = Path::kStopped;
  return ph1;
}

// A path that grew its ball past the centres whose duals proved a ball empty ends with the dual
// of its last centre, whose ball term may leave it no certificate at all: the verdict then
// carries the best certificate met on the way (the largest proven radius).
Path LogDetRun::keep_best_farkas(Path ph1, std::vector<Eigen::MatrixXd>& best,
                                 double radius) const {
  if (best.empty() || !(ph1.objective >= 0.0)) return ph1;
  std::vector<Eigen::MatrixXd> Y;
  const FarkasCheck last = check_dual_as_farkas(ph1.dual, &Y);
  if (!last.everywhere && (!last.passed || last.proven_radius < radius)) ph1.dual = std::move(best);
  ph1.farkas_radius = scaled_radius(std::max(radius, last.passed ? last.proven_radius : 0.0));
  return ph1;
}

// The margins of the phase-I point (a centre or the end point) whose worst eigenvalue, in the
// user's units, is least. Phase I minimises the margin in scaled units, and a centre pushed far
// out by ball growths can be the best there and still violate the user's blocks by 1e11 (the
// all-five-channel INS LMI's reduced problem): a report of the "best point" names the best one.
std::vector<LmiMargin> LogDetRun::least_violated_margins(const Path& ph1) const {
  const int mr = ps_.num_variables();
  auto worst = [](const std::vector<LmiMargin>& m) {
    const auto w = worst_margin(m);
    return w == m.end() ? std::numeric_limits<double>::infinity() : w->max_eigenvalue;
  };
  std::vector<LmiMargin> best = compute_margins(user_, to_user(ph1.x.head(mr)));
  double best_worst = worst(best);
  for (const Eigen::VectorXd& xc : ph1.centres) {
    std::vector<LmiMargin> m = compute_margins(user_, to_user(xc.head(mr)));
    const double w = worst(m);
    if (w < best_worst) best = std::move(m), best_worst = w;
  }
  return best;
}

// Ends the solve unless phase I found a strictly feasible point.
bool LogDetRun::phase1_verdict(const Path& ph1, int zero_growths) {
  const int mr = ps_.num_variables();
  const double s_best = ph1.x[mr];
  if (ph1.kind == Path::kIterationLimit || ph1.kind == Path::kTimeLimit) {
    res_.x = to_user(ph1.x.head(mr));
    finish(SolutionStatus::kIterationLimit,
           std::string(ph1.kind == Path::kTimeLimit ? "time" : "iteration") +
               " limit in phase I (best max-eigenvalue margin " + std::to_string(s_best) +
               ", scaled units)");
    return false;
  }
  if (ph1.kind == Path::kFailed)
    return finish(SolutionStatus::kNumericalError, "phase I: " + ph1.detail), false;
  if (ph1.at_ball && !(s_best < 0.0) && zero_growths <= kPhase1ZeroGrowths) {
    // Not a proof of infeasibility: the margin might need a point beyond the largest ball.
    finish(SolutionStatus::kNumericalError,
           "phase I found no strictly feasible point with ||x_scaled|| <= max_variable_bound; the "
           "problem is infeasible or too badly scaled (best max-eigenvalue margin " +
               std::to_string(s_best) + ", scaled)");
    return false;
  }
  if (s_best < 0.0) return true;
  // Infeasible: the best margin in the user's units, computed independently.
  res_.margins = least_violated_margins(ph1);
  const auto worst = worst_margin(res_.margins);
  const double lmax = worst == res_.margins.end() ? 0.0 : worst->max_eigenvalue;
  const char* where = worst == res_.margins.end() ? "" : worst->name.c_str();
  char buf[320];
  if (ph1.pressed && !ph1.at_ball && ph1.farkas_radius >= o_.phase1_bound) {
    // Stopped pressed against a ball its Farkas certificate proves empty, and more (radius >=
    // phase1_bound, solver units): a conic LMI's margin improves along rays, so every ball
    // presses, and growing it only re-proves the same at a larger radius (measured on the
    // all-five-channel INS LMI: proven radius about 9 R at R = 1e6 .. 1e10, each growth a
    // 100-iteration centering). The radius is in the message: infeasible on that ball.
    std::snprintf(buf, sizeof buf,
                  "infeasible: no strictly feasible point with ||x_scaled|| < %.3e (Farkas "
                  "certificate; phase I's margin is >= %.3e, scaled, on its ball); best point has "
                  "lambda_max %.3e in block '%s'",
                  ph1.farkas_radius, ph1.bound, lmax, where);
  } else if (ph1.at_ball) {
    std::snprintf(buf, sizeof buf,
                  "infeasible: no strictly feasible point with ||x_scaled|| <= %.1e "
                  "(max_variable_bound); best point has lambda_max %.3e in block '%s'",
                  o_.max_variable_bound, lmax, where);
  } else if (ph1.bound > 0.0) {
    std::snprintf(buf, sizeof buf,
                  "infeasible: phase I certifies lambda_max >= %.3e (scaled) everywhere; best "
                  "point has lambda_max %.3e in block '%s'",
                  ph1.bound, lmax, where);
  } else {
    std::snprintf(buf, sizeof buf,
                  "infeasible: no strictly feasible point (the largest margin is 0 to within "
                  "%.1e, scaled); best point has lambda_max %.3e in block '%s'",
                  ph1.objective - ph1.bound, lmax, where);
  }
  finish(SolutionStatus::kInfeasible, buf + farkas_certificate(ph1.dual));
  return false;
}

// Phase I's dual at its last certified centre, mapped to the user's units (F~ = D F D, so
// Y = D Y~ D), refined and checked on the user's data (lmi/farkas.hpp). Returns "; <summary>".
std::string LogDetRun::farkas_certificate(const std::vector<Eigen::MatrixXd>& dual) {
  std::vector<Eigen::MatrixXd> Y;
  const FarkasCheck check = check_dual_as_farkas(dual, &Y);
  if (Y.empty()) return "";
  res_.farkas_check = check;
  res_.farkas = std::move(Y);
  return "; " + res_.farkas_check.summary;
}

// The mapping and check of farkas_certificate, without recording: *Y is left empty when the
// dual does not fit the problem.
FarkasCheck LogDetRun::check_dual_as_farkas(const std::vector<Eigen::MatrixXd>& dual,
                                            std::vector<Eigen::MatrixXd>* Y) const {
  Y->clear();
  if (dual.size() != ps_.blocks.size()) return {};
  std::vector<Eigen::MatrixXd> Ys = dual;
  for (size_t j = 0; j < Ys.size(); ++j) {
    const Eigen::VectorXd& d = sc_.d[j];
    Ys[j] = ps_.blocks[j].diagonal ? Eigen::MatrixXd(d.cwiseProduct(Ys[j].col(0)).cwiseProduct(d))
                                   : Eigen::MatrixXd(d.asDiagonal() * Ys[j] * d.asDiagonal());
  }
  Ys = pre_.to_original_dual(Ys);  // zero on the rows presolve removed (lmi/presolve.hpp)
  if (Ys.size() != user_.blocks.size()) return {};
  refine_farkas(user_, &Ys);
  const FarkasCheck check = check_farkas(user_, &Ys);
  *Y = std::move(Ys);
  return check;
}

// Phase II: the central path of min c'x from the strictly feasible x. With the endgame on, the
// path hands over at its first certified centre (docs/solver.md, "Primal-dual endgame").
Path LogDetRun::phase2(const Eigen::VectorXd& x) {
  details_->interior = to_user(x);
  internal::BarrierOptions bopt2 = barrier_options();
  bopt2.radius =
      std::min(o_.max_variable_bound, std::max(o_.variable_bound, kBallGrowth * x.norm()));
  if (o_.verbosity >= 1)
    std::fprintf(stderr, "phase 2 start: ||x_scaled|| %.3e, ball radius %.3e\n", x.norm(),
                 bopt2.radius);
  bar2_ = std::make_unique<LogDetBarrier>(ps_, bopt2);
  IpoptCentering cen(*bar2_, o_.verbosity);
  PathContext ctx = context(*bar2_, cen, 2);
  Path ph2;
  if (ps_.c.lpNorm<Eigen::Infinity>() == 0.0) {
    // Pure feasibility: any strictly feasible point is optimal.
    ph2.kind = Path::kCentre;
    ph2.x = x;
    ph2.objective = ph2.bound = 0.0;
    ph2.certified = true;
    return ph2;
  }
  handover_ = o_.primal_dual_endgame;
  double t_stop = 0.0;
  ph2 = follow(
      ctx, ps_.c, x, initial_t(*bar2_, ps_.c, x), [](const Eigen::VectorXd&) { return false; },
      [&](const Path& p, bool certified, double t) {
        t_stop = t;
        return phase2_at_centre(p, certified, t);
      });
  // A path that stalls after a certified centre keeps that certificate, as a failed resumption
  // does (endgame_then_resume): with OpenBLAS's AVX-512 kernels the barrier path alone stalled
  // on Design.WarmStartSkipsPhaseOneAndReachesTheColdOptimum after a centre certified to 1.3e-8
  // (relative), and the solve ended numerical-error instead of with that bound.
  if (ph2.kind == Path::kFailed && ph2.certified) ph2.kind = Path::kCentre;
  const bool short_of_target =
      ph2.certified && (ph2.objective - ph2.bound) / sc_.sigma > gap_target(ph2.objective);
  if (handover_ && ph2.kind == Path::kCentre && short_of_target && !ph2.at_ball &&
      !ph2.dual.empty())
    endgame_then_resume(ctx, ph2, t_stop);
  return ph2;
}

// Phase II's stopping rule at a centre reached at weight t.
bool LogDetRun::phase2_at_centre(const Path& p, bool certified, double t) {
  const double sigma = sc_.sigma, theta = bar2_->theta();
  if (p.at_ball) return true;  // pressed against the largest ball
  if (certified) {
    const double gap = (p.objective - p.bound) / sigma, target = gap_target(p.objective);
    if (gap <= target) return true;
    if (handover_ && !p.dual.empty()) return true;
    // Rounding-limited: accept only once the central-path gap theta/t is below the target too.
    // The certificate stops improving there, the objective does not: with theta/t below the
    // floor only (until stop 16), the INS LMI stopped 1.4e-3 above CSDP's optimum (now 2.5e-6);
    // the flat-bound rule ends the path when more centerings gain nothing.
    const double obj = std::abs(p.objective / sigma);
    return gap <= p.floor / sigma && gap <= 1e-3 * std::max(1.0, obj) &&
           theta / t / sigma <= target;
  }
  // Without a certificate the central-path estimate theta/t is all we have.
  if (theta / t / sigma <= 1e-2 * gap_target(p.objective)) {
    gave_up_certificate_ = true;
    return true;
  }
  return false;
}

// The endgame's best bound over the barrier's ball, which holds every centre the path can return:
// its own bound when that holds so far (its radius, EndgameResult::bound_radius, may be ten times
// its iterate's norm only), and every certificate taken at the ball's radius.
std::pair<double, double> LogDetRun::bound_over_ball(const internal::EndgameResult& eg) const {
  const double R = bar2_->radius();
  if (!(R > 0.0)) return {eg.bound, eg.floor};  // no ball: the endgame's own radius rule
  std::pair<double, double> best{-std::numeric_limits<double>::infinity(), 0.0};
  if (eg.bound_radius >= R) best = {eg.bound, eg.floor};
  for (const auto& cert : eg.certificates)
    if (cert.bound(R) > best.first) best = {cert.bound(R), cert.floor_at(R)};
  return best;
}

// The endgame from the hand-over centre; if it stops short of the tolerance, or its last point
// presses against the ball (beyond kBallActive R: it then answers the ball-restricted problem
// only, and its bound is not taken), the barrier path resumes from its last point (or from the
// hand-over centre) at the weight its gap corresponds to. Every certificate found is kept: its
// bound over the ball (bound_over_ball) for any later centre, and, when the endgame ends the
// phase, its per-iterate certificates for the point returned (bound_for).
void LogDetRun::endgame_then_resume(PathContext& ctx, Path& ph2, double t_stop) {
  const double sigma = sc_.sigma;
  internal::EndgameOptions eo;
  eo.gap_target = [&](double obj_scaled) { return sigma * gap_target(obj_scaled); };
  eo.sharper_target = [&](double obj_scaled) {
    return kSharpenShare * sigma * relative_target(obj_scaled);
  };
  eo.min_radius = o_.variable_bound;
  eo.allow_ball_drop = true;
  const internal::EndgameResult eg = run_endgame(ctx, eo, ps_.c, ph2, t_stop);
  const bool pressed = eg.iterates.empty() || eg.x.norm() > kBallActive * bar2_->radius();
  if (eg.certified && !pressed) {
    const auto [bound, floor] = bound_over_ball(eg);
    if (bound > ph2.bound) ph2.bound = bound, ph2.floor = floor;
  }
  record_endgame(details_->history, 2, eg, ph2.bound);
  if (!pressed && eg.objective <= ph2.objective) {
    ph2.centres.insert(ph2.centres.end(), eg.iterates.begin(), eg.iterates.end());
    ph2.x = eg.x;
    ph2.objective = eg.objective;
  }
  if (eg.converged && !pressed) {
    // The point returned is certified over a ball sized by its own norm (bound_for), which the
    // endgame's certificates allow and ph2.bound, over the whole ball, does not need.
    ph2.certificates = eg.certificates;
    return;
  }
  handover_ = false;
  // A pressed endgame's bound holds for the ball only, and so do the resumed path's, which keeps
  // the ball: its last point and gap still say where on the path to resume.
  const bool from_endgame = pressed && eg.certified && !eg.iterates.empty();
  const double gap = from_endgame ? eg.objective - eg.bound : ph2.objective - ph2.bound;
  // A gap at or below 0 (rounding) says nothing about the weight: then one step of mu.
  const double t_resume =
      gap > 0.0 ? std::max(t_stop * o_.mu, bar2_->theta() / gap) : t_stop * o_.mu;
  Path more = follow(
      ctx, ps_.c, from_endgame ? eg.x : ph2.x, t_resume,
      [](const Eigen::VectorXd&) { return false; },
      [&](const Path& p, bool certified, double t) { return phase2_at_centre(p, certified, t); });
  more.centres.insert(more.centres.begin(), ph2.centres.begin(), ph2.centres.end());
  if (ph2.certified && (!more.certified || ph2.bound > more.bound)) {
    more.bound = ph2.bound;
    more.floor = ph2.floor;
    more.certified = true;
  }
  // A failed resumption does not void the certificate the endgame already holds.
  if (more.kind == Path::kFailed && more.certified) more.kind = Path::kCentre;
  ph2 = std::move(more);
}

// The last centre whose margins pass the independent check with room above rounding; near the
// optimum of a problem whose solution lies on the boundary, the very last centre can be within
// rounding of it. Room means kReturnedPointRoom times the rounding level (the CSDP back-end's
// pull-back asks the same); failing that, the last centre that is clear at all. Dual bounds from
// later centres stay valid lower bounds. second: whether it clears the full room.
std::pair<Eigen::VectorXd, bool> LogDetRun::last_clear_centre(const Path& ph2) const {
  if (const Eigen::VectorXd* x = last_centre_clear_by(ph2.centres, kReturnedPointRoom))
    return {*x, true};
  if (const Eigen::VectorXd* x = last_centre_clear_by(ph2.centres, 1.0)) return {*x, false};
  return {ph2.x, false};
}

// Whether every block of the user's problem clears kReturnedPointRoom times its rounding level at
// xs (solver's variables).
bool LogDetRun::clear_for_return(const Eigen::VectorXd& xs) const {
  return clear_by(user_, to_user(xs), kReturnedPointRoom);
}

// The certified gap of the point returned_point would choose if the main iteration stopped at x
// with the iterates and certificates so far (EndgameOptions::returned_gap), with its last
// kReturnCandidates iterates as the centres: the pull towards every earlier one (each costs an
// eigenvalue decomposition per block) cost thm1_n16 a fifth of its solve time. An estimate that
// only decides whether the finish goes on (classify takes every centre): it can be optimistic
// where the fewer centres weaken bound_for's stale-ball test, or where no candidate clears and
// the fallback's gap is given.
double LogDetRun::returned_gap(const Eigen::VectorXd& x,
                               const internal::EndgameResult& so_far) const {
  Path p;
  p.x = x;
  p.bound = so_far.bound;
  p.certified = so_far.certified;
  p.floor = so_far.floor;
  const size_t nc = std::min(so_far.iterates.size(), kReturnCandidates);
  p.centres.assign(so_far.iterates.end() - long(nc), so_far.iterates.end());
  p.certificates = so_far.certificates;
  const Returned r = returned_point(p);
  return ps_.c.dot(r.x) - r.bound;
}

// xs steered off the boundary at constant objective (steer_into_interior, lmi/solver.hpp) with
// kReturnedPointRoom solver's rounding levels, if that point passes the user's check (larger rooms
// were tried and never passed where this one failed). It costs no objective, so it comes before
// any pull: on the Theorem-1 family the pull towards a centre cost up to 80 % of the relative gap
// target (docs/solver.md, "Limits", stop 23).
std::optional<Eigen::VectorXd> LogDetRun::steered_inside(const Eigen::VectorXd& xs) const {
  std::optional<Eigen::VectorXd> x = steer_into_interior(ps_, xs, kReturnedPointRoom);
  if (x && clear_for_return(*x)) return x;
  return std::nullopt;
}

// xs, if it is not clear already, steered (steered_inside) or else pulled into the interior
// towards the centres (pull_into_interior(), lmi/solver.hpp,
// in the solver's variables: the bound holds in any affine image of x), at the least room (in
// the solver's rounding levels) whose point passes the user's check: doubled from kMinPullRoom
// until it passes, then, with `refine`, bisected kRoomBisections times (in log scale) between the
// last room that failed and the first that passed. The objective cost of a pull is proportional to
// its room, and the two problems' rounding levels differ by the scaling. nullopt if no pull passes.
// `maxima`: the centres' block_maxima() in the solver's problem, filled at the first pull.
std::optional<Eigen::VectorXd> LogDetRun::pulled_inside(const Eigen::VectorXd& xs,
                                                        const std::vector<Eigen::VectorXd>& centres,
                                                        std::vector<BlockMaxima>* maxima,
                                                        bool refine) const {
  if (clear_for_return(xs)) return xs;
  if (std::optional<Eigen::VectorXd> s = steered_inside(xs)) return s;
  if (maxima->empty())
    for (const auto& c : centres) maxima->push_back(block_maxima(ps_, c));
  std::optional<Eigen::VectorXd> best;
  double failed = 0.0, passed = 0.0;
  const auto try_room = [&](double room) {
    Eigen::VectorXd x = xs;
    if (!pull_into_interior(ps_, centres, *maxima, &x, room)) return false;
    if (clear_for_return(x)) {
      best = std::move(x);
      passed = room;
    } else {
      failed = room;
    }
    return true;
  };
  for (double room = kMinPullRoom; room <= kMaxPullRoom && !best; room *= 2.0)
    if (!try_room(room)) return std::nullopt;
  for (int k = 0; refine && best && failed > 0.0 && k < kRoomBisections; ++k)
    try_room(std::sqrt(failed * passed));
  return best;
}

// The bound that certifies xs: the path's best bound, or, with the main iteration's per-iterate
// certificates, the best of them over the ball kCertificateRadius ||xs|| (at least variable_bound).
// A dual point's bound holds over any ball (DualCertificate), so sizing it by the point returned
// rather than by the last iterate is as rigorous, and it stops charging ten times the drift of the
// last iterates along a zero-cost recession direction (thm1_n24: ||x|| 194 -> 679 in the last step)
// to a point that did not drift. The ball must not contradict what the solver knows: a strictly
// feasible centre outside it with an objective below the bound shows that the optimum lies
// outside, so the ball then grows to hold that centre with the endgame's room (kStaleBound).
std::pair<double, double> LogDetRun::bound_for(const Eigen::VectorXd& xs, const Path& ph2) const {
  if (ph2.certificates.empty()) return {ph2.bound, ph2.floor};
  return internal::best_bound_for(xs.norm(), o_.variable_bound, ph2.certificates, ph2.centres,
                                  ps_.c);
}

// The point returned and its bound: of the path's last point and (with per-iterate certificates)
// its last kReturnCandidates centres, each pulled inside when it does not clear rounding
// kReturnedPointRoom-fold, the one with the least certified gap; failing all, the last clear
// centre (which may clear rounding only once, or not at all). Before stop 18 that centre was
// always taken: on the Theorem-1 family its objective lay up to 1e-6 (relative) above the last
// iterate's.
LogDetRun::Returned LogDetRun::returned_point(const Path& ph2) const {
  const auto [fallback, fallback_clear] = last_clear_centre(ph2);
  const auto [fb_bound, fb_floor] = bound_for(fallback, ph2);
  Returned best{fallback, fb_bound, fb_floor};
  bool best_clear = fallback_clear;
  std::vector<Eigen::VectorXd> candidates{ph2.x};
  const size_t nc = ph2.certificates.empty() ? 0 : std::min(ph2.centres.size(), kReturnCandidates);
  candidates.insert(candidates.end(), ph2.centres.end() - long(nc), ph2.centres.end());
  std::vector<BlockMaxima> maxima;  // of the centres, computed at the first pull
  const Eigen::VectorXd* winner = nullptr;
  // pulled_inside returns only points that clear kReturnedPointRoom-fold: they beat a fallback
  // that does not, whatever its gap (the status needs the room), and each other by gap.
  const auto consider = [&](const Eigen::VectorXd& xc, bool refine) {
    const std::optional<Eigen::VectorXd> x = pulled_inside(xc, ph2.centres, &maxima, refine);
    if (!x) return;
    const auto [bound, floor] = bound_for(*x, ph2);
    if (best_clear && ps_.c.dot(*x) - bound >= ps_.c.dot(best.x) - best.bound) return;
    best = {*x, bound, floor};
    best_clear = true;
    winner = &xc;
  };
  for (const auto& xc : candidates)
    if (xc.size() == fallback.size() && !(best_clear && xc == fallback)) consider(xc, false);
  if (winner) consider(*winner, true);  // the room refined for the winner only
  return best;
}

// The last of the centres whose every block clears room times its rounding level (in the
// independent check, user's units), or nullptr.
const Eigen::VectorXd* LogDetRun::last_centre_clear_by(const std::vector<Eigen::VectorXd>& centres,
                                                       double room) const {
  for (auto it = centres.rbegin(); it != centres.rend(); ++it)
    if (clear_by(user_, to_user(*it), room)) return &*it;
  return nullptr;
}

// Iterates that ran to the artificial ball: either a recession direction (unbounded), or a
// solution larger than the bound allows. Candidate rays: the far-out point's direction with its
// negligible components dropped, and the difference of the last two centres.
bool LogDetRun::verified_recession_ray(const Path& ph2) const {
  std::vector<Eigen::VectorXd> rays;
  Eigen::VectorXd dir = ph2.x / ph2.x.norm();
  for (Eigen::Index i = 0; i < dir.size(); ++i)
    if (std::abs(dir[i]) < 1e-9) dir[i] = 0.0;
  rays.push_back(dir);
  const size_t nc = ph2.centres.size();
  if (nc >= 2) rays.push_back(ph2.centres[nc - 1] - ph2.centres[nc - 2]);
  return std::any_of(rays.begin(), rays.end(), [&](const Eigen::VectorXd& d) {
    return ps_.c.dot(d) < 0.0 && bar2_->ray_max_eigenvalue(d) <= 1.0;
  });
}

// Classification: the point, its certified bound, and the status the independent check allows.
SdpResult LogDetRun::classify(Path ph2) {
  const Returned chosen = returned_point(ph2);
  ph2.objective = ps_.c.dot(chosen.x);
  ph2.bound = chosen.bound;
  ph2.floor = chosen.floor;
  res_.x = to_user(chosen.x);
  res_.objective = user_.c.dot(res_.x) + user_.c0;
  if (ph2.certified) {
    res_.dual_bound = ph2.bound / sc_.sigma + user_.c0;
    res_.suboptimality = std::max(0.0, res_.objective - res_.dual_bound);
  }
  if (ph2.at_ball && verified_recession_ray(ph2))
    return finish(SolutionStatus::kUnbounded,
                  "unbounded: the objective decreases along a verified recession direction d "
                  "(lambda_max of sum d_i F_i is at rounding level)");
  res_.margins = compute_margins(user_, res_.x);
  if (ph2.kind == Path::kIterationLimit || ph2.kind == Path::kTimeLimit)
    return finish(
        SolutionStatus::kIterationLimit,
        std::string(ph2.kind == Path::kTimeLimit ? "time" : "iteration") + " limit in phase II");
  if (ph2.kind == Path::kFailed)
    return finish(SolutionStatus::kNumericalError, "phase II: " + ph2.detail);
  return classify_certified(ph2);
}

// Independent verification (every block strictly negative definite in the user's data) and the
// optimality verdict from the certified gap.
SdpResult LogDetRun::classify_certified(const Path& ph2) {
  const MarginCheck margins = check_margins(res_.margins);
  if (margins.violated)
    return finish(SolutionStatus::kNumericalError,
                  "independent check failed: " + margins.summary + ", above 0");
  const bool near_zero = margins.near_zero;
  const double tolerance = gap_target(ph2.objective) * (1.0 + kGapSlack);
  const bool gap_ok = ph2.certified && res_.suboptimality <= tolerance;
  if (!ph2.certified)
    return finish(SolutionStatus::kNumericalError,
                  "no dual certificate: the suboptimality of the returned point is unknown");
  if (res_.suboptimality > kLooseGap * std::max(1.0, std::abs(res_.objective)))
    return finish(SolutionStatus::kNumericalError,
                  "the certified suboptimality " + std::to_string(res_.suboptimality) +
                      " of this strictly feasible point is above 1e-4 relative (best bound " +
                      std::to_string(res_.dual_bound) + ")");
  if (gap_ok && !near_zero && !gave_up_certificate_ && !ph2.at_ball)
    return finish(SolutionStatus::kSolved, "solved");
  char above[160];
  std::snprintf(above, sizeof above,
                "the suboptimality bound %.3e is above the tolerance %.3e (objective %.10e)",
                res_.suboptimality, tolerance, res_.objective);
  std::string why = near_zero ? "a margin is within rounding of 0" : above;
  if (!gap_ok && res_.suboptimality <= 10.0 * ph2.floor / sc_.sigma)
    why = "the dual certificate is limited by rounding";
  if (gave_up_certificate_) why = "no dual certificate reached the tolerance";
  if (ph2.at_ball)
    why = "the solution lies at the artificial bound ||x_scaled|| <= max_variable_bound (raise it)";
  return finish(SolutionStatus::kSolvedInaccurate, "solved inaccurately: " + why);
}

}  // namespace

SdpResult IpoptLogDetSolver::solve(const SdpProblem& user) const {
  return solve_from(user, Eigen::VectorXd());
}

SdpResult IpoptLogDetSolver::solve_from(const SdpProblem& user, const Eigen::VectorXd& hint) const {
  SdpResult r = LogDetRun(options_, user).run(hint);
  if (settles_problem(r) || !options_.facial_reduction ||
      r.presolve.find(kFacialReductionReport) == std::string::npos)
    return r;
  Options whole = options_;
  whole.facial_reduction = false;
  whole.time_limit = std::max(0.0, options_.time_limit - r.seconds);
  if (!(whole.time_limit > 0.0)) return r;
  return prefer_settled(std::move(r), LogDetRun(whole, user).run(hint));
}

}  // namespace filtersynth::synthesis
