#include "filtersynth/theorem1/conditioning.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace filtersynth::synthesis {
namespace {

// Relative growth of the objective that still counts as "unchanged" (rounding of the solves).
constexpr double kObjectiveRounding = 1e-12;
// The objective slack grows by this factor while stage (a) finds no interior, up to kMaxSlack.
constexpr double kSlackGrowth = 10.0;
constexpr double kMaxSlack = 1e-2;

// A fresh copy of LMI (29) with the design's objective held below `bound` (solver units).
DesignProgram objective_capped_program(const AugmentedSystem& sys, const DesignOptions& options,
                                       double bound) {
  DesignProgram dp = build_design_program(sys, options);
  Program& pr = dp.theorem->program;
  pr.add("conditioning.objective", pr.objective() < Expr(Matrix::Constant(1, 1, bound)));
  return dp;
}

// T^2 as a diagonal matrix: the congruence that takes P1u - s I to the solver's units.
Matrix squared_units(const DesignOptions& options) {
  return Matrix(options.units.state.array().square().matrix().asDiagonal());
}

std::string format_condition(double c) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::isfinite(c) ? "%.3e" : "inf (indefinite in double)", c);
  return buf;
}

// Stage (a): the smallest t with P1u <= t I; NaN when no strictly feasible point was found. t is
// written as scale * t~ with scale = lambda_max of the design's P1u, so that the solver sees t~
// near 1 (P1u's eigenvalues reach 1e15 on the INS, beyond any solver's variable ball).
double smallest_upper_bound(const AugmentedSystem& sys, const DesignOptions& options,
                            const SdpSolver& solver, double bound, double scale, std::string* why) {
  DesignProgram a = objective_capped_program(sys, options, bound);
  Program& pr = a.theorem->program;
  const Variable t = pr.scalar("conditioning.t");
  pr.add("conditioning.P1<=tI",
         a.kappa * Expr(a.theorem->P1) - Matrix(scale * squared_units(a.options)) * t < 0);
  pr.minimize(Expr(t));
  const ProgramResult r = solve(pr, solver);
  if (!r.is_success() && !r.is_feasible_point()) {
    *why = to_string(r.sdp.status) + ": " + r.sdp.message;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return scale * r.point_value(t)(0, 0);
}

// Eigenvalues of the symmetric part, ascending.
Eigen::VectorXd symmetric_eigenvalues(const Matrix& m) {
  if (m.size() == 0) return Eigen::VectorXd();  // an unsolved design has no P1
  return Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly)
      .eigenvalues();
}

double condition_of(const Eigen::VectorXd& ascending) {
  if (ascending.size() == 0) return 1.0;
  if (!(ascending[0] > 0.0)) return std::numeric_limits<double>::infinity();
  return ascending[ascending.size() - 1] / ascending[0];
}

}  // namespace

double condition_number(const Matrix& symmetric) {
  return condition_of(symmetric_eigenvalues(symmetric));
}

Design condition_p1(const AugmentedSystem& sys, const DesignOptions& options,
                    const SdpSolver& solver, const Design& d) {
  Design out = d;
  const Eigen::VectorXd eig = symmetric_eigenvalues(d.P1);
  const double before = condition_of(eig);
  auto keep = [&](const std::string& why) {
    out.message += (out.message.empty() ? "" : "; ") + ("P1 not reconditioned: " + why);
    return out;
  };
  if (!d.is_usable()) return keep("the design is not usable");
  DesignOptions o = options;
  o.condition_p1 = false;
  o.validate();
  const double f = d.objective / d.supply_scale;  // the program's objective, solver units
  const double scale = eig.size() > 0 ? eig[eig.size() - 1] : 0.0;  // lambda_max(P1u)
  if (!(scale > 0.0)) return keep("P1 has no positive eigenvalue");
  // The slack, then kSlackGrowth times it, up to kMaxSlack: the first whose capped set has an
  // interior (it is thinner than rounding when the slack is too small for the problem's scales).
  std::string why;
  double slack = o.condition_slack, bound = 0.0, t_star = 0.0;
  for (;; slack *= kSlackGrowth) {
    bound = f + slack * std::abs(f);
    t_star = smallest_upper_bound(sys, o, solver, bound, scale, &why);
    if ((t_star > 0.0 && std::isfinite(t_star)) || slack * kSlackGrowth > kMaxSlack) break;
  }
  if (!(t_star > 0.0) || !std::isfinite(t_star))
    return keep("stage (a), min lambda_max(P1), found no strictly feasible point (" + why + ")");
  DesignProgram b = objective_capped_program(sys, o, bound);
  Program& pr = b.theorem->program;
  const Variable nu = pr.scalar("conditioning.nu");
  // nu = h t* nu~: nu~ = 1 / cond(P1u) at best, a number the solver can represent near 1 or below.
  const Matrix cap = kConditioningHeadroom * t_star * squared_units(b.options);
  const Expr P1s = b.kappa * Expr(b.theorem->P1);
  pr.add("conditioning.P1>=nuI", P1s - cap * nu > 0);
  pr.add("conditioning.P1<=htI", P1s - Expr(cap) < 0);
  pr.maximize(Expr(nu));
  const ProgramResult r = solve(pr, solver);
  if (!r.is_success() && !r.is_feasible_point())
    return keep("stage (b), max lambda_min(P1), found no strictly feasible point (" +
                to_string(r.sdp.status) + ": " + r.sdp.message + ")");
  Design c = design_from_result(sys, b, r);
  const double after = condition_number(c.P1);
  if (!c.is_usable()) return keep("the reconditioned point's certificates did not pass");
  if (!(after < before)) return keep("cond(P1) " + format_condition(after) + " is no better");
  c.status = d.status;
  c.message = d.message;
  c.iterations += d.iterations;
  c.seconds += d.seconds;
  c.interior_point = d.interior_point;  // the warm start stays in the unconditioned layout
  c.feasible = true;
  const bool grew = c.objective > d.objective + kObjectiveRounding * std::abs(d.objective);
  if (grew && c.status == SolutionStatus::kSolved) c.status = SolutionStatus::kSolvedInaccurate;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "P1 reconditioned: cond %s -> %s, objective %.9e -> %.9e (slack %.0e)",
                format_condition(before).c_str(), format_condition(after).c_str(), d.objective,
                c.objective, slack);
  c.message += (c.message.empty() ? "" : "; ") + std::string(buf);
  return c;
}

}  // namespace filtersynth::synthesis
