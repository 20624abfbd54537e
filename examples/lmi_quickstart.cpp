// The H-infinity norm of a lightly damped second-order system by the bounded-real lemma, written
// the way a control paper writes it, and checked against the closed form 1/(2 zeta sqrt(1-zeta^2)).
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"

#include <cmath>
#include <cstdio>

int main() {
  using namespace filtersynth::synthesis;
  const double zeta = 0.1, wn = 2.0;
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  B << 0, wn * wn;
  C << 1, 0;

  Program prog;
  auto P = prog.symmetric("P", 2);
  auto gamma = prog.scalar("gamma");
  BlockMatrix M(3);  // upper triangle only; the rest is filled by symmetry
  M.set(0, 0, sym(P * A));
  M.set(0, 1, P * B);
  M.set(0, 2, Expr(Matrix(C.transpose())));
  M.set(1, 1, -1.0 * (Expr(gamma) * Matrix(Matrix::Identity(1, 1))));
  M.set(2, 2, -1.0 * (Expr(gamma) * Matrix(Matrix::Identity(1, 1))));
  prog.add("P>0", Expr(P) > 0);
  prog.add("bounded-real", M < 0);
  prog.minimize(gamma);

  const ProgramResult r = solve(prog, IpoptLogDetSolver());
  std::printf("status %s: %s\n", to_string(r.sdp.status).c_str(), r.sdp.message.c_str());
  if (!r.is_success()) return 1;
  const double exact = 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta));
  std::printf(
      "||G||_inf = %.10f (closed form %.10f), certified suboptimality %.1e, %d Newton iterations, "
      "%.3f s\n",
      r.objective, exact, r.sdp.suboptimality, r.sdp.iterations, r.sdp.seconds);
  for (const auto& m : r.sdp.margins)
    std::printf("  LMI %-13s lambda_max %.3e (binding block %d)\n", m.name.c_str(),
                m.max_eigenvalue, m.binding_block);
  return std::abs(r.objective - exact) <= 1e-6 * exact ? 0 : 1;
}
