#include "filtersynth/theorem1/plant.hpp"

#include <cmath>
#include <initializer_list>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

std::string size_str(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + "x" + std::to_string(c);
}

void expect(const char* name, const Matrix& M, Eigen::Index rows, Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols) {
    throw std::invalid_argument(std::string("plant: ") + name + " must be " + size_str(rows, cols) +
                                ", found " + size_str(M.rows(), M.cols()));
  }
  if (!M.allFinite())
    throw std::invalid_argument(std::string("plant: ") + name + " contains NaN or Inf");
}

// Cd, C2 and X0 may omit the fault states (the paper prints 8 entries for N = 9).
Matrix pad_columns(const char* name, const Matrix& M, int short_n, int n) {
  if (M.cols() == n) return M;
  if (M.cols() == short_n) {
    Matrix out = Matrix::Zero(M.rows(), n);
    out.leftCols(short_n) = M;
    return out;
  }
  throw std::invalid_argument(std::string("plant: ") + name + " must have " + std::to_string(n) +
                              " columns (or " + std::to_string(short_n) +
                              ", without the fault states), found " + std::to_string(M.cols()));
}

}  // namespace

void Plant::validate() const {
  const Eigen::Index n = A.rows(), nw_ = W.rows(), p_ = C.rows();
  if (n < 1)
    throw std::invalid_argument("plant: A must be a non-empty square matrix, found " +
                                size_str(A.rows(), A.cols()));
  if (p_ < 1) throw std::invalid_argument("plant: C must have at least one row (an output)");
  expect("A", A, n, n);
  expect("G", G, n, G.cols());
  expect("B", B, n, nw_);
  expect("C", C, p_, n);
  expect("H", H, p_, H.cols());
  expect("D", D, p_, nw_);
  expect("W", W, nw_, nw_);
  expect("E", E, nw_, E.cols());
  expect("B1", B1, n, B1.cols());
  expect("D1", D1, p_, B1.cols());
  expect("Bf", Bf, n, Bf.cols());
  expect("Df", Df, p_, Bf.cols());
  expect("U1", U1, G.cols(), n);
  expect("U2", U2, H.cols(), n);
  // Ff may be 1x1: the same scale on every fault rate (a file then keeps working when its fault
  // channels change).
  if (Ff.size() > 0 && !(Ff.rows() == 1 && Ff.cols() == 1)) expect("Ff", Ff, Bf.cols(), Bf.cols());
  if (!Ff.allFinite()) throw std::invalid_argument("plant: Ff contains NaN or Inf");
  const int N = n_aug(), short_n = nx() + nw();
  (void)pad_columns("Cd", Cd, short_n, N);
  (void)pad_columns("C2", C2, short_n, N);
  if (!Cd.allFinite() || !C2.allFinite())
    throw std::invalid_argument("plant: Cd or C2 contains NaN or Inf");
  if (X0) {
    if (X0->size() != N && X0->size() != short_n) {
      throw std::invalid_argument("plant: X0 must have " + std::to_string(N) + " entries (or " +
                                  std::to_string(short_n) + "), found " +
                                  std::to_string(X0->size()));
    }
    if (!X0->allFinite()) throw std::invalid_argument("plant: X0 contains NaN or Inf");
  }
}

AugmentedSystem augment(const Plant& pl) {
  pl.validate();
  const int nx = pl.nx(), nw = pl.nw(), nf = pl.nf(), N = pl.n_aug(), p = pl.p();
  const int nd0 = int(pl.B1.cols()), nd = nd0 + nf;
  AugmentedSystem s;
  s.nx = nx, s.nw = nw, s.nf = nf;
  s.Abar = Matrix::Zero(N, N);
  s.Abar.block(0, 0, nx, nx) = pl.A;
  s.Abar.block(0, nx, nx, nw) = pl.B;
  s.Abar.block(0, nx + nw, nx, nf) = pl.Bf;
  s.Abar.block(nx, nx, nw, nw) = pl.W;
  s.Cbar = Matrix::Zero(p, N);
  s.Cbar << pl.C, pl.D, pl.Df;
  s.Gbar = Matrix::Zero(N, pl.G.cols());
  s.Gbar.topRows(nx) = pl.G;
  s.H = pl.H;
  s.Bbar1 = Matrix::Zero(N, nd);
  // Blocks of an empty matrix are skipped: an offset into its null data is undefined behaviour
  // (found by tests/fuzz/problem_yaml under UBSan).
  if (nd0 > 0) s.Bbar1.block(0, 0, nx, nd0) = pl.B1;
  if (nf > 0) {
    const double scale = pl.Ff.size() == 1 ? pl.Ff(0, 0) : 1.0;
    if (pl.Ff.size() > 1)
      s.Bbar1.block(nx + nw, nd0, nf, nf) = pl.Ff;
    else
      s.Bbar1.block(nx + nw, nd0, nf, nf) = scale * Matrix::Identity(nf, nf);
  }
  s.Dbar1 = Matrix::Zero(p, nd);
  if (nd0 > 0) s.Dbar1.leftCols(nd0) = pl.D1;
  s.Ebar = Matrix::Zero(N, pl.E.cols());
  if (pl.E.size() > 0) s.Ebar.block(nx, 0, nw, pl.E.cols()) = pl.E;
  s.U1 = Matrix::Zero(pl.U1.rows(), N);
  s.U1.leftCols(nx) = pl.U1;
  s.U2 = Matrix::Zero(pl.U2.rows(), N);
  s.U2.leftCols(nx) = pl.U2;
  s.Cd = pad_columns("Cd", pl.Cd, nx + nw, N);
  s.C2 = pad_columns("C2", pl.C2, nx + nw, N);
  if (pl.X0) {
    Vector x0 = Vector::Zero(N);
    x0.head(pl.X0->size()) = *pl.X0;
    s.X0 = x0;
  }
  return s;
}

Units Units::identity(int n, int p) {
  return Units{Vector::Ones(n), Vector::Ones(p)};
}

void Units::validate(const AugmentedSystem& sys) const {
  if (state.size() != sys.Abar.rows())
    throw std::invalid_argument("units: state scale must have " + std::to_string(sys.Abar.rows()) +
                                " entries, found " + std::to_string(state.size()));
  if (output.size() != sys.Cbar.rows())
    throw std::invalid_argument("units: output scale must have " + std::to_string(sys.Cbar.rows()) +
                                " entries, found " + std::to_string(output.size()));
  for (Eigen::Index i = 0; i < state.size(); ++i)
    if (!(std::isfinite(state[i]) && state[i] > 0))
      throw std::invalid_argument("units: state scale entry " + std::to_string(i) +
                                  " must be finite and > 0");
  for (Eigen::Index i = 0; i < output.size(); ++i)
    if (!(std::isfinite(output[i]) && output[i] > 0))
      throw std::invalid_argument("units: output scale entry " + std::to_string(i) +
                                  " must be finite and > 0");
}

AugmentedSystem to_scaled(const AugmentedSystem& sys, const Units& u) {
  u.validate(sys);
  const Vector tinv = u.state.cwiseInverse();
  const Vector sy = u.output.cwiseInverse();  // ys = Sy y
  AugmentedSystem s = sys;
  s.Abar = tinv.asDiagonal() * sys.Abar * u.state.asDiagonal();
  s.Cbar = sy.asDiagonal() * sys.Cbar * u.state.asDiagonal();
  s.Gbar = tinv.asDiagonal() * sys.Gbar;
  s.H = sy.asDiagonal() * sys.H;
  s.Bbar1 = tinv.asDiagonal() * sys.Bbar1;
  s.Dbar1 = sy.asDiagonal() * sys.Dbar1;
  if (sys.Ebar.size()) s.Ebar = tinv.asDiagonal() * sys.Ebar;  // not needed by (29); may be absent
  s.U1 = sys.U1 * u.state.asDiagonal();
  s.U2 = sys.U2 * u.state.asDiagonal();
  s.Cd = sys.Cd * u.state.asDiagonal();
  s.C2 = sys.C2 * u.state.asDiagonal();
  if (sys.X0) s.X0 = tinv.asDiagonal() * *sys.X0;
  return s;
}

namespace {

// Sweeps of the balancing iteration at most, and its stopping rule: the largest change of a log
// scale in one sweep. Coordinate descent on a strictly convex function: measured on the INS
// problems, 20-40 sweeps reach 1e-10.
constexpr int kBalanceSweeps = 200;
constexpr double kBalanceLogTol = 1e-10;

Vector squared_row_norms(std::initializer_list<const Matrix*> blocks, Eigen::Index n) {
  Vector r = Vector::Zero(n);
  for (const Matrix* m : blocks)
    if (m->size()) r += m->rowwise().squaredNorm();
  return r;
}

Vector squared_col_norms(std::initializer_list<const Matrix*> blocks, Eigen::Index n) {
  Vector c = Vector::Zero(n);
  for (const Matrix* m : blocks)
    if (m->size()) c += m->colwise().squaredNorm().transpose();
  return c;
}

// The joint minimiser (state scales t, output scales y, relative to s's units) of the balancing
// in balanced_units' doc comment, by block coordinate descent: y in closed form, then one
// Osborne sweep over t. The output terms are sum_k y_k^2 ||row_k [Cbar T, Dbar1, H]||^2 -
// log y_k^2, whose minimiser gives each scaled row norm 1; the whole function is strictly convex
// in (log t, log y), so the limit does not depend on the start.
bool joint_balance(const AugmentedSystem& s, Vector* t, Vector* y) {
  const Eigen::Index N = s.Abar.rows(), p = s.Cbar.rows();
  const Matrix X0 = s.X0 ? Matrix(*s.X0) : Matrix();
  const Vector in = squared_row_norms({&s.Bbar1, &s.Gbar, &s.Ebar, &X0}, N);
  const Vector out = squared_col_norms({&s.Cd, &s.C2, &s.U1, &s.U2}, N);
  const Vector fixed_rows = squared_row_norms({&s.Dbar1, &s.H}, p);
  const Matrix C2abs = s.Cbar.cwiseAbs2();
  Matrix A2 = s.Abar.cwiseAbs2();
  A2.diagonal().setZero();  // the diagonal does not change under a diagonal similarity
  *t = Vector::Ones(N), *y = Vector::Ones(p);
  for (int sweep = 0; sweep < kBalanceSweeps; ++sweep) {
    double moved = 0.0;
    const Vector rows_y = C2abs * t->cwiseAbs2() + fixed_rows;
    for (Eigen::Index k = 0; k < p; ++k) {
      if (!(rows_y[k] > 0.0)) continue;
      const double yk = 1.0 / std::sqrt(rows_y[k]);
      moved = std::max(moved, std::abs(std::log(yk / (*y)[k])));
      (*y)[k] = yk;
    }
    const Vector out_y = out + C2abs.transpose() * y->cwiseAbs2();
    for (Eigen::Index i = 0; i < N; ++i) {
      // With u = t_i^2 the terms of t_i are rows / u + cols * u: least at u = sqrt(rows / cols).
      const double rows = A2.row(i).dot(t->cwiseAbs2()) + in[i];
      const double cols = A2.col(i).dot(t->cwiseAbs2().cwiseInverse()) + out_y[i];
      if (!(rows > 0.0 && cols > 0.0)) continue;
      const double ti = std::pow(rows / cols, 0.25);
      moved = std::max(moved, std::abs(std::log(ti / (*t)[i])));
      (*t)[i] = ti;
    }
    if (moved < kBalanceLogTol) return t->allFinite() && y->allFinite();
  }
  return false;
}

}  // namespace

Units balanced_units(const AugmentedSystem& sys, const Units& start) {
  Vector t, y;
  // No minimiser (a cycle of Abar without an input or output term lets the scales drift for
  // ever): the start units stay.
  if (!joint_balance(to_scaled(sys, start), &t, &y)) return start;
  // ys = Sy y: a larger y_k is a smaller unit of output k.
  return Units{start.state.cwiseProduct(t), start.output.cwiseQuotient(y)};
}

}  // namespace filtersynth::synthesis
