#pragma once
// The two dense kernels whose size grows with the number of variables (m^2 N^2 / 2 for the Gram
// Schur complement, m^3 / 3 for its Cholesky factor), done by the system BLAS and LAPACK. On
// Debian these resolve to OpenBLAS (scripts/setup.sh installs it; CSDP runs on the same library),
// which picks its kernels for the CPU at run time; Eigen's are fixed at compile time for the
// portable x86-64 baseline (SSE2), 3-5x slower on these sizes (docs/solver.md, "Limits").

#include <Eigen/Dense>
#include <Eigen/Householder>

#include <vector>

namespace filtersynth::synthesis::internal {

/// Resizes a workspace kept across iterations (a no-op at its present size) and, for large ones,
/// asks the kernel for transparent huge pages before the first touch (madvise MADV_HUGEPAGE):
/// on thm1_n24 and n32 the first touch of the 26-48 MB Schur complements and Gram factors cost
/// 5-15 % of the solve in page faults, and dgemm on 4 KB pages pays TLB misses as well
/// (docs/solver.md, "Limits", stop 24). The contents are unspecified after a resize.
void resize_workspace(Eigen::MatrixXd* M, Eigen::Index rows, Eigen::Index cols);

/// *C = A'A, both triangles filled (BLAS dsyrk on the lower one); *C is a workspace
/// (resize_workspace).
void gram(const Eigen::MatrixXd& A, Eigen::MatrixXd* C);

/// In place: the lower Cholesky factor L of a symmetric matrix (its lower triangle is read; LAPACK
/// dpotrf from order 1000, Eigen below, where OpenBLAS's threads cost more than they save), the
/// strict upper triangle zeroed. false: not positive definite to working accuracy; *A is then
/// unusable.
bool cholesky_lower(Eigen::MatrixXd* A);

/// Solves L L' y = b in place for the factor of cholesky_lower (two BLAS dtrsv).
void cholesky_solve(const Eigen::MatrixXd& L, Eigen::VectorXd* b);

/// Householder QR A = Q [R; 0] of a tall matrix (LAPACK dgeqrt, and dtpqrt for a second stage;
/// the first stage's Q applied by Eigen). Solving the
/// normal equations A'A x = b through R costs two triangular solves with R, whose condition is
/// the square root of A'A's: the dual equation A'y = b is then met to eps cond(A), where a Cholesky
/// factor of the formed A'A meets it only to eps cond(A)^2 (docs/solver.md, "Primal-dual main
/// iteration").
struct Householder {
  Eigen::MatrixXd
      qr;  ///< A before factor(); after it R in the upper triangle, the reflectors below
  /// Two stages when split_row > 0: rows [0, split_row) are factored first (dgeqrt), then the
  /// rows below, which must be zero on the columns before split_col, are folded into R's trailing
  /// columns (LAPACK dtpqrt on [R22; B]). Requires split_row >= the column count.
  Eigen::Index split_row = 0, split_col = 0;
  Eigen::VectorXd tau;  ///< reflector scalars (first stage)
  Eigen::MatrixXd T1;   ///< block reflector factors of the first stage (dgeqrt)
  Eigen::MatrixXd T;    ///< block reflector factors of the second stage
  std::vector<double> work;
  /// Factors qr in place. false: fewer rows than columns, or R has a zero or non-finite diagonal.
  bool factor();
  /// Q' v (v: A's row count); its first n entries pair with R's rows.
  Eigen::VectorXd apply_qt(const Eigen::VectorXd& v) const;
  Eigen::VectorXd apply_q(const Eigen::VectorXd& v) const;  ///< Q v, the inverse of apply_qt
  /// R as a view (read with triangularView<Upper>).
  auto R() const { return qr.topRows(qr.cols()); }

 private:
  bool staged() const { return split_row > 0 && split_col < qr.cols(); }
  // The second stage's Q' (transpose) or Q on the trailing entries [a; b] of a vector.
  void apply_second(bool transpose, Eigen::VectorXd* v) const;
};

}  // namespace filtersynth::synthesis::internal
