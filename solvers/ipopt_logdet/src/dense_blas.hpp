#pragma once
// The two dense kernels whose size grows with the number of variables (m^2 N^2 / 2 for the Gram
// Schur complement, m^3 / 3 for its Cholesky factor), done by the system BLAS and LAPACK. On
// Debian these resolve to OpenBLAS (scripts/setup.sh installs it; CSDP runs on the same library),
// which picks its kernels for the CPU at run time; Eigen's are fixed at compile time for the
// portable x86-64 baseline (SSE2), 3-5x slower on these sizes (docs/solver.md, "Limits").

#include <Eigen/Dense>

namespace filtersynth::synthesis::internal {

/// A'A, both triangles filled (BLAS dsyrk on the lower one).
Eigen::MatrixXd gram(const Eigen::MatrixXd& A);

/// In place: the lower Cholesky factor L of a symmetric matrix (its lower triangle is read; LAPACK
/// dpotrf from order 1000, Eigen below, where OpenBLAS's threads cost more than they save), the
/// strict upper triangle zeroed. false: not positive definite to working accuracy; *A is then
/// unusable.
bool cholesky_lower(Eigen::MatrixXd* A);

/// Solves L L' y = b in place for the factor of cholesky_lower (LAPACK dpotrs).
void cholesky_solve(const Eigen::MatrixXd& L, Eigen::VectorXd* b);

}  // namespace filtersynth::synthesis::internal
