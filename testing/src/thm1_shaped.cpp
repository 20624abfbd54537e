#include "filtersynth/testing/thm1_shaped.hpp"

#include <random>

namespace filtersynth::benchmarks {

using synthesis::Matrix;

synthesis::Theorem1Matrices random_theorem1_plant(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> u(0.5, 2.0);
  auto randn = [&](int r, int c, double s) {
    Matrix M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = s * nd(rng);
    return M;
  };
  const int nf = 1, nx = (n - nf + 1) / 2, nw = n - nf - nx, p = std::max(3, n / 4), ng = 3, nh = 3;
  Matrix A = -Matrix::Identity(nx, nx) + randn(nx, nx, 0.3 / std::sqrt(double(nx)));
  Matrix W = Matrix::Zero(nw, nw);
  for (int i = 0; i < nw; ++i) W(i, i) = -u(rng);
  synthesis::Theorem1Matrices m;
  m.Abar = Matrix::Zero(n, n);
  m.Abar.topLeftCorner(nx, nx) = A;
  m.Abar.block(0, nx, nx, nw) = randn(nx, nw, 1.0);
  m.Abar.block(0, nx + nw, nx, nf) = randn(nx, nf, 1.0);
  m.Abar.block(nx, nx, nw, nw) = W;
  m.Cbar = randn(p, n, 1.0);
  m.Gbar = Matrix::Zero(n, ng);
  m.Gbar.topRows(nx) = randn(nx, ng, 0.1);
  m.H = randn(p, nh, 0.1);
  m.U1 = Matrix::Zero(ng, n);
  m.U1.leftCols(nx) = randn(ng, nx, 0.1);
  m.U2 = Matrix::Zero(nh, n);
  m.U2.leftCols(nx) = randn(nh, nx, 0.1);
  const int ndist = 1 + nf;
  m.Bbar1 = Matrix::Zero(n, ndist);
  m.Bbar1.block(0, 0, nx, 1) = randn(nx, 1, 0.1);
  m.Bbar1.block(nx + nw, 1, nf, nf) = Matrix::Identity(nf, nf);
  m.Dbar1 = Matrix::Zero(p, ndist);
  m.Dbar1.col(0) = randn(p, 1, 0.1);
  m.Cd = Matrix::Zero(1, n);
  m.Cd.leftCols(nx) = randn(1, nx, 0.3);
  m.C2 = Matrix::Zero(1, n);
  m.C2.leftCols(nx) = randn(1, nx, 0.1);
  m.Q = -Matrix::Identity(1, 1);
  m.S = Matrix::Zero(1, ndist);
  m.R0 = Matrix::Zero(ndist, ndist);
  m.Rg = 2.0 * Matrix::Identity(ndist, ndist);
  return m;
}

}  // namespace filtersynth::benchmarks
