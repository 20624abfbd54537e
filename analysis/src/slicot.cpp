#include "filtersynth/analysis/slicot.hpp"

#include "detail.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <vector>

// The Fortran ABI of Debian's libslicot (gfortran): trailing underscore, every argument by
// pointer, arrays column-major (Eigen's default), INTEGER and LOGICAL as int, and one hidden
// CHARACTER length per character argument, passed by value after the others. The argument lists
// are those of the SLICOT documentation (AB13DD, SB03MD, SB02OD, TB01ID; unchanged from SLICOT 5.0,
// the version Debian packages, to the reference repository's).
namespace {
using FortranLength = std::size_t;
}  // namespace

extern "C" {
void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd, const int* n,
             const int* m, const int* p, double* fpeak, double* a, const int* lda, double* e,
             const int* lde, double* b, const int* ldb, double* c, const int* ldc, double* d,
             const int* ldd, double* gpeak, const double* tol, int* iwork, double* dwork,
             const int* ldwork, std::complex<double>* cwork, const int* lcwork, int* info,
             FortranLength, FortranLength, FortranLength, FortranLength);
void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n,
             double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
             double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
             double* dwork, const int* ldwork, int* info, FortranLength, FortranLength,
             FortranLength, FortranLength);
void tb01id_(const char* job, const int* n, const int* m, const int* p, double* maxred, double* a,
             const int* lda, double* b, const int* ldb, double* c, const int* ldc, double* scale,
             int* info, FortranLength);
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             double* a, const int* lda, double* b, const int* ldb, double* q, const int* ldq,
             double* r, const int* ldr, double* l, const int* ldl, double* rcond, double* x,
             const int* ldx, double* alfar, double* alfai, double* beta, double* s, const int* lds,
             double* t, const int* ldt, double* u, const int* ldu, const double* tol, int* iwork,
             double* dwork, const int* ldwork, int* bwork, int* info, FortranLength, FortranLength,
             FortranLength, FortranLength, FortranLength, FortranLength);
}

namespace filtersynth::synthesis::slicot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int to_int(Eigen::Index k) {
  if (k < 0 || k > INT_MAX / 64) throw std::invalid_argument("SLICOT: dimension out of range");
  return int(k);
}

// A zero-padded copy of M with at least one row and column, so that an empty matrix never
// reaches Fortran as a null pointer; its rows() is the leading dimension.
Matrix padded(const Matrix& M, Eigen::Index rows, Eigen::Index cols) {
  Matrix out = Matrix::Zero(std::max<Eigen::Index>(1, rows), std::max<Eigen::Index>(1, cols));
  out.topLeftCorner(M.rows(), M.cols()) = M;
  return out;
}

void require_square(const char* what, const Matrix& M, Eigen::Index n) {
  if (M.rows() != n || M.cols() != n)
    throw std::invalid_argument(std::string(what) + " must be " + std::to_string(n) + "x" +
                                std::to_string(n) + ", got " + std::to_string(M.rows()) + "x" +
                                std::to_string(M.cols()));
  if (!M.allFinite()) throw std::invalid_argument(std::string(what) + ": NaN or Inf entry");
}

std::string illegal_argument(int info) {
  return "argument " + std::to_string(-info) + " had an illegal value (a bug in the wrapper)";
}

std::string ab13dd_meaning(int info) {
  switch (info) {
    case 1:
      return "the matrix E is (numerically) singular";
    case 2:
      return "the QR or QZ algorithm for the eigenvalues did not converge";
    case 3:
      return "the SVD algorithm for the singular values did not converge";
    case 4:
      return "the tolerance is too small: no convergence in 30 iterations";
    default:
      return info < 0 ? illegal_argument(info) : "unknown INFO";
  }
}

std::string sb03md_meaning(int info, int n) {
  if (info < 0) return illegal_argument(info);
  if (info == n + 1)
    return "A and -A' have common or very close eigenvalues (the solution is not unique; "
           "SLICOT used perturbed values)";
  return "the QR algorithm (DGEES) failed to compute all eigenvalues of A";
}

std::string sb02od_meaning(int info) {
  switch (info) {
    case 1:
      return "the extended matrix pencil is singular, possibly due to rounding errors";
    case 2:
      return "the QZ (or QR) algorithm failed";
    case 3:
      return "reordering of the generalized eigenvalues failed";
    case 4:
      return "after reordering, rounding changed some complex eigenvalues so that the leading "
             "ones no longer satisfy the stability condition (no stabilising solution?)";
    case 5:
      return "the computed dimension of the solution does not equal N (no stabilising "
             "solution: an unstabilisable or undetectable mode on the stability boundary?)";
    case 6:
      return "a singular matrix was encountered while computing X";
    default:
      return info < 0 ? illegal_argument(info) : "unknown INFO";
  }
}

// One SB03MD solve (DICO = 'C', JOB = 'X', FACT = 'N'): trana 'N' solves A'X + XA = C, 'T'
// solves AX + XA' = C (C symmetric). Returns X (already divided by SLICOT's overflow scale), the
// eigenvalues of A and INFO (0, or n + 1: solved with perturbed values); any other INFO throws.
struct LyapunovSolve {
  Matrix X;
  Vector wr;
  int info = 0;
};

LyapunovSolve sb03md(const Matrix& A, const Matrix& C, char trana) {
  const int n = to_int(A.rows());
  if (n == 0) return LyapunovSolve{Matrix(0, 0), Vector(0), 0};
  Matrix a = A, u(n, n), x = 0.5 * (C + C.transpose());
  double scale = 1.0, sep = 0.0, ferr = 0.0;
  Vector wr(n), wi(n);
  const int ldwork = std::max(1, n * n + 3 * n);  // documented minimum max(n^2, 3n), and more
  std::vector<double> dwork(static_cast<size_t>(ldwork));
  int iwork = 0, info = 0;  // IWORK is not referenced for JOB = 'X'
  sb03md_("C", "X", "N", &trana, &n, a.data(), &n, u.data(), &n, x.data(), &n, &scale, &sep, &ferr,
          wr.data(), wi.data(), &iwork, dwork.data(), &ldwork, &info, 1, 1, 1, 1);
  if (info != 0 && info != n + 1) throw SlicotError("SB03MD", info, sb03md_meaning(info, n));
  return LyapunovSolve{0.5 * (x + x.transpose()) / scale, wr, info};
}

// Balances (A, B, C) in place by TB01ID (JOB = 'A'): A <- D^-1 A D, B <- D^-1 B, C <- C D with D
// diagonal (powers of the radix, so exact). The Gramian certificates are invariant under it; it
// matters for error systems in the solver's scaled units (measured on the INS design: J2 by
// SB03MD 4e-8 off a long-double solve unbalanced, 4e-13 balanced).
void balance(Matrix& A, Matrix& B, Matrix& C) {
  const int n = to_int(A.rows()), m = to_int(B.cols()), p = to_int(C.rows());
  if (n == 0) return;
  Matrix b = padded(B, n, m), c = padded(C, p, n);
  const int ldc = int(c.rows());
  double maxred = 0.0;  // 10, SLICOT's default
  Vector scale(n);
  int info = 0;
  tb01id_("A", &n, &m, &p, &maxred, A.data(), &n, b.data(), &n, c.data(), &ldc, scale.data(), &info,
          1);
  if (info != 0) throw SlicotError("TB01ID", info, illegal_argument(info));
  B = b.topLeftCorner(n, m), C = c.topLeftCorner(p, n);
}

// The Gramian of a Lyapunov solve as a certificate: +inf unless A is Hurwitz and SB03MD solved
// without perturbing (INFO = n + 1 means eigenvalues of A and -A' (nearly) coincide, i.e. A is
// numerically on the imaginary axis).
bool gramian_finite(const LyapunovSolve& s, Eigen::Index n) {
  return s.info != int(n) + 1 && detail::hurwitz(s.wr.cast<std::complex<double>>());
}

// SB02OD (JOBB = 'B', FACT = 'N', UPLO = 'U', JOBL = 'Z', SORT = 'S') for dico 'C' or 'D'.
Matrix sb02od(char dico, const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  const char* name = dico == 'D' ? "slicot::dare" : "slicot::care";
  const int n = to_int(A.rows()), m = to_int(B.cols());
  require_square((std::string(name) + ": A").c_str(), A, n);
  require_square((std::string(name) + ": Q").c_str(), Q, n);
  require_square((std::string(name) + ": R").c_str(), R, m);
  if (B.rows() != n || !B.allFinite())
    throw std::invalid_argument(std::string(name) + ": B must be " + std::to_string(n) +
                                " x m with finite entries");
  if (n == 0) return Matrix(0, 0);
  Matrix a = A, b = padded(B, n, m), q = 0.5 * (Q + Q.transpose());
  Matrix r = padded(0.5 * (R + R.transpose()), m, m);
  const int p = 1, ldr = int(r.rows()), ldl = 1, ldsu = 2 * n + m, ldu = 2 * n;
  double l = 0.0, rcond = 0.0, tol = 0.0;  // L is not referenced for JOBL = 'Z'; TOL 0: eps
  Matrix x(n, n), s(ldsu, 2 * n + m), t(ldsu, 2 * n), u(ldu, 2 * n);
  Vector alfar(2 * n), alfai(2 * n), beta(2 * n);
  std::vector<int> iwork(static_cast<size_t>(std::max({1, m, 2 * n}))),
      bwork(static_cast<size_t>(2 * n));
  const int ldwork = std::max({7 * (2 * n + 1) + 16, 16 * n, 2 * n + m, 3 * m}) + 8 * ldsu;
  std::vector<double> dwork(static_cast<size_t>(ldwork));
  int info = 0;
  sb02od_(&dico, "B", "N", "U", "Z", "S", &n, &m, &p, a.data(), &n, b.data(), &n, q.data(), &n,
          r.data(), &ldr, &l, &ldl, &rcond, x.data(), &n, alfar.data(), alfai.data(), beta.data(),
          s.data(), &ldsu, t.data(), &ldsu, u.data(), &ldu, &tol, iwork.data(), dwork.data(),
          &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  if (info != 0) throw SlicotError("SB02OD", info, sb02od_meaning(info));
  return 0.5 * (x + x.transpose());
}

}  // namespace

SlicotError::SlicotError(const std::string& routine, int info, const std::string& meaning)
    : std::runtime_error("SLICOT " + routine + " failed (INFO = " + std::to_string(info) + ")" +
                         (meaning.empty() ? "" : ": " + meaning)),
      routine_(routine),
      info_(info) {}

HinfNorm hinf_norm(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double tol) {
  detail::check_system(A, B, C, D);
  if (!(tol >= 0.0 && tol < 1.0))
    throw std::invalid_argument("slicot::hinf_norm: tol must be in [0, 1)");
  HinfNorm out;
  const Eigen::VectorXcd lam = detail::poles(A);
  if (!detail::hurwitz(lam)) {
    out.stable = false, out.value = out.lower = out.upper = kInf;
    return out;
  }
  const int n = to_int(A.rows()), m = to_int(B.cols()), p = to_int(C.rows());
  if (m == 0 || p == 0) {
    out.value = out.lower = out.upper = 0.0;
    return out;
  }
  Matrix a = padded(A, n, n), b = padded(B, n, m), c = padded(C, p, n), d = padded(D, p, m);
  const int lda = int(a.rows()), ldc = int(c.rows()), lde = 1;
  const int mn = std::min(p, m), mx = std::max(p, m);
  // SLICOT's "easily computable upper bound" of LDWORK and the minimum LCWORK (AB13DD docs).
  const int ldwork = std::max(
      1, 15 * n * n + p * p + m * m + (6 * n + 3) * (p + m) + 4 * p * m + n * m + 22 * n + 7 * mn);
  const int lcwork = std::max(1, (n + m) * (n + p) + 2 * mn + mx);
  std::vector<int> iwork(static_cast<size_t>(std::max(1, n)));
  std::vector<double> dwork(static_cast<size_t>(ldwork));
  std::vector<std::complex<double>> cwork(static_cast<size_t>(lcwork));
  // The initial peak estimate: the best of a coarse grid (10 per decade over the poles' range).
  // AB13DD's own start (D, w = 0 and the poles) can leave gamma at (1 + tol) ||D||, where its
  // Hamiltonian is nearly singular: Debian's SLICOT 5.0 then returned ||D|| for a MIMO system
  // whose peak was 8 % higher (found by the cross-check in tests/slicot_test.cpp).
  double fpeak[2] = {0.0, 1.0}, gpeak[2] = {0.0, 0.0}, e = 0.0, best = -1.0;
  if (n > 0) {
    for (double w : detail::guard_frequencies(lam, 10)) {
      const double g = detail::sigma_max(frequency_response(A, B, C, D, w));
      if (g > best) best = g, fpeak[0] = w;
    }
  }
  const char* jobd = D.isZero(0.0) ? "Z" : "D";
  int info = 0;
  ab13dd_("C", "I", "S", jobd, &n, &m, &p, fpeak, a.data(), &lda, &e, &lde, b.data(), &lda,
          c.data(), &ldc, d.data(), &ldc, gpeak, &tol, iwork.data(), dwork.data(), &ldwork,
          cwork.data(), &lcwork, &info, 1, 1, 1, 1);
  if (info != 0) throw SlicotError("AB13DD", info, ab13dd_meaning(info));
  out.value = gpeak[1] > 0 ? gpeak[0] : kInf;
  out.peak_frequency = fpeak[1] > 0 ? fpeak[0] : kInf;
  out.lower = out.value, out.upper = (1.0 + tol) * out.value;
  return out;
}

Matrix lyapunov(const Matrix& A, const Matrix& Q) {
  require_square("slicot::lyapunov: A", A, A.rows());
  require_square("slicot::lyapunov: Q", Q, A.rows());
  const LyapunovSolve s = sb03md(A, -Q, 'N');
  if (s.info != 0) throw SlicotError("SB03MD", s.info, sb03md_meaning(s.info, int(A.rows())));
  return s.X;
}

double guaranteed_cost(const Matrix& A, const Matrix& C2, const Vector& x0) {
  const auto n = A.rows();
  if (A.cols() != n || C2.cols() != n || x0.size() != n)
    throw std::invalid_argument(
        "slicot::guaranteed_cost: A must be n x n, C2 k x n and x0 of length n");
  Matrix a = A, x = x0, c = C2;  // x0 balanced as a column of B: D^-1 x0
  balance(a, x, c);
  const LyapunovSolve s = sb03md(a, -(c.transpose() * c), 'N');
  return gramian_finite(s, n) ? x.col(0).dot(s.X * x.col(0)) : kInf;
}

double h2_norm_squared(const Matrix& A, const Matrix& B, const Matrix& C) {
  const auto n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n)
    throw std::invalid_argument("slicot::h2_norm_squared: A must be n x n, B n x m and C p x n");
  Matrix a = A, b = B, c = C;
  balance(a, b, c);
  const LyapunovSolve s = sb03md(a, -(b * b.transpose()), 'T');
  return gramian_finite(s, n) ? (c * s.X * c.transpose()).trace() : kInf;
}

Matrix dare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  return sb02od('D', A, B, Q, R);
}

Matrix care(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  return sb02od('C', A, B, Q, R);
}

}  // namespace filtersynth::synthesis::slicot
