#include "filtersynth/testing/sdp_examples.hpp"

#include <cmath>
#include <random>

namespace filtersynth::testing {

using synthesis::BlockMatrix;
using synthesis::Expr;
using synthesis::Matrix;
using synthesis::Program;
using synthesis::sym;

namespace {
SdpExample make(std::string name, Expected e, std::optional<double> opt, std::string source) {
  SdpExample ex;
  ex.name = std::move(name);
  ex.program = std::make_unique<Program>();
  ex.expected = e;
  ex.optimum = opt;
  ex.source = std::move(source);
  return ex;
}
}  // namespace

SdpExample lyapunov_feasibility(const Eigen::MatrixXd& A) {
  auto ex = make("lyapunov_feasibility", Expected::kFeasible, std::nullopt,
                 "feasible for any Hurwitz A (Lyapunov)");
  Program& p = *ex.program;
  const int n = int(A.rows());
  auto P = p.symmetric("P", n);
  p.add("P>0", Expr(P) > 0);
  p.add("lyap", sym(P * A) < 0);
  return ex;
}

SdpExample max_eigenvalue(const Eigen::MatrixXd& M) {
  const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().maxCoeff();
  auto ex = make("max_eigenvalue", Expected::kOptimal, lmax,
                 "lambda_max(M) by Eigen's self-adjoint eigensolver");
  Program& p = *ex.program;
  auto t = p.scalar("t");
  const int n = int(M.rows());
  p.add("M-tI<=0", Expr(M) - Expr(t) * Matrix(Matrix::Identity(n, n)) <= 0);
  p.minimize(t);
  return ex;
}

SdpExample affine_eigenvalue() {
  auto ex = make("affine_eigenvalue", Expected::kOptimal, 1.0,
                 "closed form: lambda_max = sqrt(1 + x^2), minimum 1 at x = 0");
  Program& p = *ex.program;
  auto t = p.scalar("t");
  auto x = p.scalar("x");
  Matrix A0(2, 2), A1(2, 2);
  A0 << 1, 0, 0, -1;
  A1 << 0, 1, 1, 0;
  p.add("eig", Expr(A0) + Expr(x) * A1 - Expr(t) * Matrix(Matrix::Identity(2, 2)) <= 0);
  p.minimize(t);
  return ex;
}

SdpExample bounded_real(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, double hinf_norm,
                        const std::string& source) {
  auto ex = make("bounded_real", Expected::kOptimal, hinf_norm, source);
  Program& p = *ex.program;
  const int n = int(A.rows()), m = int(B.cols()), q = int(C.rows());
  auto P = p.symmetric("P", n);
  auto g = p.scalar("gamma");
  p.add("P>0", Expr(P) > 0);
  BlockMatrix M(3);
  M.set(0, 0, sym(P * A), "A'P+PA");
  M.set(0, 1, P * B, "PB");
  M.set(0, 2, Expr(Matrix(C.transpose())), "C'");
  M.set(1, 1, -1.0 * (Expr(g) * Matrix(Matrix::Identity(m, m))), "-gamma I");
  M.set(1, 2, Expr(Matrix(D.transpose())), "D'");
  M.set(2, 2, -1.0 * (Expr(g) * Matrix(Matrix::Identity(q, q))), "-gamma I");
  p.add("brl", M < 0);
  p.minimize(g);
  return ex;
}

SdpExample first_order_hinf(double a) {
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << -a;
  B << 1;
  C << 1;
  D << 0;
  auto ex = bounded_real(A, B, C, D, 1.0 / a, "closed form: ||1/(s+a)||_inf = 1/a");
  ex.name = "first_order_hinf";
  return ex;
}

namespace {
void second_order(double zeta, double wn, Matrix& A, Matrix& B, Matrix& C, Matrix& D) {
  A.resize(2, 2);
  B.resize(2, 1);
  C.resize(1, 2);
  D = Matrix::Zero(1, 1);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  B << 0, wn * wn;
  C << 1, 0;
}
}  // namespace

SdpExample second_order_hinf(double zeta, double wn) {
  Matrix A, B, C, D;
  second_order(zeta, wn, A, B, C, D);
  auto ex = bounded_real(A, B, C, D, 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta)),
                         "closed form: resonant peak 1/(2 zeta sqrt(1 - zeta^2))");
  ex.name = "second_order_hinf";
  return ex;
}

SdpExample badly_scaled_hinf() {
  Matrix A, B, C, D;
  const double zeta = 0.2, wn = 1e-2;
  second_order(zeta, wn, A, B, C, D);
  Eigen::Vector2d t(1.0, 1.0);
  const Matrix T = t.asDiagonal(), Ti = t.cwiseInverse().asDiagonal();
  auto ex =
      bounded_real(Ti * A * T, Ti * B, C * T, D, 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta)),
                   "closed form: similarity transforms keep the peak 1/(2 zeta sqrt(1 - zeta^2))");
  ex.name = "badly_scaled_hinf";
  return ex;
}

SdpExample unstable_lyapunov() {
  auto ex = make("unstable_lyapunov", Expected::kInfeasible, std::nullopt,
                 "closed form: A has eigenvalue +1, so A'P + PA < 0 has no solution P > 0");
  Program& p = *ex.program;
  Matrix A(2, 2);
  A << 1, 2, 0, -3;
  auto P = p.symmetric("P", 2);
  p.add("P>0", Expr(P) > 0);
  p.add("lyap", sym(P * A) < 0);
  return ex;
}

SdpExample contradictory_bounds() {
  auto ex = make("contradictory_bounds", Expected::kInfeasible, std::nullopt,
                 "closed form: x >= 1 and x <= 0");
  Program& p = *ex.program;
  auto x = p.scalar("x");
  p.add("x>=1", Expr(x) - Expr(Matrix::Ones(1, 1)) >= 0);
  p.add("x<=0", Expr(x) <= 0);
  p.minimize(x);
  return ex;
}

SdpExample unbounded_ray() {
  auto ex =
      make("unbounded_ray", Expected::kUnbounded, std::nullopt, "closed form: min -x over x >= 0");
  Program& p = *ex.program;
  auto x = p.scalar("x");
  auto y = p.scalar("y");
  Matrix E(2, 2);
  E << 1, 0, 0, 0;
  Matrix F(2, 2);
  F << 0, 0, 0, 1;
  p.add("x,y>=0", Expr(x) * E + Expr(y) * F >= 0);
  p.minimize(-1.0 * Expr(x) + Expr(y));
  return ex;
}

SdpExample free_level() {
  auto ex = make("free_level", Expected::kOptimal, 1.0,
                 "closed form: x g > 1 with x > 0, and x >= 1, so min x = 1 for every g > 1");
  Program& p = *ex.program;
  auto x = p.scalar("x");
  auto g = p.scalar("g");
  BlockMatrix M(2);
  M.set(0, 0, -1.0 * Expr(x));
  M.set(0, 1, Expr(Matrix::Ones(1, 1)));
  M.set(1, 1, -1.0 * Expr(g));
  p.add("level", M < 0);
  p.add("x>=1", Expr(x) - Expr(Matrix::Ones(1, 1)) >= 0);
  p.minimize(x);
  return ex;
}

SdpExample tiny_cost(double eps) {
  auto ex = make("tiny_cost", Expected::kOptimal, eps,
                 "closed form: t x >= 1 and x <= 1, so min eps t = eps at t = x = 1");
  Program& p = *ex.program;
  auto t = p.scalar("t");
  auto x = p.scalar("x");
  BlockMatrix M(2);
  M.set(0, 0, Expr(t));
  M.set(0, 1, Expr(Matrix::Ones(1, 1)));
  M.set(1, 1, Expr(x));
  p.add("[t 1; 1 x]>=0", M >= 0);
  p.add("x<=1", Expr(x) - Expr(Matrix::Ones(1, 1)) <= 0);
  p.minimize(eps * Expr(t));
  return ex;
}

SdpExample random_sdp(int num_vars, int block_size, unsigned seed) {
  auto ex = make("random_sdp_" + std::to_string(num_vars) + "_" + std::to_string(block_size) + "_" +
                     std::to_string(seed),
                 Expected::kOptimal, std::nullopt, "reference solvers (CSDP, SDPA, DSDP)");
  Program& p = *ex.program;
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  auto rnd = [&](int n) {
    Matrix M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M(i, j) = nd(rng);
    return Matrix(M + M.transpose());
  };
  // F(x0) = -I makes x0 strictly feasible; c_i = -tr(Y0 F_i) with Y0 > 0 makes the dual strictly
  // feasible, so the optimum is attained and finite.
  Matrix G = rnd(block_size);
  const Matrix Y0 = G * G.transpose() + Matrix::Identity(block_size, block_size);
  Expr F = Expr::zero(block_size, block_size);
  Matrix F0 = -Matrix::Identity(block_size, block_size);
  Expr objective = Expr::zero(1, 1);
  for (int i = 0; i < num_vars; ++i) {
    auto xi = p.scalar("x" + std::to_string(i));
    const Matrix Fi = rnd(block_size);
    const double x0 = nd(rng);
    F0 -= x0 * Fi;
    F += Expr(xi) * Fi;
    objective += (-(Y0.cwiseProduct(Fi)).sum()) * Expr(xi);
  }
  p.add("lmi", F + Expr(F0) <= 0);
  p.minimize(objective);
  return ex;
}

std::vector<SdpExample> all_examples() {
  std::vector<SdpExample> v;
  Matrix A(3, 3);
  A << -1, 2, 0, -0.5, -1, 1, 0, 0, -2;
  v.push_back(lyapunov_feasibility(A));
  Matrix M(3, 3);
  M << 2, -1, 0.5, -1, 3, 0.25, 0.5, 0.25, -1;
  v.push_back(max_eigenvalue(M));
  v.push_back(affine_eigenvalue());
  v.push_back(first_order_hinf(2.0));
  v.push_back(second_order_hinf(0.1, 2.0));
  v.push_back(badly_scaled_hinf());
  v.push_back(unstable_lyapunov());
  v.push_back(contradictory_bounds());
  v.push_back(unbounded_ray());
  v.push_back(free_level());
  v.push_back(random_sdp(6, 5, 1));
  v.push_back(random_sdp(15, 8, 2));
  return v;
}

}  // namespace filtersynth::testing
