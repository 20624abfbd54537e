#include "filtersynth/theorem1/lmi29.hpp"

#include "filtersynth/analysis/slicot.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

void expect(const char* name, const Matrix& M, Eigen::Index rows, Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols) {
    throw std::invalid_argument(std::string("Theorem 1: ") + name + " " + std::to_string(rows) +
                                "x" + std::to_string(cols) + " expected, " +
                                std::to_string(M.rows()) + "x" + std::to_string(M.cols()) +
                                " given");
  }
  if (!M.allFinite())
    throw std::invalid_argument(std::string("Theorem 1: ") + name + " contains NaN or Inf");
}

Matrix identity(Eigen::Index n) {
  return Matrix::Identity(n, n);
}

}  // namespace

void Theorem1Matrices::validate() const {
  const Eigen::Index n = Abar.rows(), p = Cbar.rows(), nd = Bbar1.cols(), nz = Cd.rows();
  if (n < 1) throw std::invalid_argument("Theorem 1: Abar must be non-empty");
  expect("Abar", Abar, n, n);
  expect("Cbar", Cbar, p, n);
  expect("Gbar", Gbar, n, Gbar.cols());
  expect("H", H, p, H.cols());
  expect("Bbar1", Bbar1, n, nd);
  expect("Dbar1", Dbar1, p, nd);
  expect("U1", U1, Gbar.cols(), n);
  expect("U2", U2, H.cols(), n);
  expect("Cd", Cd, nz, n);
  expect("C2", C2, C2.rows(), n);
  expect("Q", Q, nz, nz);
  expect("S", S, nz, nd);
  expect("R0", R0, nd, nd);
  expect("Rg", Rg, nd, nd);
  for (auto [name, M] : {std::pair{"Q", &Q}, std::pair{"R0", &R0}, std::pair{"Rg", &Rg}}) {
    if ((*M - M->transpose()).norm() > 1e-12 * (1.0 + M->norm())) {
      throw std::invalid_argument(std::string("Theorem 1: ") + name + " must be symmetric");
    }
  }
  if (nz > 0) {
    const double qmax = Eigen::SelfAdjointEigenSolver<Matrix>(Q).eigenvalues().maxCoeff();
    if (qmax > 1e-12 * (1.0 + Q.norm())) {
      throw std::invalid_argument(
          "Theorem 1: Q must be negative semidefinite (so that -Q = Q_-'Q_- exists), "
          "largest eigenvalue " +
          std::to_string(qmax) + " found");
    }
  }
}

Theorem1Program::Theorem1Program(int n, int p, double alpha_value, double lambda1_value,
                                 double lambda2_value, bool lambdas_free)
    : P1(program.symmetric("P1", n)),
      P2(program.full("P2", n, n)),
      R1(program.full("R1", n, p)),
      gamma(program.scalar("gamma")),
      alpha(program.parameter("alpha", alpha_value)),
      lambda1(program.parameter("lambda1", lambda1_value)),
      lambda2(program.parameter("lambda2", lambda2_value)) {
  if (lambdas_free) {
    lambda1_var = program.scalar("lambda1");
    lambda2_var = program.scalar("lambda2");
  }
}

Matrix qminus_factor(const Matrix& Q) {
  Matrix Qm(0, Q.rows());
  if (Q.rows() == 0) return Qm;
  Eigen::SelfAdjointEigenSolver<Matrix> es(-Q);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k)
    if (es.eigenvalues()[k] > 1e-14 * (1.0 + Q.norm())) keep.push_back(k);
  Qm.resize(Eigen::Index(keep.size()), Q.rows());
  for (size_t r = 0; r < keep.size(); ++r)
    Qm.row(Eigen::Index(r)) =
        std::sqrt(es.eigenvalues()[keep[r]]) * es.eigenvectors().col(keep[r]).transpose();
  return Qm;
}

std::vector<int> unexcited_states(const Theorem1Matrices& m, const std::vector<Matrix>& inputs) {
  const Eigen::Index n = m.Abar.rows();
  std::vector<char> excited(size_t(n), 0);
  std::vector<Eigen::Index> front;
  auto drives = [](const Matrix& B, Eigen::Index i) { return B.cols() > 0 && B.row(i).any(); };
  for (Eigen::Index i = 0; i < n; ++i) {
    bool e = drives(m.Gbar, i) || drives(m.Bbar1, i);
    for (const Matrix& B : inputs) e = e || drives(B, i);
    if (e) excited[size_t(i)] = 1, front.push_back(i);
  }
  while (!front.empty()) {
    const Eigen::Index j = front.back();
    front.pop_back();
    for (Eigen::Index i = 0; i < n; ++i)
      if (!excited[size_t(i)] && m.Abar(i, j) != 0.0) excited[size_t(i)] = 1, front.push_back(i);
  }
  std::vector<int> u;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!excited[size_t(i)]) u.push_back(int(i));
  return u;
}

namespace {

// X with M'X + XM = -I (SLICOT SB03MD, O(k^3)), if M is Hurwitz (then X > 0); nullopt when the
// equation is singular or X is not positive definite.
std::optional<Matrix> lyapunov_identity(const Matrix& M) {
  Matrix X;
  try {
    X = slicot::lyapunov(M, Matrix::Identity(M.rows(), M.rows()));
  } catch (const std::exception&) {
    return std::nullopt;
  }
  X = 0.5 * (X + X.transpose()).eval();
  if (!X.allFinite() || Eigen::LLT<Matrix>(X).info() != Eigen::Success) return std::nullopt;
  return X;
}

}  // namespace

void add_unexcited_face_hint(Theorem1Program& t, const Theorem1Matrices& m,
                             const std::vector<Matrix>& inputs,
                             const std::vector<Variable>& lyapunov) {
  const std::vector<int> u = unexcited_states(m, inputs);
  if (u.empty()) return;
  const Eigen::Index k = Eigen::Index(u.size()), n = m.Abar.rows();
  Matrix M(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b) M(a, b) = m.Abar(u[size_t(a)], u[size_t(b)]);
  const auto X = lyapunov_identity(M);
  if (!X) return;
  Matrix D = Matrix::Zero(n, n);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b) D(u[size_t(a)], u[size_t(b)]) = (*X)(a, b);
  std::vector<std::pair<Variable, Matrix>> direction{{t.P1, D}, {t.P2, D}};
  for (const Variable& v : lyapunov) direction.emplace_back(v, D);
  std::string name = std::to_string(k) + " unexcited state(s) of Theorem 1";
  if (!lyapunov.empty() || !inputs.empty()) name += " and its added LMIs";
  t.program.add_face_hint(name, direction);
}

std::unique_ptr<Theorem1Program> build_theorem1(const Theorem1Matrices& m, double alpha,
                                                double lambda1, double lambda2,
                                                const Theorem1Options& opt) {
  m.validate();
  if (!(alpha > 0.0))
    throw std::invalid_argument("Theorem 1: alpha > 0 expected, " + std::to_string(alpha) +
                                " given");
  if (!(lambda1 > 0.0) || !(lambda2 > 0.0))
    throw std::invalid_argument("Theorem 1: lambda1, lambda2 > 0 expected");
  const Eigen::Index n = m.Abar.rows(), p = m.Cbar.rows(), ng = m.Gbar.cols(), nh = m.H.cols(),
                     nd = m.Bbar1.cols();
  if (opt.gain_bound < 0.0 || !std::isfinite(opt.gain_bound) || !(opt.gain_mu > 0.0) ||
      !std::isfinite(opt.gain_mu))
    throw std::invalid_argument("Theorem 1: gain_bound >= 0 and gain_mu > 0 (finite) expected");
  auto out =
      std::make_unique<Theorem1Program>(int(n), int(p), alpha, lambda1, lambda2, opt.lambdas_free);
  Program& pr = out->program;
  const Parameter& a = out->alpha;

  const Matrix Qm = qminus_factor(m.Q);
  out->Qminus = Qm;

  const Expr P1 = out->P1, P2 = out->P2, R1 = out->R1, g = out->gamma;
  const Expr PA = P2 * m.Abar - R1 * m.Cbar;  // P2 Abar - R1 Cbar = P2 (Abar - Lbar Cbar)
  const Expr PB = P2 * m.Bbar1 - R1 * m.Dbar1;
  // Block rows 5 (z_d) and 6 (z_2) are present only when Q_- and C2 have rows.
  const bool has_q = Qm.rows() > 0, has_c2 = m.C2.rows() > 0;
  const int iq = 5, ic2 = has_q ? 6 : 5;
  // lambda_i times a constant: either the parameter or the free scalar variable.
  auto lam = [&](int i, const Matrix& K) -> Expr {
    const auto& v = i == 1 ? out->lambda1_var : out->lambda2_var;
    if (v) return K * Expr(*v);
    return (i == 1 ? out->lambda1 : out->lambda2) * Expr(K);
  };
  BlockMatrix M(5 + int(has_q) + int(has_c2));
  M.set(0, 0, sym(PA) + lam(1, m.U1.transpose() * m.U1) + lam(2, m.U2.transpose() * m.U2), "Xi_1");
  M.set(0, 1, P1 - P2 + a * PA.T(), "Xi_12");
  M.set(0, 2, P2 * m.Gbar, "P2 Gbar");
  M.set(0, 3, -1.0 * (R1 * m.H), "-R1 H");
  M.set(0, 4, PB - Expr(Matrix(m.Cd.transpose() * m.S)), "Xi_15");
  M.set(1, 1, -1.0 * (a * sym(P2)), "Xi_2");
  M.set(1, 2, a * (P2 * m.Gbar), "alpha P2 Gbar");
  M.set(1, 3, -1.0 * (a * (R1 * m.H)), "-alpha R1 H");
  M.set(1, 4, a * PB, "Xi_25");
  M.set(2, 2, -1.0 * lam(1, identity(ng)), "-lambda1 I");
  M.set(3, 3, -1.0 * lam(2, identity(nh)), "-lambda2 I");
  M.set(4, 4, g * Matrix(identity(nd) - m.Rg) - Expr(m.R0), "gamma I - R");
  if (has_q) {
    M.set(0, iq, Expr(Matrix(m.Cd.transpose() * Qm.transpose())), "Cd' Q_-'");
    M.set(iq, iq, -1.0 * Expr(identity(Qm.rows())), "-I");
  }
  if (has_c2) {
    M.set(0, ic2, Expr(Matrix(m.C2.transpose())), "C2'");
    M.set(ic2, ic2, -1.0 * Expr(identity(m.C2.rows())), "-I");
  }
  pr.add("thm1", M < 0);
  pr.add("P1>0", P1 > 0);
  if (out->lambda1_var) {
    pr.add("lambda1>0", Expr(*out->lambda1_var) > 0);
    pr.add("lambda2>0", Expr(*out->lambda2_var) > 0);
  }
  if (opt.gain_bound > 0.0) {
    const double mu = opt.gain_mu, km = opt.gain_bound * opt.gain_mu;
    pr.add("sigma_min(P2)>=mu", sym(P2) - Expr(Matrix(2.0 * mu * identity(n))) >= 0);
    BlockMatrix Gb(2);
    Gb.set(0, 0, Expr(Matrix(-km * identity(n))), "-kappa mu I");
    Gb.set(0, 1, R1, "R1");
    Gb.set(1, 1, Expr(Matrix(-km * identity(p))), "-kappa mu I");
    pr.add("||R1||<=kappa mu", Gb <= 0);
  }
  pr.minimize(g);
  add_unexcited_face_hint(*out, m, {}, {});
  return out;
}

Theorem1Matrices theorem1_matrices(const AugmentedSystem& s, const SupplyRate& supply,
                                   double decay_rate) {
  Theorem1Matrices m;
  m.Abar = s.Abar + decay_rate * identity(s.Abar.rows());
  m.Cbar = s.Cbar, m.Gbar = s.Gbar, m.H = s.H, m.Bbar1 = s.Bbar1, m.Dbar1 = s.Dbar1;
  m.U1 = s.U1, m.U2 = s.U2, m.Cd = s.Cd, m.C2 = s.C2;
  m.Q = supply.Q, m.S = supply.S, m.R0 = supply.R0, m.Rg = supply.Rg;
  return m;
}

Matrix evaluate_lmi29(const Theorem1Matrices& m, const Matrix& P1, const Matrix& P2,
                      const Matrix& R1, double gamma, double alpha, double lambda1,
                      double lambda2) {
  const Eigen::Index n = m.Abar.rows(), ng = m.Gbar.cols(), nh = m.H.cols(), nd = m.Bbar1.cols();
  const Matrix Qm = qminus_factor(m.Q);
  const Eigen::Index nq = Qm.rows(), n2 = m.C2.rows();
  const Matrix PA = P2 * m.Abar - R1 * m.Cbar, PB = P2 * m.Bbar1 - R1 * m.Dbar1;
  const Eigen::Index o1 = n, o2 = 2 * n, o3 = o2 + ng, o4 = o3 + nh, o5 = o4 + nd, o6 = o5 + nq,
                     N = o6 + n2;
  Matrix M = Matrix::Zero(N, N);
  M.block(0, 0, n, n) =
      PA + PA.transpose() + lambda1 * m.U1.transpose() * m.U1 + lambda2 * m.U2.transpose() * m.U2;
  M.block(0, o1, n, n) = P1 - P2 + alpha * PA.transpose();
  M.block(0, o2, n, ng) = P2 * m.Gbar;
  M.block(0, o3, n, nh) = -R1 * m.H;
  M.block(0, o4, n, nd) = PB - m.Cd.transpose() * m.S;
  M.block(o1, o1, n, n) = -alpha * (P2 + P2.transpose());
  M.block(o1, o2, n, ng) = alpha * P2 * m.Gbar;
  M.block(o1, o3, n, nh) = -alpha * R1 * m.H;
  M.block(o1, o4, n, nd) = alpha * PB;
  M.block(o2, o2, ng, ng) = -lambda1 * identity(ng);
  M.block(o3, o3, nh, nh) = -lambda2 * identity(nh);
  M.block(o4, o4, nd, nd) = gamma * identity(nd) - (m.R0 + gamma * m.Rg);
  if (nq)
    M.block(0, o5, n, nq) = m.Cd.transpose() * Qm.transpose(),
                      M.block(o5, o5, nq, nq) = -identity(nq);
  if (n2) M.block(0, o6, n, n2) = m.C2.transpose(), M.block(o6, o6, n2, n2) = -identity(n2);
  return M.selfadjointView<Eigen::Upper>();
}

}  // namespace filtersynth::synthesis
