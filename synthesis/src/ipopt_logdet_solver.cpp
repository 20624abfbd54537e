#include "filtersynth/synthesis/ipopt_logdet_solver.hpp"

#include "internal/barrier.hpp"
#include "internal/ipopt_centering.hpp"
#include "internal/scaling.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

using Clock = std::chrono::steady_clock;
using internal::LogDetBarrier;
using internal::IpoptCentering;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Outcome of one run of the path-following loop.
struct Path {
  enum Kind { kCentre, kStopped, kIterationLimit, kTimeLimit, kFailed } kind = kFailed;
  Eigen::VectorXd x;
  double objective = 0.0;   // c'x (scaled units, without c0)
  double bound = -std::numeric_limits<double>::infinity();  // certified lower bound
  bool certified = false;
  std::string detail;
};

struct PathContext {
  LogDetBarrier& barrier;
  IpoptCentering& centering;
  const IpoptLogDetSolver::Options& options;
  Clock::time_point start;
  SdpResult& result;
  int phase;
  int* steps;  // centering steps used so far (shared by both phases)
};

// Ipopt's gradient tolerance for a centering at weight t: the gradient t c + grad(phi) has entries
// of size t |c| away from the centre, so the tolerance is relative to that.
double centering_tol(double t, const Eigen::VectorXd& c) { return 1e-9 * std::max(1.0, t * c.lpNorm<Eigen::Infinity>()); }

// t minimising || t c + grad phi(x) ||_{H^-1} (Boyd & Vandenberghe, 11.3.1), clamped.
double initial_t(LogDetBarrier& barrier, const Eigen::VectorXd& c, const Eigen::VectorXd& x) {
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  if (!barrier.derivatives(x, &g, &H)) return 1.0;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  if (ldlt.info() != Eigen::Success) return 1.0;
  const Eigen::VectorXd u = ldlt.solve(c);
  const double t = -u.dot(g) / u.dot(c);
  if (!std::isfinite(t) || t <= 0.0) return 1.0;
  return std::clamp(t, 1e-6, 1e6);
}

// Follows the central path of min c'x from the strictly feasible x0, starting at weight t0.
//   inner_stop(x): asked at every accepted Ipopt iterate (early exit, e.g. phase I success).
//   at_centre(path): asked after every certified centering; true ends the loop (kCentre).
template <class InnerStop, class AtCentre>
Path follow(PathContext& ctx, const Eigen::VectorXd& c, Eigen::VectorXd x, double t, const InnerStop& inner_stop,
            const AtCentre& at_centre) {
  const auto& o = ctx.options;
  Path path;
  std::function<bool(const Eigen::VectorXd&)> stop = inner_stop;
  int retries = 0;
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
    internal::CenteringResult cr = ctx.centering.run(c, t, x, centering_tol(t, c), o.max_inner_iterations, remaining, stop);
    x = cr.x;
    ctx.result.iterations += cr.iterations;
    path.x = x;
    path.objective = c.dot(x);
    if (cr.stopped) {
      path.kind = Path::kStopped;
      return path;
    }
    // Certificate from the Newton step at x (docs/solver.md, "Dual bound").
    Eigen::VectorXd g;
    Eigen::MatrixXd H;
    bool certified = false;
    double bound = -std::numeric_limits<double>::infinity(), residual = 0.0, decrement = 0.0;
    if (ctx.barrier.derivatives(x, &g, &H)) {
      g += t * c;
      Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
      if (ldlt.info() == Eigen::Success) {
        const Eigen::VectorXd dx = -ldlt.solve(g);
        decrement = std::sqrt(std::max(0.0, -g.dot(dx)));
        certified = ctx.barrier.dual_bound(c, dx, t, &bound, &residual) &&
                    residual <= 1e-8 * std::max(1.0, c.lpNorm<Eigen::Infinity>()) && std::isfinite(bound);
      }
    }
    IterationRecord rec;
    rec.phase = ctx.phase;
    rec.t = t;
    rec.objective = path.objective;
    rec.gap_bound = certified ? path.objective - bound : std::numeric_limits<double>::infinity();
    rec.inner_iterations = cr.iterations;
    ctx.result.history.push_back(rec);
    if (o.verbosity >= 1) {
      std::fprintf(stderr, "phase %d  t %.3e  obj %+.10e  gap %.3e  newton-dec %.2e  dual-res %.1e  ipopt %d it (%s)\n",
                   ctx.phase, t, path.objective, rec.gap_bound, decrement, residual, cr.iterations, cr.ipopt_status.c_str());
    }
    if (certified) {
      path.bound = std::max(path.bound, bound);
      path.certified = true;
    }
    if (cr.failed && !certified) {
      if (retries++ < 2) continue;  // Ipopt gave up: one more try from the point it reached
      path.kind = Path::kFailed;
      path.detail = "Ipopt: " + cr.ipopt_status;
      return path;
    }
    if (at_centre(path, certified, t)) {
      path.kind = Path::kCentre;
      return path;
    }
    if (!certified && decrement > 0.5 && retries++ < 2) continue;  // re-centre at the same t
    retries = 0;
    t *= o.mu;
  }
}

}  // namespace

bool IpoptLogDetSolver::Options::is_valid(std::string* error) const {
  auto bad = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(rel_gap_tol >= 0.0) || !std::isfinite(rel_gap_tol)) return bad("rel_gap_tol: finite value >= 0 expected");
  if (!(abs_gap_tol >= 0.0) || !std::isfinite(abs_gap_tol)) return bad("abs_gap_tol: finite value >= 0 expected");
  if (rel_gap_tol == 0.0 && abs_gap_tol == 0.0) return bad("rel_gap_tol, abs_gap_tol: at least one must be > 0");
  if (!(mu > 1.0) || !std::isfinite(mu)) return bad("mu: finite value > 1 expected, " + std::to_string(mu) + " given");
  if (max_centering_steps < 1) return bad("max_centering_steps: >= 1 expected");
  if (max_inner_iterations < 1) return bad("max_inner_iterations: >= 1 expected");
  if (!(time_limit > 0.0)) return bad("time_limit: > 0 expected");
  if (scaling_passes < 0) return bad("scaling_passes: >= 0 expected");
  if (sparse_threshold < 1) return bad("sparse_threshold: >= 1 expected");
  if (!(sparse_density >= 0.0 && sparse_density <= 1.0)) return bad("sparse_density: value in [0, 1] expected");
  if (!(unbounded_threshold > 0.0)) return bad("unbounded_threshold: > 0 expected");
  return true;
}

SdpResult IpoptLogDetSolver::solve(const SdpProblem& user) const {
  const Clock::time_point start = Clock::now();
  SdpResult res;
  auto finish = [&](SolutionStatus s, std::string msg) {
    res.status = s;
    res.message = std::move(msg);
    res.seconds = seconds_since(start);
    return res;
  };
  std::string err;
  if (!options_.is_valid(&err)) return finish(SolutionStatus::kInvalidInput, "options: " + err);
  try {
    user.validate();
  } catch (const std::invalid_argument& e) {
    return finish(SolutionStatus::kInvalidInput, e.what());
  }
  const int m = user.num_variables();

  // Variables that enter no block: a cost on one makes the problem unbounded; otherwise it is 0.
  std::vector<int> keep;
  for (int i = 0; i < m; ++i) {
    bool used = false;
    for (const auto& b : user.blocks) used = used || b.data.col(i).nonZeros() > 0;
    if (used) {
      keep.push_back(i);
    } else if (user.c[i] != 0.0) {
      const std::string who = user.variable_names.empty() ? "x_" + std::to_string(i + 1) : user.variable_names[i];
      return finish(SolutionStatus::kUnbounded, "variable " + who + " has cost " + std::to_string(user.c[i]) +
                                                    " and enters no constraint: the objective is unbounded below");
    }
  }
  SdpProblem reduced;
  const SdpProblem* pr = &user;
  if (int(keep.size()) != m) {
    reduced.c.resize(Eigen::Index(keep.size()));
    for (size_t k = 0; k < keep.size(); ++k) reduced.c[Eigen::Index(k)] = user.c[keep[k]];
    for (const auto& b : user.blocks) {
      SdpBlock nb = b;
      Eigen::SparseMatrix<double> d(b.data.rows(), Eigen::Index(keep.size() + 1));
      std::vector<Eigen::Triplet<double>> t;
      for (size_t k = 0; k <= keep.size(); ++k) {
        const int src = k < keep.size() ? keep[k] : m;
        for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, src); it; ++it) t.emplace_back(int(it.row()), int(k), it.value());
      }
      d.setFromTriplets(t.begin(), t.end());
      nb.data = std::move(d);
      reduced.blocks.push_back(std::move(nb));
    }
    pr = &reduced;
  }
  const int mr = pr->num_variables();
  const internal::Scaling sc = options_.scale ? internal::equilibrate(*pr, options_.scaling_passes) : internal::identity_scaling(*pr);
  const SdpProblem ps = internal::apply_scaling(*pr, sc);
  const internal::BarrierOptions bopt{options_.sparse_threshold, options_.sparse_density};

  auto to_user = [&](const Eigen::VectorXd& xs) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
    for (int k = 0; k < mr; ++k) x[keep[k]] = sc.s[k] * xs[k];
    return x;
  };
  auto max_eig = [](const SdpProblem& p, const Eigen::VectorXd& x) {
    double worst = -std::numeric_limits<double>::infinity();
    for (const auto& b : p.blocks) {
      const Eigen::MatrixXd F = b.value(x);
      worst = std::max(worst, b.diagonal ? F.diagonal().maxCoeff()
                                         : Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
    }
    return worst;
  };

  int steps = 0;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(mr);
  const double lambda0 = max_eig(ps, x);
  // ---- Phase I: minimise s subject to F_j(x) - s I <= 0.
  if (!(lambda0 < 0.0)) {
    SdpProblem p1 = ps;
    p1.c = Eigen::VectorXd::Zero(mr + 1);
    p1.c[mr] = 1.0;
    p1.variable_names.clear();
    for (auto& b : p1.blocks) {
      std::vector<Eigen::Triplet<double>> t;
      for (int k = 0; k <= mr; ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, k); it; ++it) t.emplace_back(int(it.row()), k == mr ? mr + 1 : k, it.value());
      for (int a = 0; a < b.size; ++a) t.emplace_back(int(SdpBlock::packed_index(a, a)), mr, -1.0);
      b.data.resize(b.data.rows(), mr + 2);
      b.data.setFromTriplets(t.begin(), t.end());
    }
    LogDetBarrier bar1(p1, bopt);
    IpoptCentering cen1(bar1, options_.verbosity);
    PathContext ctx{bar1, cen1, options_, start, res, 1, &steps};
    Eigen::VectorXd x1 = Eigen::VectorXd::Zero(mr + 1);
    x1[mr] = std::max(lambda0, 0.0) + 1.0;
    const double t1 = initial_t(bar1, p1.c, x1);
    const double target = 1e-3;  // stop Phase I once every block is below -1e-3 I (scaled units)
    const Path ph1 = follow(
        ctx, p1.c, x1, t1, [&](const Eigen::VectorXd& xv) { return xv[mr] < -target; },
        [&](const Path& p, bool certified, double) {
          if (p.objective < 0.0) return true;                // strictly feasible
          if (certified && p.bound > 0.0) return true;       // certified infeasible
          return certified && p.objective - p.bound <= 1e-10;  // optimum 0 within tolerance
        });
    const double s_best = ph1.x[mr];
    if (ph1.kind == Path::kIterationLimit || ph1.kind == Path::kTimeLimit) {
      res.x = to_user(ph1.x.head(mr));
      return finish(SolutionStatus::kIterationLimit,
                    std::string(ph1.kind == Path::kTimeLimit ? "time" : "iteration") +
                        " limit in phase I (best max-eigenvalue margin " + std::to_string(s_best) + ", scaled units)");
    }
    if (ph1.kind == Path::kFailed) return finish(SolutionStatus::kNumericalError, "phase I: " + ph1.detail);
    if (!(s_best < 0.0)) {
      // Best margin in the user's units, computed independently.
      res.margins = compute_margins(user, to_user(ph1.x.head(mr)));
      double worst = -std::numeric_limits<double>::infinity();
      std::string where;
      for (const auto& mg : res.margins)
        if (mg.max_eigenvalue > worst) { worst = mg.max_eigenvalue; where = mg.name; }
      char buf[256];
      if (ph1.bound > 0.0) {
        std::snprintf(buf, sizeof buf, "infeasible: phase I certifies lambda_max >= %.3e (scaled) at every x; best point has "
                      "lambda_max %.3e in block '%s'", ph1.bound, worst, where.c_str());
      } else {
        std::snprintf(buf, sizeof buf, "infeasible: no strictly feasible point (phase I optimum is 0 to within %.1e); best "
                      "point has lambda_max %.3e in block '%s'", ph1.objective - ph1.bound, worst, where.c_str());
      }
      return finish(SolutionStatus::kInfeasible, buf);
    }
    x = ph1.x.head(mr);
  }

  // ---- Phase II.
  LogDetBarrier bar(ps, bopt);
  IpoptCentering cen(bar, options_.verbosity);
  PathContext ctx{bar, cen, options_, start, res, 2, &steps};
  const Eigen::VectorXd x_start = x;
  const double sigma = sc.sigma;
  auto gap_target = [&](double obj_scaled) {
    const double obj = obj_scaled / sigma + user.c0;
    return options_.abs_gap_tol + options_.rel_gap_tol * std::abs(obj);
  };
  const double theta = bar.theta();
  bool gave_up_certificate = false;
  Path ph2;
  if (ps.c.lpNorm<Eigen::Infinity>() == 0.0) {
    // Pure feasibility: any strictly feasible point is optimal; centre once for a robust point.
    ph2.kind = Path::kCentre;
    ph2.x = x;
    ph2.objective = 0.0;
    ph2.bound = 0.0;
    ph2.certified = true;
  } else {
    const double t0 = initial_t(bar, ps.c, x);
    ph2 = follow(
        ctx, ps.c, x, t0, [&](const Eigen::VectorXd& xv) { return ps.c.dot(xv) < -options_.unbounded_threshold; },
        [&](const Path& p, bool certified, double t) {
          if (certified) return (p.objective - p.bound) / sigma <= gap_target(p.objective);
          // Without a certificate the central-path estimate theta/t is all we have.
          if (theta / t / sigma <= 1e-2 * gap_target(p.objective)) {
            gave_up_certificate = true;
            return true;
          }
          return false;
        });
  }
  res.x = to_user(ph2.x);
  res.objective = user.c.dot(res.x) + user.c0;
  if (ph2.certified) {
    res.dual_bound = ph2.bound / sigma + user.c0;
    res.suboptimality = std::max(0.0, res.objective - res.dual_bound);
  }
  if (ph2.kind == Path::kStopped) {
    const Eigen::VectorXd d = ph2.x - x_start;
    const double ray = bar.ray_max_eigenvalue(d);
    if (ps.c.dot(d) < 0.0 && ray <= 1e-8) {
      return finish(SolutionStatus::kUnbounded, "unbounded: the objective decreases along a verified recession direction "
                                                "(relative lambda_max of sum d_i F_i = " + std::to_string(ray) + ")");
    }
    return finish(SolutionStatus::kNumericalError, "objective diverges but no recession direction could be verified");
  }
  res.margins = compute_margins(user, res.x);
  if (ph2.kind == Path::kIterationLimit || ph2.kind == Path::kTimeLimit) {
    return finish(SolutionStatus::kIterationLimit, std::string(ph2.kind == Path::kTimeLimit ? "time" : "iteration") +
                                                      " limit in phase II");
  }
  if (ph2.kind == Path::kFailed) return finish(SolutionStatus::kNumericalError, "phase II: " + ph2.detail);

  // Independent verification: every block strictly negative definite in the user's data.
  bool near_zero = false;
  for (const auto& mg : res.margins) {
    if (!(mg.max_eigenvalue < 0.0)) {
      return finish(SolutionStatus::kNumericalError, "independent check failed: block '" + mg.name +
                                                         "' has lambda_max " + std::to_string(mg.max_eigenvalue) + " >= 0");
    }
    near_zero = near_zero || -mg.max_eigenvalue <= mg.rounding;
  }
  const bool gap_ok = ph2.certified && res.suboptimality <= gap_target(ph2.objective) * 1.0000001;
  if (!gap_ok || near_zero || gave_up_certificate) {
    std::string why = near_zero ? "a margin is within rounding of 0" : "the suboptimality bound is above tolerance";
    if (gave_up_certificate || !ph2.certified) why = "no dual certificate reached the tolerance";
    return finish(SolutionStatus::kSolvedInaccurate, "solved inaccurately: " + why);
  }
  return finish(SolutionStatus::kSolved, "solved");
}

}  // namespace filtersynth::synthesis
