// Uses the installed libraries the way an outside project would, and checks closed forms:
// the H-infinity norm of a second-order system by the bounded-real lemma, 1 / (2 zeta sqrt(1 -
// zeta^2)); the filter discretisation of s' = -a s + b u, Phi = exp(-a dt); normal gravity at the
// equator, 9.7803253359 m/s^2 (WGS-84).
#include "filtersynth/filters/adft_filter.hpp"
#include "filtersynth/models/earth.hpp"
#include "filtersynth/synthesis/ipopt_logdet_solver.hpp"

#include <cmath>
#include <cstdio>

int main() {
  using namespace filtersynth::synthesis;
  const double zeta = 0.2, wn = 1.0;
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  B << 0, wn * wn;
  C << 1, 0;
  Program prog;
  auto P = prog.symmetric("P", 2);
  auto gamma = prog.scalar("gamma");
  BlockMatrix M(3);
  M.set(0, 0, sym(P * A));
  M.set(0, 1, P * B);
  M.set(0, 2, Expr(Matrix(C.transpose())));
  M.set(1, 1, -1.0 * (Expr(gamma) * Matrix(Matrix::Identity(1, 1))));
  M.set(2, 2, -1.0 * (Expr(gamma) * Matrix(Matrix::Identity(1, 1))));
  prog.add("P>0", Expr(P) > 0);
  prog.add("bounded-real", M < 0);
  prog.minimize(gamma);
  const ProgramResult r = solve(prog, IpoptLogDetSolver());
  const double exact = 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta));
  int failures = 0;
  if (!r.is_success() || std::abs(r.objective - exact) > 1e-6 * exact) {
    std::printf("H-infinity norm: %s %.10f, closed form %.10f\n", to_string(r.sdp.status).c_str(), r.objective, exact);
    ++failures;
  }
  filtersynth::filters::AdftContinuous c;
  c.M = Matrix::Constant(1, 1, -2.0);
  c.Gc = Matrix::Constant(1, 1, 1.0);
  const auto d = filtersynth::filters::discretise(c, 0.1);
  if (std::abs(d.Phi(0, 0) - std::exp(-0.2)) > 1e-15) ++failures, std::printf("Phi %.17g\n", d.Phi(0, 0));
  if (std::abs(filtersynth::models::normal_gravity(0.0) - 9.7803253359) > 1e-8) ++failures, std::printf("gravity\n");
  std::printf("consumer: %s\n", failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
