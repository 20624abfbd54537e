#include "filtersynth/synthesis/design.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

Matrix eye(Eigen::Index n) { return Matrix::Identity(n, n); }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("design options: " + what);
}

// Matrix of -Q's factor and the dissipativity FDI's R - gamma I for a supply rate.
Matrix r_minus_gamma(const SupplyRate& s, double gamma) {
  return s.R0 + gamma * s.Rg - gamma * eye(s.R0.rows());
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

SupplyRate make_supply_rate(const std::string& setting, double theta, int nz, int nd, const Matrix& S0_in) {
  SupplyRate s;
  s.setting = setting;
  if (setting == "hinf") theta = 1.0;
  else if (setting == "passive") theta = 0.0;
  else if (setting != "dissipative")
    throw std::invalid_argument("supply rate: setting must be hinf, passive or dissipative (or a custom Q, S, R), found '" +
                                setting + "'");
  if (!(theta >= 0.0 && theta <= 1.0))
    throw std::invalid_argument("supply rate: theta must be in [0, 1], found " + std::to_string(theta));
  Matrix S0 = S0_in;
  if (S0.size() == 0) S0 = Matrix::Identity(nz, nd);
  if (S0.rows() != nz || S0.cols() != nd)
    throw std::invalid_argument("supply rate: S0 must be " + std::to_string(nz) + "x" + std::to_string(nd) + " (dim z_d x dim dbar), found " +
                                std::to_string(S0.rows()) + "x" + std::to_string(S0.cols()));
  s.theta = theta;
  s.Q = -theta * eye(nz);
  s.S = (1.0 - theta) * S0;
  s.R0 = Matrix::Zero(nd, nd);
  s.Rg = 2.0 * eye(nd);
  return s;
}

Objective parse_objective(const std::string& s) {
  if (s == "gamma") return Objective::kGamma;
  if (s == "cost") return Objective::kCost;
  if (s == "weighted") return Objective::kWeighted;
  throw std::invalid_argument("objective must be gamma, cost or weighted, found '" + s + "'");
}

std::string to_string(Objective o) {
  switch (o) {
    case Objective::kGamma: return "gamma";
    case Objective::kCost: return "cost";
    case Objective::kWeighted: return "weighted";
  }
  return "?";
}

void DesignOptions::validate() const {
  require(std::isfinite(alpha) && alpha > 0, "alpha must be finite and > 0, found " + std::to_string(alpha));
  require(std::isfinite(lambda1) && lambda1 > 0, "lambda1 must be finite and > 0, found " + std::to_string(lambda1));
  require(std::isfinite(lambda2) && lambda2 > 0, "lambda2 must be finite and > 0, found " + std::to_string(lambda2));
  require(std::isfinite(decay_rate) && decay_rate >= 0, "decay_rate must be finite and >= 0, found " + std::to_string(decay_rate));
  require(std::isfinite(weight_gamma) && weight_gamma >= 0 && std::isfinite(weight_cost) && weight_cost >= 0,
          "weights must be finite and >= 0");
  require(settle_fraction > 0 && settle_fraction < 1, "settle_fraction must be in (0, 1)");
  require(settle_horizon > 0 && std::isfinite(settle_horizon), "settle_horizon must be finite and > 0");
}

Theorem1Matrices theorem1_matrices(const AugmentedSystem& s, const SupplyRate& supply, double decay_rate) {
  Theorem1Matrices m;
  m.Abar = s.Abar + decay_rate * eye(s.Abar.rows());
  m.Cbar = s.Cbar, m.Gbar = s.Gbar, m.H = s.H, m.Bbar1 = s.Bbar1, m.Dbar1 = s.Dbar1;
  m.U1 = s.U1, m.U2 = s.U2, m.Cd = s.Cd, m.C2 = s.C2;
  m.Q = supply.Q, m.S = supply.S, m.R0 = supply.R0, m.Rg = supply.Rg;
  return m;
}

std::pair<double, double> scaled_max_eigenvalue(const Matrix& M) {
  Vector d = M.diagonal().cwiseAbs().cwiseSqrt();
  for (Eigen::Index i = 0; i < d.size(); ++i)
    if (!(d[i] > 0)) d[i] = 1.0;
  const Matrix Ms = d.cwiseInverse().asDiagonal() * (0.5 * (M + M.transpose())) * d.cwiseInverse().asDiagonal();
  const Vector ev = Eigen::SelfAdjointEigenSolver<Matrix>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
  const double mx = ev.maxCoeff(), mn = ev.minCoeff();
  return {mx, std::abs(mn) / std::max(std::abs(mx), std::numeric_limits<double>::min())};
}

Matrix evaluate_lmi29(const Theorem1Matrices& m, const Matrix& P1, const Matrix& P2, const Matrix& R1, double gamma,
                      double alpha, double lambda1, double lambda2) {
  const Eigen::Index n = m.Abar.rows(), ng = m.Gbar.cols(), nh = m.H.cols(), nd = m.Bbar1.cols();
  const Matrix Qm = qminus_factor(m.Q);
  const Eigen::Index nq = Qm.rows(), n2 = m.C2.rows();
  const Matrix PA = P2 * m.Abar - R1 * m.Cbar, PB = P2 * m.Bbar1 - R1 * m.Dbar1;
  const Eigen::Index o1 = n, o2 = 2 * n, o3 = o2 + ng, o4 = o3 + nh, o5 = o4 + nd, o6 = o5 + nq, N = o6 + n2;
  Matrix M = Matrix::Zero(N, N);
  M.block(0, 0, n, n) = PA + PA.transpose() + lambda1 * m.U1.transpose() * m.U1 + lambda2 * m.U2.transpose() * m.U2;
  M.block(0, o1, n, n) = P1 - P2 + alpha * PA.transpose();
  M.block(0, o2, n, ng) = P2 * m.Gbar;
  M.block(0, o3, n, nh) = -R1 * m.H;
  M.block(0, o4, n, nd) = PB - m.Cd.transpose() * m.S;
  M.block(o1, o1, n, n) = -alpha * (P2 + P2.transpose());
  M.block(o1, o2, n, ng) = alpha * P2 * m.Gbar;
  M.block(o1, o3, n, nh) = -alpha * R1 * m.H;
  M.block(o1, o4, n, nd) = alpha * PB;
  M.block(o2, o2, ng, ng) = -lambda1 * eye(ng);
  M.block(o3, o3, nh, nh) = -lambda2 * eye(nh);
  M.block(o4, o4, nd, nd) = gamma * eye(nd) - (m.R0 + gamma * m.Rg);
  if (nq) M.block(0, o5, n, nq) = m.Cd.transpose() * Qm.transpose(), M.block(o5, o5, nq, nq) = -eye(nq);
  if (n2) M.block(0, o6, n, n2) = m.C2.transpose(), M.block(o6, o6, n2, n2) = -eye(n2);
  return M.selfadjointView<Eigen::Upper>();
}

double settling_time(const Matrix& A, const Vector& x0, const std::vector<int>& idx, double fraction, double horizon) {
  const int steps = 6000;
  const double dt = horizon / steps;
  const Matrix Phi = (A * dt).exp();
  auto part = [&](const Vector& x) {
    double s = 0.0;
    for (int i : idx) s += x[i] * x[i];
    return std::sqrt(s);
  };
  const double limit = fraction * part(x0);
  double last_out = 0.0;  // last time the part was above the limit
  Vector x = x0;
  for (int k = 1; k <= steps; ++k) {
    x = Phi * x;
    if (part(x) > limit) last_out = k * dt;
  }
  return last_out >= horizon ? -1.0 : last_out;
}

Certificates certify(const AugmentedSystem& sys, const DesignOptions& opt, const SupplyRate& supply, const Matrix& Lbar,
                     const Matrix& P1, const Matrix& P2, const Matrix& R1, double gamma, double lambda1, double lambda2) {
  Certificates c;
  // Work in the scaled units: the same transfer functions, better conditioned arithmetic.
  const Units units = opt.units.state.size() ? opt.units : Units::identity(int(sys.Abar.rows()), int(sys.Cbar.rows()));
  const AugmentedSystem s = to_scaled(sys, units);
  const Vector sy = units.output.cwiseInverse();
  const Matrix Ls = units.state.cwiseInverse().asDiagonal() * Lbar * sy.cwiseInverse().asDiagonal();
  const Matrix Acl = s.Abar - Ls * s.Cbar, Bcl = s.Bbar1 - Ls * s.Dbar1;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Matrix>(Acl, false).eigenvalues();
  c.poles_real = ev.real(), c.poles_imag = ev.imag();
  c.slowest_pole = c.poles_real.maxCoeff();
  c.stable = c.slowest_pole < 0;
  c.gain_norm = Eigen::JacobiSVD<Matrix>(Lbar).singularValues()(0);
  const Matrix Dz = Matrix::Zero(s.Cd.rows(), Bcl.cols());
  if (c.stable) {
    c.hinf = hinf_norm(Acl, Bcl, s.Cd, Dz, 1e-9);
    c.hinf_squared = c.hinf.value * c.hinf.value;
    c.hinf_within_gamma = c.hinf_squared <= gamma * (1.0 + 1e-6);
    c.dissipativity = check_dissipativity(Acl, Bcl, s.Cd, supply.Q, supply.S, r_minus_gamma(supply, gamma),
                                          {c.hinf.peak_frequency});
    if (s.X0) {
      c.j2 = guaranteed_cost(Acl, s.C2, *s.X0);
      c.cost_bound = sys.X0->dot(P1 * *sys.X0);
      c.j2_within_bound = c.j2 <= c.cost_bound * (1.0 + 1e-6);
      if (!opt.settle_states.empty())
        c.settling_time = settling_time(Acl, *s.X0, opt.settle_states, opt.settle_fraction, opt.settle_horizon);
    } else {
      c.j2_within_bound = true;
    }
  } else {
    c.hinf.stable = false;
    c.hinf.value = c.hinf_squared = std::numeric_limits<double>::infinity();
  }
  const Theorem1Matrices m = theorem1_matrices(sys, supply, opt.decay_rate);
  const auto [mx, cond] = scaled_max_eigenvalue(evaluate_lmi29(m, P1, P2, R1, gamma, opt.alpha, lambda1, lambda2));
  c.lmi_max_eigenvalue = mx, c.lmi_condition = cond;
  c.passed = c.stable && c.dissipativity.passed && c.j2_within_bound && mx < 0 &&
             (supply.setting != "hinf" || c.hinf_within_gamma);
  return c;
}

DesignProgram build_design_program(const AugmentedSystem& sys, const DesignOptions& opt_in) {
  DesignProgram dp;
  DesignOptions& opt = dp.options;
  opt = opt_in;
  opt.validate();
  const int N = int(sys.Abar.rows()), p = int(sys.Cbar.rows()), nz = int(sys.Cd.rows()), nd = int(sys.Bbar1.cols());
  if (opt.supply.Q.size() == 0 && nz > 0 && opt.supply.S.size() == 0) opt.supply = make_supply_rate("hinf", 1.0, nz, nd);
  if (opt.units.state.size() == 0) opt.units = Units::identity(N, p);
  if ((opt.objective != Objective::kGamma) && !sys.X0)
    throw std::invalid_argument("design: objective '" + to_string(opt.objective) + "' needs X0 in the plant");
  AugmentedSystem s = to_scaled(sys, opt.units);
  const double kappa = opt.supply_scale > 0 ? opt.supply_scale : automatic_supply_scale(s, opt.decay_rate);
  dp.kappa = kappa;
  const double rk = 1.0 / std::sqrt(kappa);
  SupplyRate sk = opt.supply;
  sk.S *= rk, sk.R0 /= kappa;
  s.Cd *= rk, s.C2 *= rk;
  const Theorem1Matrices m = theorem1_matrices(s, sk, opt.decay_rate);
  Theorem1Options topt = opt.theorem;
  topt.gain_mu /= kappa;
  dp.theorem = build_theorem1(m, opt.alpha, opt.lambda1 / kappa, opt.lambda2 / kappa, topt);
  auto& t1 = dp.theorem;
  const Expr g = t1->gamma;
  Expr cost;
  if (s.X0) {
    const Vector& x0 = *s.X0;
    cost = Matrix(x0.transpose()) * (t1->P1 * Matrix(x0));
  }
  switch (opt.objective) {
    case Objective::kGamma: t1->program.minimize(g); break;
    case Objective::kCost: t1->program.minimize(cost); break;
    case Objective::kWeighted: t1->program.minimize(opt.weight_gamma * g + opt.weight_cost * cost); break;
  }
  return dp;
}

Design synthesize(const AugmentedSystem& sys, const DesignOptions& opt_in, const SdpSolver& solver, const Vector& warm_start) {
  DesignProgram dp = build_design_program(sys, opt_in);
  const DesignOptions& opt = dp.options;
  const double kappa = dp.kappa;
  const auto& t1 = dp.theorem;
  const ProgramResult r = solve(t1->program, solver, warm_start);
  Design d;
  d.interior_point = r.sdp.interior;
  d.status = r.sdp.status, d.message = r.sdp.message, d.iterations = r.sdp.iterations, d.seconds = r.sdp.seconds;
  d.supply = opt.supply;
  d.feasible = r.is_feasible_point();
  if (!r.is_success() && !d.feasible) {
    for (const auto& mg : r.sdp.margins) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "; margin of '%s' %.3e (rounding %.1e; Jacobi-scaled %.3e, rounding %.1e)", mg.name.c_str(), mg.max_eigenvalue, mg.rounding, mg.scaled_max_eigenvalue, mg.scaled_rounding);
      d.message += buf;
    }
    return d;
  }
  auto value = [&](const Variable& v) { return r.point_value(v); };
  const Vector T = opt.units.state, Tinv = T.cwiseInverse(), sy = opt.units.output.cwiseInverse();
  const Matrix P1s = kappa * value(t1->P1), P2s = kappa * value(t1->P2), R1s = kappa * value(t1->R1);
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
  // The objective from the recovered variables (user units), not from the solver's report: a
  // feasible point returned by a stopped solve carries no reliable objective value.
  const double cost = sys.X0 ? sys.X0->dot(d.P1 * *sys.X0) : 0.0;
  switch (opt.objective) {
    case Objective::kGamma: d.objective = d.gamma; break;
    case Objective::kCost: d.objective = cost; break;
    case Objective::kWeighted: d.objective = opt.weight_gamma * d.gamma + opt.weight_cost * cost; break;
  }
  DesignOptions copt = opt;
  d.certificates = certify(sys, copt, opt.supply, d.Lbar, d.P1, d.P2, d.R1, d.gamma, d.lambda1, d.lambda2);
  // The LMI was verified, so every certificate must hold; if one does not, the numbers cannot be
  // trusted and the design is not reported solved.
  if (!d.certificates.passed && d.is_success()) {
    d.status = SolutionStatus::kNumericalError;
    d.message += (d.message.empty() ? "" : "; ") + std::string("a certificate did not pass (see certificates)");
  }
  return d;
}

}  // namespace filtersynth::synthesis
