#include "filtersynth/theorem1/certificates.hpp"

#include "filtersynth/analysis/slicot.hpp"
#include "filtersynth/lmi/jacobi.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

Matrix eye(Eigen::Index n) {
  return Matrix::Identity(n, n);
}

// Matrix of -Q's factor and the dissipativity FDI's R - gamma I for a supply rate.
Matrix r_minus_gamma(const SupplyRate& s, double gamma) {
  return s.R0 + gamma * s.Rg - gamma * eye(s.R0.rows());
}

}  // namespace

double settling_time(const Matrix& A, const Vector& x0, const std::vector<int>& idx,
                     double fraction, double horizon) {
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

Certificates certify(const AugmentedSystem& sys, const DesignOptions& opt, const SupplyRate& supply,
                     const Matrix& Lbar, const Matrix& P1, const Matrix& P2, const Matrix& R1,
                     double gamma, double lambda1, double lambda2, double h2_claimed) {
  Certificates c;
  // Work in the scaled units: the same transfer functions, better conditioned arithmetic.
  const Units units = opt.units.state.size()
                          ? opt.units
                          : Units::identity(int(sys.Abar.rows()), int(sys.Cbar.rows()));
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
    // The H-infinity norm and J2 on SLICOT (AB13DD, SB03MD); the project's own routines
    // cross-check both in tests/slicot_test.cpp and tests/design_test.cpp.
    c.hinf = slicot::hinf_norm(Acl, Bcl, s.Cd, Dz, 1e-9);
    c.hinf_squared = c.hinf.value * c.hinf.value;
    c.hinf_within_gamma = c.hinf_squared <= gamma * (1.0 + 1e-6);
    std::vector<double> extra;
    if (std::isfinite(c.hinf.peak_frequency)) extra.push_back(c.hinf.peak_frequency);
    c.dissipativity = check_dissipativity(Acl, Bcl, s.Cd, supply.Q, supply.S,
                                          r_minus_gamma(supply, gamma), extra);
    if (s.X0) {
      c.j2 = slicot::guaranteed_cost(Acl, s.C2, *s.X0);
      c.cost_bound = sys.X0->dot(P1 * *sys.X0);
      c.j2_within_bound = c.j2 <= c.cost_bound * (1.0 + 1e-6);
      if (!opt.settle_states.empty()) {
        // In the user's units: the norm over settle_states weighs those states as the user
        // wrote them, not as the solver's balanced units do.
        const Matrix Acl_user =
            units.state.asDiagonal() * Acl * units.state.cwiseInverse().asDiagonal();
        c.settling_time = settling_time(Acl_user, *sys.X0, opt.settle_states, opt.settle_fraction,
                                        opt.settle_horizon);
      }
    } else {
      c.j2_within_bound = true;
    }
  } else {
    c.hinf.stable = false;
    c.hinf.value = c.hinf_squared = std::numeric_limits<double>::infinity();
  }
  const ObservabilityReport obs = observability_report(s.Abar, s.Cbar, {}, opt.observability);
  c.regions = check_regions(ev, opt.regions,
                            opt.observable_part_only ? obs.unobservable_eigenvalues
                                                     : std::vector<std::complex<double>>{});
  if (opt.h2.enabled()) {
    const H2Channel h = scale_h2(resolve_h2(opt.h2, sys), units, 1.0);
    c.h2.enabled = true, c.h2.claimed = h2_claimed, c.h2.imposed = h.bound;
    c.h2.squared = closed_loop_h2_squared(s, Ls, h);
    c.h2.passed = std::isfinite(c.h2.squared) &&
                  c.h2.squared <= (h2_claimed > 0 ? h2_claimed : c.h2.squared) * (1.0 + 1e-6) &&
                  (h.bound <= 0 || c.h2.squared < h.bound * (1.0 + 1e-6));
  }
  // (29) in the user's units, with the decay shift of the design (T S T^-1 of the scaled one).
  Theorem1Matrices m = theorem1_matrices(sys, supply, 0.0);
  m.Abar += units.state.asDiagonal() *
            decay_shift(obs, int(s.Abar.rows()), opt.decay_rate, opt.observable_part_only) *
            units.state.cwiseInverse().asDiagonal();
  const JacobiScaledSpectrum lmi =
      jacobi_scaled_spectrum(evaluate_lmi29(m, P1, P2, R1, gamma, opt.alpha, lambda1, lambda2));
  c.lmi_max_eigenvalue = lmi.max_eigenvalue, c.lmi_condition = lmi.condition();
  c.passed = c.stable && c.dissipativity.passed && c.j2_within_bound && strictly_negative(lmi) &&
             (supply.setting != "hinf" || c.hinf_within_gamma) && c.regions.passed && c.h2.passed;
  return c;
}

}  // namespace filtersynth::synthesis
