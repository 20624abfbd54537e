#include "filtersynth/theorem1/design.hpp"

#include "filtersynth/theorem1/conditioning.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

// The regions (RD) and the H2 channel (H1)-(H3) of docs/regions_h2.md, in solver units (s), on
// the unshifted Abar; unobservable modes a region excludes are substituted by its interior point.
// Returns what the unexcited-state face hint needs of them (add_unexcited_face_hint).
struct AddedLmis {
  std::vector<Matrix> inputs;      // the H2 channel's noise input Bn Wn^1/2
  std::vector<Variable> lyapunov;  // every region's X, and the H2 channel's own Xh
};
// An H2 channel with neither a bound nor a weight in the objective restricts nothing the user
// asked for: its LMIs would only add the dilation's conservatism (H1 needs alpha |pole| small
// enough, docs/regions_h2.md) and a zero-cost recession direction (Z -> Z + tI). Such a channel
// is reported, not imposed: the certificate still gives its exact norm (Lyapunov equation).
bool h2_constrains(const DesignOptions& opt) {
  if (!opt.h2.enabled()) return false;
  return opt.h2.bound > 0 || opt.objective == Objective::kH2 ||
         (opt.objective == Objective::kWeighted && opt.weight_h2 != 0);
}

AddedLmis add_regions_and_h2(DesignProgram& dp, const AugmentedSystem& sys,
                             const AugmentedSystem& s, double kappa) {
  AddedLmis added;
  const DesignOptions& opt = dp.options;
  ObservabilityReport& obs = dp.observability;
  for (size_t k = 0; k < opt.regions.size(); ++k) {
    const LmiRegion& r = opt.regions[k];
    std::vector<std::complex<double>> out;
    for (auto l : obs.unobservable_eigenvalues)
      if (region_value(r, l) >= 0) out.push_back(l);
    Matrix abar = s.Abar;
    if (!out.empty() && opt.observable_part_only) {
      abar = substitute_modes(s.Abar, obs.unobservable_basis, r.interior);
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "region %zu (%s) applied to the observable part only: %zu unobservable "
                    "eigenvalue(s), e.g. %.3e%+.3ej 1/s, lie outside it and no gain can move them",
                    k + 1, r.describe().c_str(), out.size(), out[0].real(), out[0].imag());
      obs.notes.push_back(buf);
    }
    const double e = r.epsilon > 0            ? r.epsilon
                     : opt.region_epsilon > 0 ? opt.region_epsilon
                                              : opt.alpha;
    for (const Variable& X : add_region_lmis(*dp.theorem, {abar}, s.Cbar, {r}, e, int(k)))
      added.lyapunov.push_back(X);
  }
  if (h2_constrains(opt)) {
    const H2Channel h = scale_h2(resolve_h2(opt.h2, sys), opt.units, kappa);
    dp.h2 = add_h2_lmis(*dp.theorem, s.Abar, s.Cbar, h, h.epsilon > 0 ? h.epsilon : opt.alpha);
    const Eigen::Index n = s.Abar.rows(), p = s.Cbar.rows();
    added.inputs.push_back(h2_noise_matrix(h, Matrix::Zero(n, p)).leftCols(h.noise_input.cols()));
    if (dp.h2->own_Xh) added.lyapunov.push_back(*dp.h2->own_Xh);
  } else if (opt.h2.enabled()) {
    obs.notes.push_back(
        "H2 channel reported, not imposed: it has no bound and no weight in the objective "
        "(its exact norm is in the certificates)");
  }
  return added;
}

}  // namespace

double automatic_supply_scale(const AugmentedSystem& s, double decay_rate) {
  // The Lyapunov matrices scale like 1 / (the slowest rate the closed loop can reach); the plant's
  // slowest non-zero open-loop rate (or its smallest non-zero entry scale) bounds that from above.
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Matrix>(s.Abar, false).eigenvalues();
  double slow = std::numeric_limits<double>::infinity();
  for (auto e : ev)
    if (std::abs(e) > 0) slow = std::min(slow, std::abs(e));
  if (decay_rate > 0) slow = std::min(slow, decay_rate);
  if (!std::isfinite(slow)) return 1.0;
  // Powers of 10 keep the data exactly representable in spirit (and the log readable).
  return std::max(1.0, std::pow(10.0, std::round(std::log10(1.0 / (slow * slow)))));
}

DesignProgram build_design_program(const AugmentedSystem& sys, const DesignOptions& opt_in) {
  DesignProgram dp;
  DesignOptions& opt = dp.options;
  opt = opt_in;
  opt.validate();
  const int N = int(sys.Abar.rows()), p = int(sys.Cbar.rows()), nz = int(sys.Cd.rows()),
            nd = int(sys.Bbar1.cols());
  if (opt.supply.Q.size() == 0 && nz > 0 && opt.supply.S.size() == 0)
    opt.supply = make_supply_rate("hinf", 1.0, nz, nd);
  if (opt.units.state.size() == 0) opt.units = Units::identity(N, p);
  // Balanced once: the stored options hold the final units, so that every program rebuilt from
  // them (conditioning, warm starts) has exactly these.
  if (opt.balance_units) opt.units = balanced_units(sys, opt.units), opt.balance_units = false;
  if ((opt.objective == Objective::kCost ||
       (opt.objective == Objective::kWeighted && opt.weight_cost > 0)) &&
      !sys.X0)
    throw std::invalid_argument("design: objective '" + to_string(opt.objective) +
                                "' needs X0 in the plant");
  AugmentedSystem s = to_scaled(sys, opt.units);
  const double kappa =
      opt.supply_scale > 0 ? opt.supply_scale : automatic_supply_scale(s, opt.decay_rate);
  dp.kappa = kappa;
  const double rk = 1.0 / std::sqrt(kappa);
  SupplyRate sk = opt.supply;
  sk.S *= rk, sk.R0 /= kappa;
  s.Cd *= rk, s.C2 *= rk;
  dp.observability = observability_report(s.Abar, s.Cbar, opt.state_labels, opt.observability);
  std::string note;
  Theorem1Matrices m = theorem1_matrices(s, sk, 0.0);
  m.Abar += decay_shift(dp.observability, N, opt.decay_rate, opt.observable_part_only, &note);
  if (!note.empty()) dp.observability.notes.push_back(note);
  Theorem1Options topt = opt.theorem;
  topt.gain_mu /= kappa;
  dp.theorem = build_theorem1(m, opt.alpha, opt.lambda1 / kappa, opt.lambda2 / kappa, topt);
  auto& t1 = dp.theorem;
  const AddedLmis added = add_regions_and_h2(dp, sys, s, kappa);
  // build_theorem1's hint fails on the added LMIs: it moves neither their Lyapunov matrices nor
  // leaves out the states their inputs drive.
  if (!added.lyapunov.empty() || !added.inputs.empty())
    add_unexcited_face_hint(*t1, m, added.inputs, added.lyapunov);
  const Expr g = t1->gamma;
  Expr cost;
  if (s.X0) {
    const Vector& x0 = *s.X0;
    cost = Matrix(x0.transpose()) * (t1->P1 * Matrix(x0));
  }
  switch (opt.objective) {
    case Objective::kGamma:
      t1->program.minimize(g);
      break;
    case Objective::kCost:
      t1->program.minimize(cost);
      break;
    case Objective::kWeighted: {
      Expr f = opt.weight_gamma * g;
      if (sys.X0) f += opt.weight_cost * cost;
      if (dp.h2) f += opt.weight_h2 * dp.h2->trace_Z;
      t1->program.minimize(f);
      break;
    }
    case Objective::kH2:
      if (!dp.h2)
        throw std::invalid_argument("design: objective 'h2' needs an H2 channel (h2.output)");
      t1->program.minimize(dp.h2->trace_Z);
      break;
  }
  return dp;
}

Design synthesize(const AugmentedSystem& sys, const DesignOptions& opt_in, const SdpSolver& solver,
                  const Vector& warm_start) {
  DesignProgram dp = build_design_program(sys, opt_in);
  Design d = design_from_result(sys, dp, solve(dp.theorem->program, solver, warm_start));
  if (dp.options.condition_p1) d = condition_p1(sys, dp.options, solver, d);
  return d;
}

Design design_from_result(const AugmentedSystem& sys, const DesignProgram& dp,
                          const ProgramResult& r) {
  const DesignOptions& opt = dp.options;
  const double kappa = dp.kappa;
  const auto& t1 = dp.theorem;
  Design d;
  d.interior_point = r.sdp.warm_start_point();
  d.status = r.sdp.status, d.message = r.sdp.message, d.iterations = r.sdp.iterations,
  d.seconds = r.sdp.seconds, d.presolve = r.sdp.presolve;
  d.supply = opt.supply;
  d.units = opt.units;
  d.observability = dp.observability;
  d.feasible = r.is_feasible_point();
  if (!r.is_success() && !d.feasible) {
    for (const auto& mg : r.sdp.margins) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "; margin of '%s' %.3e (rounding %.1e; Jacobi-scaled %.3e, rounding %.1e)",
                    mg.name.c_str(), mg.max_eigenvalue, mg.rounding, mg.scaled_max_eigenvalue,
                    mg.scaled_rounding);
      d.message += buf;
    }
    return d;
  }
  auto value = [&](const Variable& v) { return r.point_value(v); };
  const Vector T = opt.units.state, Tinv = T.cwiseInverse(), sy = opt.units.output.cwiseInverse();
  const Matrix P1s = kappa * value(t1->P1), P2s = kappa * value(t1->P2),
               R1s = kappa * value(t1->R1);
  d.gamma = kappa * value(t1->gamma)(0, 0);
  d.lambda1 = t1->lambda1_var ? kappa * value(*t1->lambda1_var)(0, 0) : opt.lambda1;
  d.lambda2 = t1->lambda2_var ? kappa * value(*t1->lambda2_var)(0, 0) : opt.lambda2;
  d.supply_scale = kappa;
  const Matrix Ls = P2s.partialPivLu().solve(R1s);
  d.P1 = Tinv.asDiagonal() * P1s * Tinv.asDiagonal();
  d.P2 = Tinv.asDiagonal() * P2s * Tinv.asDiagonal();
  d.R1 = Tinv.asDiagonal() * R1s * sy.asDiagonal();
  d.Lbar = T.asDiagonal() * Ls * sy.asDiagonal();
  d.L = d.Lbar.topRows(sys.nx);
  d.K1 = d.Lbar.middleRows(sys.nx, sys.nw);
  d.K2 = d.Lbar.bottomRows(sys.nf);
  if (dp.h2) d.h2_bound = kappa * value(dp.h2->Z).trace();
  // The objective from the recovered variables (user units), not from the solver's report: a
  // feasible point returned by a stopped solve carries no reliable objective value.
  const double cost = sys.X0 ? sys.X0->dot(d.P1 * *sys.X0) : 0.0;
  switch (opt.objective) {
    case Objective::kGamma:
      d.objective = d.gamma;
      break;
    case Objective::kCost:
      d.objective = cost;
      break;
    case Objective::kWeighted:
      d.objective =
          opt.weight_gamma * d.gamma + opt.weight_cost * cost + opt.weight_h2 * d.h2_bound;
      break;
    case Objective::kH2:
      d.objective = d.h2_bound;
      break;
  }
  DesignOptions copt = opt;
  d.certificates = certify(sys, copt, opt.supply, d.Lbar, d.P1, d.P2, d.R1, d.gamma, d.lambda1,
                           d.lambda2, d.h2_bound);
  // The LMI was verified, so every certificate must hold; if one does not, the numbers cannot be
  // trusted and the design is not reported solved.
  if (!d.certificates.passed && d.is_success()) {
    d.status = SolutionStatus::kNumericalError;
    d.message += (d.message.empty() ? "" : "; ") +
                 std::string("a certificate did not pass (see certificates)");
  }
  return d;
}

}  // namespace filtersynth::synthesis
