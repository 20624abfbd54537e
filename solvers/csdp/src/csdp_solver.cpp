#include "filtersynth/solvers/csdp_solver.hpp"

#include "filtersynth/lmi/presolve.hpp"

#include "csdp_interface.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kEps = std::numeric_limits<double>::epsilon();
// Recomputed residuals may exceed CSDP's own by this factor before a code-0 answer is demoted
// to solved-inaccurate, and certificates may miss CSDP's own thresholds by it: the recomputation
// sums in a different order and works on the PSD part of X.
constexpr double kRecomputeSlack = 10.0;
// An absolute gap, relative to the largest |c_i|, that counts as closed whatever the objective (an
// optimum of exactly 0): IpoptLogDetSolver::Options::abs_gap_tol's default, on its cost scale.
constexpr double kAbsoluteGap = 1e-12;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string describe(int code) {
  switch (code) {
    case 0:
      return "solved to optimality";
    case 1:
      return "primal infeasible";
    case 2:
      return "dual infeasible";
    case 3:
      return "solved to near optimality";
    case 4:
      return "maximum iterations reached";
    case 5:
      return "stuck at edge of primal feasibility";
    case 6:
      return "stuck at edge of dual feasibility";
    case 7:
      return "lack of progress";
    case 8:
      return "X, Z or O was singular";
    case 9:
      return "NaN or Inf values encountered";
    case 10:
      return "stopped by user_exit";
  }
  return "unknown return code";
}

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

struct Outcome {
  SolutionStatus status = SolutionStatus::kNotSolved;
  std::string message;
};

// sum_j tr(F_ji X_j) for every column i of the data (the last one is F_0).
Eigen::VectorXd traces(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& X) {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(p.num_variables() + 1);
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    const SdpBlock& b = p.blocks[j];
    for (int col = 0; col < b.data.outerSize(); ++col) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, col); it; ++it) {
        const auto [r, c] = SdpBlock::unpack_index(it.row());
        t[col] += (r == c ? 1.0 : 2.0) * it.value() * X[j](r, c);
      }
    }
  }
  return t;
}

// Eigenvalues below 0 set to 0; *min_eig takes the smallest eigenvalue seen.
Eigen::MatrixXd psd_part(const Eigen::MatrixXd& M, double* min_eig) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
  *min_eig = std::min(*min_eig, es.eigenvalues().minCoeff());
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
         es.eigenvectors().transpose();
}

double min_eigenvalue(const std::vector<Eigen::MatrixXd>& M) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& b : M)
    m = std::min(m, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(b, Eigen::EigenvaluesOnly)
                        .eigenvalues()
                        .minCoeff());
  return m;
}

Eigen::VectorXd expand(const Eigen::VectorXd& y, const std::vector<int>& kept, int m) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
  for (size_t t = 0; t < kept.size(); ++t) x[kept[t]] = y[Eigen::Index(t)];
  return x;
}

// The gap relative to the objective itself: max(|objective|, |bound|) instead of CSDP's
// 1 + |objective| + |bound|, which no longer scales once the objective is far below 1.
bool gap_within(const SdpProblem& p, const SdpResult& r, const CsdpSolver::Options& o) {
  const double size = std::max(std::abs(r.objective), std::abs(r.dual_bound));
  const double cost = p.c.size() > 0 ? p.c.lpNorm<Eigen::Infinity>() : 0.0;
  return r.suboptimality <= kRecomputeSlack * o.objtol * size + kAbsoluteGap * cost;
}

// Margins of a point that CSDP returned as a solution: code 0 may become kSolved, code 3 at
// best kSolvedInaccurate (see the header).
Outcome classify_solution(const SdpProblem& p, int code, const MarginCheck& mc,
                          const CsdpSolverDetails& d, const SdpResult& res,
                          const CsdpSolver::Options& o) {
  if (mc.violated)
    return {SolutionStatus::kNumericalError, "independent check failed: " + mc.summary};
  std::string why;
  if (code == 3) why = "CSDP solved to near optimality only (return code 3)";
  if (mc.near_zero) why = "a margin is within rounding of 0 (" + mc.summary + ")";
  if (d.relative_primal_infeasibility > kRecomputeSlack * o.axtol)
    why = fmt("the recomputed relative primal infeasibility %.2e is above axtol",
              d.relative_primal_infeasibility);
  if (std::abs(d.relative_gap) > kRecomputeSlack * o.objtol)
    why = fmt("the recomputed relative gap %.2e is above objtol", d.relative_gap);
  else if (!gap_within(p, res, o))
    why =
        fmt("the gap %.2e is above objtol relative to the objective %.3e (CSDP's test is "
            "relative to 1 + |objective|)",
            res.suboptimality, res.objective);
  if (why.empty()) return {SolutionStatus::kSolved, "solved"};
  return {SolutionStatus::kSolvedInaccurate, "solved inaccurately: " + why};
}

// Code 2: X is a Farkas certificate of our infeasibility when tr(F_0 X) > 0 and tr(F_i X) = 0.
// With residuals r_i = tr(F_i X), every feasible x has 0 >= tr(F(x) X) = tr(F_0 X) + r'x, so
// none lies within ||x|| < tr(F_0 X) / ||r||.
Outcome classify_farkas(const SdpProblem& p, const CsdpSolver::Options& o, CsdpSolverDetails* d) {
  double min_eig = std::numeric_limits<double>::infinity();
  std::vector<Eigen::MatrixXd> Xp;
  for (const auto& b : d->X) Xp.push_back(psd_part(b, &min_eig));
  const Eigen::VectorXd t = traces(p, Xp);
  const double value = t[p.num_variables()], residual = t.head(p.num_variables()).norm();
  d->farkas_value = value;
  d->farkas_radius = residual > 0.0 ? value / residual : std::numeric_limits<double>::infinity();
  const std::string cert =
      fmt("Farkas certificate X >= 0 with tr(F_0 X) = %.3e and ||(tr(F_i X))_i|| = %.3e", value,
          residual);
  if (value > 0.0 && d->farkas_radius >= o.dinftol / kRecomputeSlack) {
    return {SolutionStatus::kInfeasible,
            "infeasible: CSDP's " + cert +
                fmt(": no x with ||x|| < %.3e satisfies the LMIs", d->farkas_radius)};
  }
  return {SolutionStatus::kNumericalError,
          "CSDP reported infeasibility (return code 2), but its " + cert + " does not verify"};
}

// Code 1: y is a ray d with c'd < 0 along which every F_j(x + s d) decreases or stays
// (sum_i d_i F_ji <= 0). Verified here; feasibility is established by the caller.
Outcome classify_ray(const SdpProblem& p, const Eigen::VectorXd& d, const CsdpSolver::Options& o) {
  const double cd = p.c.dot(d);
  double worst = -std::numeric_limits<double>::infinity();
  bool ok = cd < 0.0;
  for (const auto& b : p.blocks) {
    const Eigen::MatrixXd D = b.value(d) - b.coefficient(p.num_variables());
    const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D, Eigen::EigenvaluesOnly)
                            .eigenvalues()
                            .maxCoeff();
    worst = std::max(worst, lmax);
    ok = ok && lmax <= std::max(64.0 * kEps * D.norm(), kRecomputeSlack * std::abs(cd) / o.pinftol);
  }
  const std::string ray =
      fmt("ray d with c'd = %.3e and lambda_max(sum d_i F_i) = %.3e", cd, worst);
  if (ok)
    return {SolutionStatus::kUnbounded,
            "unbounded: the objective decreases without bound along CSDP's " + ray};
  return {
      SolutionStatus::kNumericalError,
      "CSDP reported primal infeasibility (return code 1), but its " + ray + " does not verify"};
}

// Interior pull-back (header, "Interior pull-back"; the bound is pull_into_interior()'s in
// lmi/solver.hpp). Returns false (x unchanged) when no iterate is strictly inside.
bool pull_back(const SdpProblem& p, const std::vector<Eigen::VectorXd>& iterates,
               Eigen::VectorXd* x, CsdpSolverDetails* d) {
  const std::optional<PullBack> pb = synthesis::pull_into_interior(p, iterates, x);
  if (!pb) return false;
  d->interior_point = iterates[size_t(pb->from)];
  d->interior_step = pb->step;
  d->interior_iterate = pb->from;
  return true;
}

// The quantities of CsdpSolverDetails and SdpResult that are recomputed from p, x and CSDP's
// X (in d) and Z; the dual residual at CSDP's own point x_csdp (before the pull-back).
void evaluate(const SdpProblem& p, const Eigen::VectorXd& x_csdp, const Eigen::VectorXd& x,
              const std::vector<Eigen::MatrixXd>& Z, CsdpSolverDetails* d, SdpResult* res) {
  res->x = x;
  res->objective = p.c.dot(x) + p.c0;
  res->margins = compute_margins(p, x);
  double min_eig = std::numeric_limits<double>::infinity();
  std::vector<Eigen::MatrixXd> Xp;
  for (const auto& b : d->X) Xp.push_back(psd_part(b, &min_eig));
  d->min_eigenvalue_x = min_eig;
  d->min_eigenvalue_z = min_eigenvalue(Z);
  const int m = p.num_variables();
  const Eigen::VectorXd t = traces(p, Xp);
  res->dual_bound = t[m] + p.c0;
  res->suboptimality = std::max(0.0, res->objective - res->dual_bound);
  d->relative_primal_infeasibility = (p.c + t.head(m)).norm() / (1.0 + p.c.norm());
  d->relative_gap = (res->objective - res->dual_bound) /
                    (1.0 + std::abs(res->objective) + std::abs(res->dual_bound));
  double dres = 0.0, f0 = 0.0;
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    dres += (p.blocks[j].value(x_csdp) + Z[j]).squaredNorm();
    f0 += p.blocks[j].coefficient(m).squaredNorm();
  }
  d->relative_dual_infeasibility = std::sqrt(dres) / (1.0 + std::sqrt(f0));
}

Outcome run_and_classify(const SdpProblem& p, const std::vector<int>& kept,
                         const CsdpSolver::Options& o, Clock::time_point deadline,
                         CsdpSolverDetails* d, SdpResult* res, bool allow_phase1);

// A solution with no room left after the pull-back (every iterate on the boundary too): CSDP's
// phase I either finds a strictly feasible point, which serves the pull-back, or certifies that
// no x has a margin above kPhase1Zero (relative to the data): the problem has no strictly
// feasible point, and strict LMIs are infeasible (as the barrier back-end reports it).
Outcome phase1(const SdpProblem& p, const std::vector<int>& kept, const CsdpSolver::Options& o,
               Clock::time_point deadline, Eigen::VectorXd* x, CsdpSolverDetails* d,
               SdpResult* res) {
  constexpr double kPhase1Zero = 1e-8;
  const int m = p.num_variables();
  std::vector<int> kept1 = kept;
  kept1.push_back(m);
  SdpResult r1;
  CsdpSolverDetails d1;
  const Outcome o1 = run_and_classify(margin_problem(p), kept1, o, deadline, &d1, &r1, false);
  res->iterations += r1.iterations;
  if (r1.x.size() != m + 1) return {};
  if (pull_back(p, {Eigen::VectorXd(r1.x.head(m))}, x, d)) return {};
  double scale = 1.0;
  for (const auto& b : p.blocks) scale = std::max(scale, b.coefficient(m).norm());
  const bool certified =
      o1.status == SolutionStatus::kSolved || o1.status == SolutionStatus::kSolvedInaccurate;
  if (!certified || r1.dual_bound < -kPhase1Zero * scale) return {};
  return {SolutionStatus::kInfeasible,
          fmt("infeasible: no strictly feasible point (CSDP's phase I bounds the largest margin "
              "of any x by %.3e, below %.1e)",
              -r1.dual_bound, kPhase1Zero * scale)};
}

// One CSDP run on the kept variables, classified by its return code (see the header).
Outcome run_and_classify(const SdpProblem& p, const std::vector<int>& kept,
                         const CsdpSolver::Options& o, Clock::time_point deadline,
                         CsdpSolverDetails* d, SdpResult* res, bool allow_phase1) {
  const double time_limit = std::chrono::duration<double>(deadline - Clock::now()).count();
  internal::CsdpRun run = internal::run_csdp(p, kept, o, time_limit);
  const int code = run.return_code;
  d->return_code = code;
  d->primal_objective = run.primal_objective;
  d->dual_objective = run.dual_objective;
  d->X = std::move(run.X);
  d->iterates = std::move(run.iterates);
  res->iterations += run.iterations;
  const Eigen::VectorXd x_csdp = expand(run.y, kept, p.num_variables());
  if (code == 2) return classify_farkas(p, o, d);
  if (code == 1) return classify_ray(p, x_csdp, o);
  Eigen::VectorXd x = x_csdp;
  const bool solution = code == 0 || code == 3;
  if (solution && !clear_by(p, x, 1.0)) {  // check_margins' near_zero, without eigenvectors
    std::vector<Eigen::VectorXd> iterates;
    for (const auto& y : run.iterate_y) iterates.push_back(expand(y, kept, p.num_variables()));
    if (!pull_back(p, iterates, &x, d) && allow_phase1) {
      const Outcome none = phase1(p, kept, o, deadline, &x, d, res);
      if (none.status == SolutionStatus::kInfeasible) return none;
    }
  }
  evaluate(p, x_csdp, x, run.Z, d, res);
  if (solution) return classify_solution(p, code, check_margins(res->margins), *d, *res, o);
  if (code == 4)
    return {
        SolutionStatus::kIterationLimit,
        "iteration limit: CSDP stopped after max_iterations = " + std::to_string(o.max_iterations)};
  if (code == 10 && run.timed_out)
    return {SolutionStatus::kIterationLimit,
            fmt("time limit: CSDP stopped after %.3g s", o.time_limit)};
  return {SolutionStatus::kNumericalError,
          "CSDP: " + describe(code) + " (return code " + std::to_string(code) + ")"};
}

// No variable enters any block: the LMIs are the constants F_j0, decided by their margins.
Outcome constant_problem(const SdpProblem& p, SdpResult* res) {
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(p.num_variables());
  res->margins = compute_margins(p, x);
  const MarginCheck mc = check_margins(res->margins);
  if (mc.violated)
    return {SolutionStatus::kInfeasible,
            "infeasible: no variable enters the LMIs, and " + mc.summary};
  res->x = x;
  res->objective = p.c.dot(x) + p.c0;
  res->dual_bound = res->objective;
  res->suboptimality = 0.0;
  if (mc.near_zero)
    return {SolutionStatus::kSolvedInaccurate,
            "solved inaccurately: a margin is within rounding of 0 (" + mc.summary + ")"};
  return {SolutionStatus::kSolved, "solved"};
}

}  // namespace

bool CsdpSolver::Options::is_valid(std::string* error) const {
  auto bad = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(axtol))
    return bad("axtol: finite value > 0 expected, " + std::to_string(axtol) + " given");
  if (!positive(atytol))
    return bad("atytol: finite value > 0 expected, " + std::to_string(atytol) + " given");
  if (!positive(objtol))
    return bad("objtol: finite value > 0 expected, " + std::to_string(objtol) + " given");
  if (!positive(pinftol))
    return bad("pinftol: finite value > 0 expected, " + std::to_string(pinftol) + " given");
  if (!positive(dinftol))
    return bad("dinftol: finite value > 0 expected, " + std::to_string(dinftol) + " given");
  if (max_iterations < 1)
    return bad("max_iterations: >= 1 expected, " + std::to_string(max_iterations) + " given");
  if (!(minstepfrac > 0.0 && minstepfrac <= maxstepfrac && maxstepfrac < 1.0))
    return bad("minstepfrac, maxstepfrac: 0 < minstepfrac <= maxstepfrac < 1 expected");
  if (!positive(minstepp)) return bad("minstepp: finite value > 0 expected");
  if (!positive(minstepd)) return bad("minstepd: finite value > 0 expected");
  if (!(perturbobj >= 0.0) || !std::isfinite(perturbobj))
    return bad("perturbobj: finite value >= 0 expected");
  if (!(time_limit > 0.0))
    return bad("time_limit: > 0 expected, " + std::to_string(time_limit) + " given");
  if (print_level < 0)
    return bad("print_level: >= 0 expected, " + std::to_string(print_level) + " given");
  return true;
}

namespace {

// CSDP's own figures of a reduced solve, stated for the original problem: X padded with zeros on
// the removed rows (dense N x N per block, as CSDP returns it), variable indices mapped back.
void lift_details(const Presolved& pre, SdpResult* r) {
  const auto* d = r->details_as<CsdpSolverDetails>();
  if (!d) return;
  auto lifted = std::make_shared<CsdpSolverDetails>(*d);
  lifted->X = pre.to_original_dual(d->X, false);
  for (int& i : lifted->dropped_variables) i = pre.kept[size_t(i)];
  if (lifted->interior_point.size() == pre.problem.num_variables())
    lifted->interior_point = pre.to_original(lifted->interior_point);
  r->details = std::move(lifted);
}

// A result of the problem with cost c / v, stated for the problem with cost c: the same x, the
// objective recomputed, the bound and CSDP's figures multiplied back by v, X (A*(X) = c / v) too.
SdpResult unscale_cost(SdpResult r, const SdpProblem& p, double v) {
  if (r.x.size() == p.num_variables()) r.objective = p.c.dot(r.x) + p.c0;
  if (r.dual_bound > -1e300) r.dual_bound *= v;
  if (r.suboptimality < 1e300) r.suboptimality = std::max(0.0, r.objective - r.dual_bound);
  if (const auto* d = r.details_as<CsdpSolverDetails>()) {
    auto u = std::make_shared<CsdpSolverDetails>(*d);
    u->primal_objective *= v, u->dual_objective *= v;
    for (auto& X : u->X) X *= v;
    for (auto& it : u->iterates) it.primal_objective *= v, it.dual_objective *= v;
    u->cost_scale /= v;
    r.details = std::move(u);
  }
  return r;
}

// 0 solved, 1 solved inaccurately, 2 anything else.
int success_rank(const SdpResult& r) {
  return r.status == SolutionStatus::kSolved ? 0 : r.is_success() ? 1 : 2;
}

}  // namespace

SdpResult CsdpSolver::solve(const SdpProblem& p) const {
  SdpResult r = solve_as_given(p);
  const double v = std::max(std::abs(r.objective), std::abs(r.dual_bound));
  // From |objective| = 1 on, CSDP's 1 + |objective| test is relative already.
  if (!r.is_success() || gap_within(p, r, options_) || !(v > 0.0) || v >= 1.0) return r;
  SdpProblem q = p;
  q.c /= v;
  q.c0 /= v;
  SdpResult n = unscale_cost(solve_as_given(q), p, v);
  n.iterations += r.iterations;
  n.seconds += r.seconds;
  if (success_rank(n) > success_rank(r)) return r;
  n.message +=
      fmt(" (cost normalised by 1 / %.3e for CSDP: its gap test is relative to 1 + "
          "|objective|, and the first solve's gap %.2e was not small against %.3e)",
          v, r.suboptimality, r.objective);
  return n;
}

SdpResult CsdpSolver::solve_as_given(const SdpProblem& p) const {
  const Clock::time_point start = Clock::now();
  SdpResult res;
  auto details = std::make_shared<CsdpSolverDetails>();
  auto finish = [&](Outcome out) {
    res.status = out.status;
    res.message = std::move(out.message);
    res.seconds = seconds_since(start);
    res.details = details;
    return res;
  };
  std::string err;
  if (!options_.is_valid(&err)) return finish({SolutionStatus::kInvalidInput, "options: " + err});
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return finish({SolutionStatus::kInvalidInput, e.what()});
  }
  // Monotone free variables (lmi/presolve.hpp): CSDP solves the reduced problem, whose dual has
  // the interior the original's lacks.
  if (const Presolved pre = presolve(p, options_.facial_reduction); !pre.faces.empty()) {
    SdpResult r = lift_result(pre, p, solve(pre.problem));
    lift_details(pre, &r);
    if (settles_problem(r)) return r;
    CsdpSolver::Options whole = options_;
    whole.facial_reduction = false;
    return prefer_settled(std::move(r), CsdpSolver(whole).solve(p));
  }
  // CSDP stops the process on a constraint matrix A_i = 0: such variables stay out of it.
  std::vector<int> kept;
  int free_cost = -1;
  for (int i = 0; i < p.num_variables(); ++i) {
    if (p.enters_some_block(i)) {
      kept.push_back(i);
    } else {
      details->dropped_variables.push_back(i);
      if (p.c[i] != 0.0 && free_cost < 0) free_cost = i;
    }
  }
  auto solve_kept = [&](const SdpProblem& q, CsdpSolverDetails* d) {
    if (kept.empty()) return constant_problem(q, &res);
    const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(options_.time_limit));
    return run_and_classify(q, kept, options_, deadline, d, &res, true);
  };
  Outcome out = free_cost >= 0
                    ? Outcome{SolutionStatus::kUnbounded,
                              "unbounded: variable '" + p.variable_name(free_cost) +
                                  "' enters no LMI and has cost " + fmt("%.3e", p.c[free_cost])}
                    : solve_kept(p, details.get());
  if (out.status != SolutionStatus::kUnbounded) return finish(out);
  // A verified ray proves unboundedness once a feasible point exists: the same LMIs, cost 0.
  SdpProblem feasibility = p;
  feasibility.c.setZero();
  CsdpSolverDetails feasibility_details;
  const Outcome f = solve_kept(feasibility, &feasibility_details);
  if (f.status == SolutionStatus::kSolved || f.status == SolutionStatus::kSolvedInaccurate) {
    res.objective = p.c.dot(res.x) + p.c0;
    res.dual_bound = -1e300;
    res.suboptimality = 1e300;
    return finish({SolutionStatus::kUnbounded, out.message + "; x is a feasible point"});
  }
  res.x.resize(0);
  if (f.status == SolutionStatus::kInfeasible) return finish(f);
  return finish({SolutionStatus::kNumericalError,
                 out.message + ", but no feasible point was established (" + f.message + ")"});
}

}  // namespace filtersynth::synthesis
