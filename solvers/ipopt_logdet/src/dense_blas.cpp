#include "dense_blas.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

extern "C" {
// Fortran BLAS / LAPACK, reference interfaces.
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* beta, double* c, const int* ldc);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a,
            const int* lda, double* x, const int* incx);
void dgeqrt_(const int* m, const int* n, const int* nb, double* a, const int* lda, double* t,
             const int* ldt, double* work, int* info);
void dtpqrt_(const int* m, const int* n, const int* l, const int* nb, double* a, const int* lda,
             double* b, const int* ldb, double* t, const int* ldt, double* work, int* info);
void dtpmqrt_(const char* side, const char* trans, const int* m, const int* n, const int* k,
              const int* l, const int* nb, const double* v, const int* ldv, const double* t,
              const int* ldt, double* a, const int* lda, double* b, const int* ldb, double* work,
              int* info);
}

namespace filtersynth::synthesis::internal {
namespace {
// Below this order Eigen's LLT: OpenBLAS's threads cost more than they save on small factors,
// and the barrier path's hand-overs factor many (the INS LMI, m = 277: 3.3 s with dpotrf, 2.4 s
// with Eigen; thm1_n24, m = 1021, and n32 are faster with dpotrf).
constexpr int kBlasCholeskyMin = 1000;
// Workspaces from this size (one huge page) on get huge-page advice (resize_workspace). It was
// 8 MB until stop 26, just above thm1_n24's 1021 x 1021 matrices (8.3e6 bytes < 8 MiB), which then
// took 4 KB pages; the huge page size of x86-64.
constexpr size_t kHugePageWorkspace = size_t(2) << 20;
constexpr uintptr_t kHugePage = uintptr_t(2) << 20;
// Block sizes of the QR stages' block reflectors (dgeqrt's and dtpqrt's NB).
constexpr int kFirstStageBlock = 128;
constexpr int kSecondStageBlock = 64;
}  // namespace

void resize_workspace(Eigen::MatrixXd* M, Eigen::Index rows, Eigen::Index cols) {
  if (M->rows() == rows && M->cols() == cols) return;
  M->resize(rows, cols);
  const size_t bytes = size_t(rows) * size_t(cols) * sizeof(double);
  if (bytes < kHugePageWorkspace) return;
  // The advice covers every huge page the allocation touches: the range may reach into a
  // neighbour's memory or past the mapping (then madvise applies it to what is mapped and reports
  // ENOMEM), which is harmless for advice. Until stop 26 only the whole huge pages inside the
  // allocation were advised, which left up to 4 MB of each workspace on 4 KB pages. A huge page
  // that already holds a touched 4 KB page (malloc's chunk header) still takes 4 KB pages.
  const uintptr_t start = reinterpret_cast<uintptr_t>(M->data());
  const uintptr_t begin = start & ~(kHugePage - 1);
  const uintptr_t end = (start + bytes + kHugePage - 1) & ~(kHugePage - 1);
  // Advice only: a kernel without transparent huge pages refuses it, and nothing changes.
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

void gram(const Eigen::MatrixXd& A, Eigen::MatrixXd* C) {
  const int n = int(A.cols()), k = int(A.rows()), lda = std::max(1, k), ldc = std::max(1, n);
  const double one = 1.0, zero = 0.0;
  const char uplo = 'L', trans = 'T';
  resize_workspace(C, n, n);
  if (n > 0 && k > 0) {
    dsyrk_(&uplo, &trans, &n, &k, &one, A.data(), &lda, &zero, C->data(), &ldc);
  } else {
    C->setZero();
  }
  C->triangularView<Eigen::StrictlyUpper>() = C->transpose();
}

bool cholesky_lower(Eigen::MatrixXd* A) {
  const int n = int(A->rows()), lda = std::max(1, n);
  if (n < kBlasCholeskyMin) {
    if (Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>(*A).info() != Eigen::Success) return false;
  } else {
    int info = 0;
    const char uplo = 'L';
    dpotrf_(&uplo, &n, A->data(), &lda, &info);
    if (info != 0) return false;
  }
  A->triangularView<Eigen::StrictlyUpper>().setZero();
  return true;
}

// Two triangular solves (BLAS dtrsv), not LAPACK dpotrs: for one right-hand side OpenBLAS's
// dpotrs goes through its blocked dtrsm, which packs L on every call; dtrsv reads L once and is 4x
// faster at m = 1021 and 1809 (0.55 -> 0.14 ms, 1.85 -> 0.43 ms; docs/solver.md, "Limits", stop
// 27). The main iteration's refinement solves with the same factor many times per iteration.
void cholesky_solve(const Eigen::MatrixXd& L, Eigen::VectorXd* b) {
  const int n = int(L.rows()), lda = std::max(1, n), inc = 1;
  const char uplo = 'L', unit = 'N', plain = 'N', transposed = 'T';
  if (n == 0) return;
  dtrsv_(&uplo, &plain, &unit, &n, L.data(), &lda, b->data(), &inc);
  dtrsv_(&uplo, &transposed, &unit, &n, L.data(), &lda, b->data(), &inc);
}

bool Householder::factor() {
  const int m = int(qr.rows()), n = int(qr.cols()), lda = std::max(1, m);
  if (m < n || (split_row > 0 && split_row < n)) return false;
  tau.resize(n);
  if (n == 0) return true;
  const int m1 = staged() ? int(split_row) : m;
  int info = 0;
  // dgeqrt's recursive panels (dgeqrt3) instead of dgeqrf's level-2 ones: 10-15 % on the
  // Theorem-1 factors. Its reflectors are dgeqrf's; each tau is a diagonal entry of T.
  const int nb1 = std::min(kFirstStageBlock, n);
  T1.resize(nb1, n);
  work.resize(static_cast<size_t>(nb1) * static_cast<size_t>(n));
  dgeqrt_(&m1, &n, &nb1, qr.data(), &lda, T1.data(), &nb1, work.data(), &info);
  if (info != 0) return false;
  for (int k = 0; k < n; ++k) tau[k] = T1(k % nb1, k);
  if (staged()) {
    // [R22; B]: R's trailing k x k triangle and the later rows' trailing columns, in place.
    const int s = int(split_col), k = n - s, m2 = m - m1, l = 0;
    const int nb = std::min(kSecondStageBlock, k);
    T.resize(nb, k);
    std::vector<double> w(static_cast<size_t>(nb) * static_cast<size_t>(k));
    dtpqrt_(&m2, &k, &l, &nb, &qr(s, s), &lda, &qr(m1, s), &lda, T.data(), &nb, w.data(), &info);
    if (info != 0) return false;
  }
  const Eigen::VectorXd d = qr.topRows(n).diagonal().cwiseAbs();
  return d.minCoeff() > 0.0 && std::isfinite(d.maxCoeff());
}

// The reflectors applied by Eigen, single-threaded: at these sizes OpenBLAS's dormqr on one vector
// spends more on thread hand-offs than on arithmetic. Q' = Q2' Q1': the first stage acts on the
// first split_row entries, the second on entries [split_col, n) and [split_row, m).
Eigen::VectorXd Householder::apply_qt(const Eigen::VectorXd& v) const {
  if (!staged())
    return Eigen::HouseholderSequence<Eigen::MatrixXd, Eigen::VectorXd>(qr, tau).adjoint() * v;
  Eigen::VectorXd out = v;
  const auto Q1 = Eigen::householderSequence(qr.topRows(split_row), tau);
  out.head(split_row) = Q1.adjoint() * v.head(split_row);
  apply_second(true, &out);
  return out;
}

Eigen::VectorXd Householder::apply_q(const Eigen::VectorXd& v) const {
  if (!staged()) return Eigen::HouseholderSequence<Eigen::MatrixXd, Eigen::VectorXd>(qr, tau) * v;
  Eigen::VectorXd out = v;
  apply_second(false, &out);
  const auto Q1 = Eigen::householderSequence(qr.topRows(split_row), tau);
  out.head(split_row) = Q1 * Eigen::VectorXd(out.head(split_row));
  return out;
}

void Householder::apply_second(bool transpose, Eigen::VectorXd* v) const {
  const int m = int(qr.rows()), n = int(qr.cols()), lda = std::max(1, m);
  const int s = int(split_col), k = n - s, m1 = int(split_row), m2 = m - m1;
  const int nb = int(T.rows()), one = 1, l = 0;
  if (k == 0 || m2 == 0) return;
  Eigen::VectorXd a = v->segment(s, k), b = v->tail(m2);
  std::vector<double> w(static_cast<size_t>(nb));
  int info = 0;
  const char side = 'L', trans = transpose ? 'T' : 'N';
  dtpmqrt_(&side, &trans, &m2, &one, &k, &l, &nb, &qr(m1, s), &lda, T.data(), &nb, a.data(), &k,
           b.data(), &m2, w.data(), &info);
  v->segment(s, k) = a;
  v->tail(m2) = b;
}

}  // namespace filtersynth::synthesis::internal
