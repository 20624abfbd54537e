#include "barrier.hpp"

#include "dense_blas.hpp"

#include "filtersynth/lmi/jacobi.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace filtersynth::synthesis::internal {

// S = -F(x) for one large sparse block, factorised by CHOLMOD (supernodal LL'). The symbolic
// analysis (fill-reducing ordering, supernodes) is done once, in the constructor, on the union
// pattern of F0 and all F_i; each evaluation refills the values and refactorises numerically.
class CholmodBlock {
 public:
  CholmodBlock(int N, const std::vector<std::pair<int, int>>& upper_pattern) : N_(N) {
    cholmod_start(&c_);
    c_.supernodal = CHOLMOD_SUPERNODAL;
    c_.final_asis = 1;
    c_.print = 0;
    // Column-compressed upper triangle, rows sorted within each column.
    std::vector<std::pair<int, int>> pat = upper_pattern;
    for (int a = 0; a < N; ++a) pat.emplace_back(a, a);
    std::sort(pat.begin(), pat.end(), [](auto x, auto y) {
      return x.second != y.second ? x.second < y.second : x.first < y.first;
    });
    pat.erase(std::unique(pat.begin(), pat.end()), pat.end());
    A_ = cholmod_allocate_sparse(N, N, pat.size(), 1, 1, 1, CHOLMOD_REAL, &c_);
    auto* Ap = static_cast<int*>(A_->p);
    auto* Ai = static_cast<int*>(A_->i);
    std::fill(Ap, Ap + N + 1, 0);
    for (size_t k = 0; k < pat.size(); ++k) {
      Ai[k] = pat[k].first;
      ++Ap[pat[k].second + 1];
    }
    for (int j = 0; j < N; ++j) Ap[j + 1] += Ap[j];
    pattern_ = std::move(pat);
    L_ = cholmod_analyze(A_, &c_);
    if (!L_ || c_.status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD analysis failed");
  }
  ~CholmodBlock() {
    if (L_) cholmod_free_factor(&L_, &c_);
    if (A_) cholmod_free_sparse(&A_, &c_);
    cholmod_finish(&c_);
  }
  CholmodBlock(const CholmodBlock&) = delete;
  CholmodBlock& operator=(const CholmodBlock&) = delete;

  /// Position of upper entry (r, c) in the value array.
  int position(int r, int c) const {
    auto it = std::lower_bound(
        pattern_.begin(), pattern_.end(), std::make_pair(r, c), [](auto x, auto y) {
          return x.second != y.second ? x.second < y.second : x.first < y.first;
        });
    return int(it - pattern_.begin());
  }
  double* values() { return static_cast<double*>(A_->x); }
  size_t nnz() const { return pattern_.size(); }

  /// Numeric factorisation of the current values; false if not positive definite.
  bool factor(double* logdet) {
    c_.status = CHOLMOD_OK;
    cholmod_factorize(A_, L_, &c_);
    if (c_.status != CHOLMOD_OK || L_->minor < L_->n) return false;
    double ld = 0.0;
    const auto* super = static_cast<const int*>(L_->super);
    const auto* pi = static_cast<const int*>(L_->pi);
    const auto* px = static_cast<const int*>(L_->px);
    const auto* Lx = static_cast<const double*>(L_->x);
    for (size_t s = 0; s < L_->nsuper; ++s) {
      const int k1 = super[s], k2 = super[s + 1], nsrow = pi[s + 1] - pi[s];
      for (int j = 0; j < k2 - k1; ++j) {
        const double d = Lx[px[s] + j + size_t(j) * nsrow];
        if (!(d > 0.0)) return false;
        ld += 2.0 * std::log(d);
      }
    }
    *logdet = ld;
    return true;
  }

  /// Dense inverse of the factorised matrix.
  void inverse(Eigen::MatrixXd& Z) {
    cholmod_dense* I = cholmod_eye(N_, N_, CHOLMOD_REAL, &c_);
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, L_, I, &c_);
    Z = Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(X->x), N_, N_);
    cholmod_free_dense(&X, &c_);
    cholmod_free_dense(&I, &c_);
  }

 private:
  int N_;
  cholmod_common c_{};
  cholmod_sparse* A_ = nullptr;
  cholmod_factor* L_ = nullptr;
  std::vector<std::pair<int, int>> pattern_;
};

namespace {
inline double mult(int r, int c) {
  return r == c ? 1.0 : 2.0;
}
// Union-pattern density and size (packed entries x variables) of blocks using add_hessian_gemm.
constexpr double kGemmDensity = 0.5;
constexpr double kGemmEntries = 2e7;
}  // namespace

LogDetBarrier::LogDetBarrier(const SdpProblem& p, const BarrierOptions& options)
    : m_(p.num_variables()), theta_(options.radius > 0.0 ? 1 : 0), radius_(options.radius) {
  // Blocks are built in place: Eigen's LLT members warn (falsely) when moved uninitialised.
  blocks_ = std::vector<Block>(p.blocks.size());
  for (size_t jb = 0; jb < p.blocks.size(); ++jb) {
    const SdpBlock& sb = p.blocks[jb];
    Block& b = blocks_[jb];
    b.N = sb.size;
    b.diagonal = sb.diagonal;
    theta_ += sb.size;
    // Column i of sb.data is F_i; gather entries by variable.
    for (int i = 0; i < m_; ++i) {
      if (sb.data.col(i).nonZeros() == 0) continue;
      b.vars.push_back(i);
      b.start.push_back(int(b.entries.size()));
      for (Eigen::SparseMatrix<double>::InnerIterator it(sb.data, i); it; ++it) {
        const auto [r, c] = SdpBlock::unpack_index(it.row());
        b.entries.push_back({r, c, it.value()});
      }
    }
    b.start.push_back(int(b.entries.size()));
    const int nv = int(b.vars.size());
    b.norms.assign(size_t(nv), 0.0);
    for (int l = 0; l < nv; ++l) {
      for (int e = b.start[l]; e < b.start[l + 1]; ++e)
        b.norms[size_t(l)] +=
            mult(b.entries[e].r, b.entries[e].c) * b.entries[e].v * b.entries[e].v;
      b.norms[size_t(l)] = std::sqrt(b.norms[size_t(l)]);
    }
    if (b.diagonal) {
      b.f0 = Eigen::VectorXd::Zero(b.N);
      for (Eigen::SparseMatrix<double>::InnerIterator it(sb.data, m_); it; ++it) {
        b.f0[SdpBlock::unpack_index(it.row()).first] = it.value();
      }
    } else {
      b.F0 = sb.coefficient(m_);
      std::vector<std::pair<int, int>> pattern;
      for (const auto& e : b.entries) pattern.emplace_back(e.r, e.c);
      for (Eigen::SparseMatrix<double>::InnerIterator it(sb.data, m_); it; ++it)
        pattern.push_back(SdpBlock::unpack_index(it.row()));
      std::sort(pattern.begin(), pattern.end());
      pattern.erase(std::unique(pattern.begin(), pattern.end()), pattern.end());
      const double density = double(pattern.size()) / (0.5 * double(b.N) * (b.N + 1));
      if (b.N >= options.sparse_threshold && density <= options.sparse_density) {
        b.sparse = std::make_unique<CholmodBlock>(b.N, pattern);
      }
      // Hessian plan (see the header).
      b.touched.resize(nv);
      std::vector<long> nnz(nv);
      for (int l = 0; l < nv; ++l) {
        auto& t = b.touched[l];
        for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
          t.push_back(b.entries[e].r);
          t.push_back(b.entries[e].c);
        }
        std::sort(t.begin(), t.end());
        t.erase(std::unique(t.begin(), t.end()), t.end());
        nnz[l] = b.start[l + 1] - b.start[l];
      }
      b.hub_forms.resize(size_t(nv));
      for (int l = 0; l < nv; ++l) {
        const Entry* first = b.entries.data() + b.start[l];
        const int max_hubs = std::max(1, int(b.touched[size_t(l)].size()) / 2);
        b.hub_forms[size_t(l)].build(first, b.entries.data() + b.start[l + 1], max_hubs);
      }
      b.order.resize(nv);
      std::iota(b.order.begin(), b.order.end(), 0);
      std::stable_sort(b.order.begin(), b.order.end(),
                       [&](int x, int y) { return nnz[x] > nnz[y]; });
      double rest = 0.0;
      for (int l = 0; l < nv; ++l) rest += double(nnz[l]);
      b.dense_formula.resize(nv);
      for (int pos = 0; pos < nv; ++pos) {
        const int l = b.order[pos];
        const double k = double(b.touched[l].size());
        const double cost_dense = b.N * k * k + double(b.N) * b.N * k + rest;
        const double cost_sparse = 4.0 * double(nnz[l]) * rest;
        b.dense_formula[pos] = cost_dense < cost_sparse;
        rest -= double(nnz[l]);
      }
      // The matrix-product form pays off when the coefficient matrices are dense (random dense
      // SDPs: 60 x 60 blocks, 200 variables) and fits in kGemmEntries doubles.
      const double packed = 0.5 * double(b.N) * (b.N + 1);
      const bool all_dense = std::all_of(b.dense_formula.begin(), b.dense_formula.end(),
                                         [](char d) { return d != 0; });
      if (!b.sparse && nv > 0 && all_dense && density >= kGemmDensity &&
          packed * nv <= kGemmEntries) {
        b.gemm = true;
        b.Fp = Eigen::MatrixXd::Zero(Eigen::Index(packed), nv);
        for (int l = 0; l < nv; ++l)
          for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
            const Entry& en = b.entries[e];
            b.Fp(SdpBlock::packed_index(en.r, en.c), l) += mult(en.r, en.c) * en.v;
          }
      }
    }
  }
}

LogDetBarrier::~LogDetBarrier() = default;

int LogDetBarrier::dense_formula_count(int j) const {
  const auto& f = blocks_[size_t(j)].dense_formula;
  return int(std::count(f.begin(), f.end(), char(1)));
}

int LogDetBarrier::hub_form_count(int j) const {
  const auto& h = blocks_[size_t(j)].hub_forms;
  return int(std::count_if(h.begin(), h.end(), [](const HubForm& f) { return !f.hubs.empty(); }));
}

int LogDetBarrier::num_sparse_blocks() const {
  int n = 0;
  for (const auto& b : blocks_) n += b.sparse ? 1 : 0;
  return n;
}

bool LogDetBarrier::factor(Block& b, const Eigen::VectorXd& x, double* logdet) {
  if (b.diagonal) {
    b.s = -b.f0;
    for (size_t l = 0; l < b.vars.size(); ++l) {
      const double xi = x[b.vars[l]];
      if (xi == 0.0) continue;
      for (int e = b.start[l]; e < b.start[l + 1]; ++e) b.s[b.entries[e].r] -= xi * b.entries[e].v;
    }
    double ld = 0.0;
    for (int a = 0; a < b.N; ++a) {
      if (!(b.s[a] > 0.0)) return false;
      ld += std::log(b.s[a]);
    }
    *logdet = ld;
    return true;
  }
  if (b.sparse) {
    double* v = b.sparse->values();
    std::fill(v, v + b.sparse->nnz(), 0.0);
    for (int c = 0; c < b.N; ++c)
      for (int r = 0; r <= c; ++r)
        if (b.F0(r, c) != 0.0) v[b.sparse->position(r, c)] -= b.F0(r, c);
    for (size_t l = 0; l < b.vars.size(); ++l) {
      const double xi = x[b.vars[l]];
      if (xi == 0.0) continue;
      for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
        v[b.sparse->position(b.entries[e].r, b.entries[e].c)] -= xi * b.entries[e].v;
      }
    }
    return b.sparse->factor(logdet);
  }
  b.S = -b.F0;
  for (size_t l = 0; l < b.vars.size(); ++l) {
    const double xi = x[b.vars[l]];
    if (xi == 0.0) continue;
    for (int e = b.start[l]; e < b.start[l + 1]; ++e)
      b.S(b.entries[e].r, b.entries[e].c) -= xi * b.entries[e].v;
  }
  b.llt.compute(b.S);
  if (b.llt.info() != Eigen::Success) return false;
  const auto d = b.llt.matrixLLT().diagonal();
  double ld = 0.0;
  for (int a = 0; a < b.N; ++a) {
    if (!(d[a] > 0.0) || !std::isfinite(d[a])) return false;
    ld += 2.0 * std::log(d[a]);
  }
  *logdet = ld;
  return true;
}

void LogDetBarrier::inverse(Block& b) {
  if (b.diagonal) return;
  if (b.sparse) {
    b.sparse->inverse(b.Z);
  } else {
    b.Z = b.llt.solve(Eigen::MatrixXd::Identity(b.N, b.N));
  }
}

bool LogDetBarrier::value(const Eigen::VectorXd& x, double* phi) {
  double total = 0.0;
  last_x_ = x;
  last_ok_ = false;
  have_inverse_ = false;
  if (!x.allFinite()) return false;
  if (radius_ > 0.0) {
    const double slack = radius_ * radius_ - x.squaredNorm();
    if (!(slack > 0.0)) return false;
    total -= std::log(slack);
  }
  for (auto& b : blocks_) {
    double ld = 0.0;
    if (!factor(b, x, &ld)) return false;
    total -= ld;
  }
  last_ok_ = true;
  *phi = total;
  return true;
}

bool LogDetBarrier::derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* grad,
                                Eigen::MatrixXd* hess) {
  if (!(last_ok_ && x.size() == last_x_.size() && x == last_x_)) {
    double phi = 0.0;
    if (!value(x, &phi)) return false;
  }
  if (!have_inverse_) {
    for (auto& b : blocks_) inverse(b);
    have_inverse_ = true;
  }
  grad->setZero(m_);
  for (const auto& b : blocks_) {
    for (size_t l = 0; l < b.vars.size(); ++l) {
      double g = 0.0;
      for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
        const Entry& en = b.entries[e];
        g += b.diagonal ? en.v / b.s[en.r] : mult(en.r, en.c) * b.Z(en.r, en.c) * en.v;
      }
      (*grad)[b.vars[l]] += g;
    }
  }
  const double slack = radius_ > 0.0 ? radius_ * radius_ - x.squaredNorm() : 0.0;
  if (radius_ > 0.0) *grad += (2.0 / slack) * x;
  if (hess) {
    hess->setZero(m_, m_);
    for (const auto& b : blocks_) {
      if (b.diagonal) {
        add_hessian(b, b.Z, b.s.cwiseInverse(), *hess);
      } else {
        add_hessian(b, b.Z, Eigen::VectorXd(), *hess);
      }
    }
    if (radius_ > 0.0) {
      // psi = -log(R^2 - |x|^2): Hessian 2 I / s + 4 x x' / s^2 (lower triangle here).
      hess->diagonal().array() += 2.0 / slack;
      hess->triangularView<Eigen::Lower>() += (4.0 / (slack * slack)) * x * x.transpose();
    }
    hess->triangularView<Eigen::StrictlyUpper>() =
        hess->transpose();  // disjoint triangles: no aliasing
  }
  return true;
}

namespace {
// H_{gi, k} += <W, F_k> = tr(Z F_l Z F_k) for the variables k from position pos on in b.order, W
// = Z F_l Z (the dense formula of add_hessian).
template <typename Block, typename Add>
void add_pairings_with(const Block& b, int pos, const Eigen::MatrixXd& W, int gi, Add& add) {
  for (size_t pos2 = size_t(pos); pos2 < b.vars.size(); ++pos2) {
    const int l2 = b.order[pos2];
    double v = 0.0;
    for (int e = b.start[size_t(l2)]; e < b.start[size_t(l2) + 1]; ++e) {
      const auto& en = b.entries[size_t(e)];
      v += mult(en.r, en.c) * W(en.r, en.c) * en.v;
    }
    add(gi, b.vars[size_t(l2)], v);
  }
}
}  // namespace

// Lower triangle of H += [tr(F_i Z F_k Z)]; diagonal blocks use z (Z = diag(z)). The W = Z F_i Z
// formula goes through F_i's hub form where it has one (hub_form.hpp: thm1_n24 and n32 11-13 %
// faster with gram_column's, docs/solver.md, "Limits", stop 27).
void LogDetBarrier::add_hessian(const Block& b, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                                Eigen::MatrixXd& H) const {
  const int nv = int(b.vars.size());
  auto add = [&H](int gi, int gj, double v) {
    if (gi >= gj)
      H(gi, gj) += v;
    else
      H(gj, gi) += v;
  };
  if (b.diagonal) {
    // Row-wise: H += A' diag(z^2) A with z = 1/s.
    std::vector<std::vector<std::pair<int, double>>> rows(b.N);
    for (int l = 0; l < nv; ++l)
      for (int e = b.start[l]; e < b.start[l + 1]; ++e)
        rows[b.entries[e].r].emplace_back(b.vars[l], b.entries[e].v);
    for (int a = 0; a < b.N; ++a) {
      const double z2 = z[a] * z[a];
      const auto& row = rows[a];
      for (size_t i = 0; i < row.size(); ++i)
        for (size_t j = 0; j <= i; ++j)
          add(row[i].first, row[j].first, z2 * row[i].second * row[j].second);
    }
    return;
  }
  if (b.gemm) {
    add_hessian_gemm(b, Z, H);
    return;
  }
  const int N = b.N;
  // One thread: the OpenMP team this loop ran on until stop 26 spin-waited after its region and
  // took the second core from OpenBLAS's threads in the Cholesky factorisation that follows
  // (thm1_n24: 9 % of the solve, the gain of OMP_WAIT_POLICY=passive), and std::threads of the
  // call, joined at its end, measured the same as one thread (thm1_n16..n32,
  // random_sdp_200_60, the INS sweep; docs/solver.md, "Limits", stop 26).
  Eigen::MatrixXd Zc, Fsub, T, W, U;
  std::vector<int> where(N, -1);
  for (int pos = 0; pos < nv; ++pos) {
    const int l = b.order[pos];
    const int gi = b.vars[l];
    const HubForm& hub = b.hub_forms[size_t(l)];
    if (b.dense_formula[pos] && !hub.hubs.empty()) {
      hub.congruence(Z, &U, &W);  // Z F_l Z
      add_pairings_with(b, pos, W, gi, add);
    } else if (b.dense_formula[pos]) {
      const auto& idx = b.touched[l];
      const int k = int(idx.size());
      Zc.resize(N, k);
      for (int q = 0; q < k; ++q) {
        Zc.col(q) = Z.col(idx[q]);
        where[idx[q]] = q;
      }
      Fsub.setZero(k, k);
      for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
        const Entry& en = b.entries[e];
        Fsub(where[en.r], where[en.c]) += en.v;
        if (en.r != en.c) Fsub(where[en.c], where[en.r]) += en.v;
      }
      for (int q = 0; q < k; ++q) where[idx[q]] = -1;
      T.noalias() = Zc * Fsub;
      W.noalias() = T * Zc.transpose();
      add_pairings_with(b, pos, W, gi, add);
    } else {
      for (int pos2 = pos; pos2 < nv; ++pos2) {
        const int l2 = b.order[pos2];
        double v = 0.0;
        for (int e1 = b.start[l]; e1 < b.start[l + 1]; ++e1) {
          const Entry& p = b.entries[e1];
          const double k1 = p.r == p.c ? 0.5 : 1.0;
          for (int e2 = b.start[l2]; e2 < b.start[l2 + 1]; ++e2) {
            const Entry& q = b.entries[e2];
            const double k2 = q.r == q.c ? 0.5 : 1.0;
            v +=
                2.0 * k1 * k2 * p.v * q.v * (Z(p.c, q.r) * Z(p.r, q.c) + Z(p.c, q.c) * Z(p.r, q.r));
          }
        }
        add(gi, b.vars[l2], v);
      }
    }
  }
}

// H_ik += tr(Z F_i Z F_k) = <packed(Z F_i Z), Fp_k> for all pairs at once (lower triangle of H).
void LogDetBarrier::add_hessian_gemm(const Block& b, const Eigen::MatrixXd& Z,
                                     Eigen::MatrixXd& H) const {
  const int nv = int(b.vars.size()), N = b.N;
  Eigen::MatrixXd& Wp = b.Wp;
  Wp.resize(b.Fp.rows(), nv);
  Eigen::MatrixXd F(N, N), T(N, N), W(N, N);
  for (int l = 0; l < nv; ++l) {
    F.setZero();
    for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
      const Entry& en = b.entries[e];
      F(en.r, en.c) += en.v;
      if (en.r != en.c) F(en.c, en.r) += en.v;
    }
    T.noalias() = Z * F;
    W.noalias() = T * Z;
    for (int c = 0; c < N; ++c)
      for (int r = 0; r <= c; ++r) Wp(SdpBlock::packed_index(r, c), l) = W(r, c);
  }
  const Eigen::MatrixXd Hb = Wp.transpose() * b.Fp;
  for (int l = 0; l < nv; ++l)
    for (int l2 = 0; l2 < nv; ++l2) {
      const int gi = b.vars[l], gj = b.vars[l2];
      if (gi > gj || (gi == gj && l <= l2)) H(gi, gj) += 0.5 * (Hb(l, l2) + Hb(l2, l));
    }
}

// sum_i |x_i| ||F_i||_F: the size of the terms that cancel in F(x).
double LogDetBarrier::magnitude(const Block& b, const Eigen::VectorXd& x) const {
  double m = 0.0;
  for (size_t l = 0; l < b.vars.size(); ++l) m += std::abs(x[b.vars[l]]) * b.norms[l];
  return m;
}

bool LogDetBarrier::dual_gap(const Eigen::VectorXd& c, const Eigen::VectorXd& dx, double t,
                             double* gap, double* residual, double* floor,
                             std::vector<Eigen::MatrixXd>* dual) {
  if (dual) dual->clear();
  Eigen::VectorXd res = c;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m_);  // absolute pairings, for the floor
  double fl = 0.0;
  double ys = 0.0;  // sum_j tr(Y_j S_j) * t
  bool psd = true;
  for (int j = 0; j < num_blocks(); ++j) {
    const Block& b = blocks_[size_t(j)];
    const Eigen::MatrixXd dF = apply(j, dx);
    Eigen::MatrixXd Y;
    if (b.diagonal) {
      const Eigen::ArrayXd z = b.s.array().inverse();
      Y = ((z + z * z * dF.col(0).array()) / t).matrix();
      psd = psd && (Y.array() >= 0.0).all();
      ys += double(b.N) + (dF.col(0).array() / b.s.array()).sum();
    } else {
      Y = b.Z + b.Z * dF * b.Z;
      Y = ((0.5 / t) * (Y + Y.transpose())).eval();  // eval(): Y appears on both sides
      psd = psd && Eigen::LLT<Eigen::MatrixXd>(Y).info() == Eigen::Success;
      ys += double(b.N) + (b.Z.array() * dF.array()).sum();
    }
    fl += absolute_pairings(j, Y, &w);
    if (!b.diagonal) fl += inverse_rounding(j, Y);
    add_adjoint(j, Y, &res);
    if (dual) dual->push_back(std::move(Y));
  }
  *residual = res.norm();
  // min over ||x|| <= R of r'x is -R ||r||: the price of the ball.
  *gap = ys / t + last_x_.dot(res) + (radius_ > 0.0 ? radius_ * *residual : 0.0);
  // tr(Y S) (F(x) and Z = S^-1 rounded) and x'r (|x|'w each); R ||r||, whose entries' errors
  // add up like a random walk (docs/solver.md, "Dual bound").
  const double eps = std::numeric_limits<double>::epsilon();
  *floor = eps * (double(theta_) * (fl + 2.0 * last_x_.cwiseAbs().dot(w)) +
                  std::sqrt(double(theta_)) * radius_ * w.norm());
  return psd;
}

Eigen::MatrixXd LogDetBarrier::apply(int j, const Eigen::VectorXd& d) const {
  const Block& b = blocks_[size_t(j)];
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(b.N, b.diagonal ? 1 : b.N);
  for (size_t l = 0; l < b.vars.size(); ++l) {
    const double di = d[b.vars[l]];
    if (di == 0.0) continue;
    for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
      const Entry& en = b.entries[e];
      if (b.diagonal) {
        D(en.r, 0) += di * en.v;
      } else {
        D(en.r, en.c) += di * en.v;
        if (en.r != en.c) D(en.c, en.r) += di * en.v;
      }
    }
  }
  return D;
}

Eigen::MatrixXd LogDetBarrier::slack(int j, const Eigen::VectorXd& x) const {
  const Block& b = blocks_[size_t(j)];
  Eigen::MatrixXd S = apply(j, x);
  if (b.diagonal) {
    S.col(0) += b.f0;
  } else {
    S += b.F0;
  }
  return -S;
}

// out_i += <Y, F_i> over block b's variables, or <|Y|, |F_i|> with Absolute (the same sums over
// the stored upper triangle, off-diagonal entries twice).
template <bool Absolute>
void LogDetBarrier::add_pairings(const Block& b, const Eigen::MatrixXd& Y,
                                 Eigen::VectorXd* out) const {
  for (size_t l = 0; l < b.vars.size(); ++l) {
    double v = 0.0;
    for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
      const Entry& en = b.entries[e];
      const double term = (b.diagonal ? Y(en.r, 0) : Y(en.r, en.c)) * en.v;
      v += (b.diagonal ? 1.0 : mult(en.r, en.c)) * (Absolute ? std::abs(term) : term);
    }
    (*out)[b.vars[l]] += v;
  }
}

namespace {
// A sum carried as value + error term by error-free transformations: TwoSum (Knuth) for each
// addition, TwoProduct through fma for each product (Dot2, Ogita, Rump & Oishi 2005).
struct CompensatedSum {
  double sum = 0.0, err = 0.0, abs = 0.0;  // abs: sum of |terms|, for the error bound
  int terms = 0;
  void add(double a) {
    const double t = sum + a, bp = t - sum;
    err += (sum - (t - bp)) + (a - bp);
    sum = t;
    abs += std::abs(a);
    ++terms;
  }
  void add_product(double a, double b) {
    const double p = a * b;
    err += std::fma(a, b, -p);
    add(p);
  }
  double value() const { return sum + err; }
  // |value() - exact| <= eps |value()| + 2 gamma_n^2 abs (Dot2's bound, with room for the final
  // rounding of sum + err).
  double error() const {
    const double eps = std::numeric_limits<double>::epsilon();
    const double g = terms * eps / (1.0 - terms * eps);
    return eps * std::abs(value()) + 2.0 * g * g * abs;
  }
};
}  // namespace

LogDetBarrier::AccurateDual LogDetBarrier::accurate_dual(
    const Eigen::VectorXd& c, const Eigen::VectorXd& shift,
    const std::vector<Eigen::MatrixXd>& Y) const {
  std::vector<CompensatedSum> r(static_cast<size_t>(m_));
  for (int i = 0; i < m_; ++i) {
    r[size_t(i)].add(c[i]);
    if (shift.size() == m_) r[size_t(i)].add(-shift[i]);
  }
  CompensatedSum t;
  for (size_t j = 0; j < blocks_.size(); ++j) {
    const Block& b = blocks_[j];
    const Eigen::MatrixXd& Yj = Y[j];
    for (size_t l = 0; l < b.vars.size(); ++l) {
      CompensatedSum& ri = r[size_t(b.vars[l])];
      for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
        const Entry& en = b.entries[size_t(e)];
        // mult is 1 or 2: the product stays exact.
        ri.add_product(b.diagonal ? Yj(en.r, 0) : mult(en.r, en.c) * Yj(en.r, en.c), en.v);
      }
    }
    if (b.diagonal) {
      for (int k = 0; k < b.N; ++k)
        if (b.f0[k] != 0.0) t.add_product(b.f0[k], Yj(k, 0));
    } else {
      for (int cc = 0; cc < b.N; ++cc)
        for (int rr = 0; rr <= cc; ++rr)
          if (b.F0(rr, cc) != 0.0) t.add_product(mult(rr, cc) * b.F0(rr, cc), Yj(rr, cc));
    }
  }
  AccurateDual out;
  out.r.resize(m_);
  double err2 = 0.0;
  for (int i = 0; i < m_; ++i) {
    out.r[i] = r[size_t(i)].value();
    err2 += r[size_t(i)].error() * r[size_t(i)].error();
  }
  const double eps = std::numeric_limits<double>::epsilon();
  out.r_error = std::sqrt(err2) + (m_ + 1) * eps * out.r.norm();  // ||.|| rounded too
  out.f0_pairing = t.value();
  out.f0_error = t.error();
  return out;
}

void LogDetBarrier::add_adjoint(int j, const Eigen::MatrixXd& Y, Eigen::VectorXd* out) const {
  add_pairings<false>(blocks_[size_t(j)], Y, out);
}

Eigen::VectorXd LogDetBarrier::coefficient_norms(int j) const {
  const Block& b = blocks_[size_t(j)];
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m_ + 1);
  for (size_t l = 0; l < b.vars.size(); ++l) out[b.vars[l]] = b.norms[l];
  out[m_] = b.diagonal ? b.f0.norm() : b.F0.norm();
  return out;
}

double LogDetBarrier::block_scale(int j, const Eigen::VectorXd& x) const {
  const Block& b = blocks_[size_t(j)];
  return (b.diagonal ? b.f0.norm() : b.F0.norm()) + magnitude(b, x);
}

// The entrywise pairings of |Y| with |F_j0| (returned) and with every |F_ji| (added to (*w)[i]).
// Each entry of F_j(x) errs by a small multiple of eps times the same entry of
// |F_j0| + sum |x_i| |F_ji|, so tr(Y S_j) computed from the rounded S_j errs by eps times
// <|Y|, |F_j0|> + sum_i |x_i| w_i at most, and the i-th entry of the rounded adjoint A_j^*(Y) by
// eps w_i. By Cauchy-Schwarz these sums are at most ||Y||_F times ||F_j0||_F, ||F_ji||_F (the
// floor used before stop 19); unlike those products they are invariant under a diagonal
// congruence of the block, and they ignore the size of Y where F_j has no entry.
double LogDetBarrier::absolute_pairings(int j, const Eigen::MatrixXd& Y, Eigen::VectorXd* w) const {
  const Block& b = blocks_[size_t(j)];
  add_pairings<true>(b, Y, w);
  return b.diagonal ? b.f0.cwiseAbs().dot(Y.col(0).cwiseAbs())
                    : (b.F0.cwiseAbs().array() * Y.cwiseAbs().array()).sum();
}

// sum_kl |Y_kl| sqrt(S_kk S_ll). dual_gap takes tr(Y S) as (N + tr(Z dF)) / t, which holds for
// Z = S^-1 exactly; the computed Z is the inverse of S + dS with |dS| <= c N eps |L| |L'| (the
// Cholesky factor's backward error), and (|L| |L'|)_kl <= sqrt(S_kk S_ll) by Cauchy-Schwarz on the
// rows of L, so N eps times this bounds the rounding of that identity. It is invariant under a
// diagonal congruence of the block, like absolute_pairings.
double LogDetBarrier::inverse_rounding(int j, const Eigen::MatrixXd& Y) const {
  const Eigen::VectorXd s = slack(j, last_x_).diagonal().cwiseMax(0.0).cwiseSqrt();
  return s.dot(Y.cwiseAbs() * s);
}

void LogDetBarrier::scaled_hessian(const std::vector<Eigen::MatrixXd>& W,
                                   Eigen::MatrixXd* M) const {
  resize_workspace(M, m_, m_);
  M->setZero();
  for (size_t j = 0; j < blocks_.size(); ++j) {
    const Block& b = blocks_[j];
    if (b.diagonal) {
      add_hessian(b, Eigen::MatrixXd(), W[j].col(0), *M);
    } else {
      add_hessian(b, W[j], Eigen::VectorXd(), *M);
    }
  }
  M->triangularView<Eigen::StrictlyUpper>() = M->transpose();
}

Eigen::MatrixXd LogDetBarrier::frobenius_gram() const {
  Eigen::MatrixXd M;
  // Huge-page advice before the first touch, which comes in scattered order below (on thm1_n32
  // a third of the run's 4 KB page faults were here).
  resize_workspace(&M, m_, m_);
  M.setZero();
  for (const Block& b : blocks_) {
    // tr(F_l F_k) = sum over the stored upper triangle of mult(r, c) F_l(r, c) F_k(r, c): per
    // stored entry (r, c), every pair of variables with a coefficient there adds its product
    // (one factor carries mult, 1 or 2: exact), as the dense formulas sum. The entries are
    // grouped by position first; Eigen's sparse P'Q took 0.19 s of this on thm1_n32 for the
    // 59363 coefficients' 6.9e5 products.
    std::vector<std::vector<std::pair<int, double>>> at(size_t(gram_rows(b)));
    std::vector<double> weight(at.size(), 1.0);
    for (size_t l = 0; l < b.vars.size(); ++l)
      for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
        const Entry& en = b.entries[size_t(e)];
        const size_t row = b.diagonal ? size_t(en.r) : size_t(SdpBlock::packed_index(en.r, en.c));
        at[row].emplace_back(b.vars[l], en.v);
        if (!b.diagonal) weight[row] = mult(en.r, en.c);
      }
    for (size_t row = 0; row < at.size(); ++row)
      for (const auto& [k, vk] : at[row])
        for (const auto& [l, vl] : at[row]) M(l, k) += vl * (weight[row] * vk);
  }
  return M;
}

Eigen::Index LogDetBarrier::gram_rows(const Block& b) {
  return b.diagonal ? b.N : Eigen::Index(b.N) * (b.N + 1) / 2;
}

LogDetBarrier::GramWork::GramWork(const Block& b, const Eigen::MatrixXd& factor)
    : G(factor), pos(size_t(b.N), -1) {
  if (!b.diagonal) Gt = G.transpose();
}

// Column l of the Gram factor A of one block. Dense: vec(G' F_l G), packed upper triangle with the
// off-diagonal entries times sqrt(2), so that A'A sums tr(G'F_i G G'F_k G). Through F_l's hub
// form where it has one (hub_form.hpp), else as G(t,:)' (F_l G)(t,:) over the k rows in
// touched[l], 2 N^2 k flops instead of the N^3 of a dense product. pos maps a row to its place in
// t (-1 elsewhere) and is left as it was found. Diagonal: g^2 f_l, added to col (which starts at
// 0).
void LogDetBarrier::gram_column(const Block& b, int l, GramWork& w,
                                Eigen::Ref<Eigen::VectorXd> col) const {
  if (b.diagonal) {
    for (int e = b.start[size_t(l)]; e < b.start[size_t(l) + 1]; ++e) {
      const Entry& en = b.entries[size_t(e)];
      col[en.r] += w.G(en.r, 0) * w.G(en.r, 0) * en.v;
    }
    return;
  }
  const HubForm& hub = b.hub_forms[size_t(l)];
  if (!hub.hubs.empty()) {
    hub.congruence_packed(w.Gt, &w.U, col);
    return;
  }
  const std::vector<int>& t = b.touched[size_t(l)];
  const Eigen::Index k = Eigen::Index(t.size()), N = b.N;
  std::vector<int>& pos = w.pos;
  const Eigen::MatrixXd& G = w.G;
  for (Eigen::Index a = 0; a < k; ++a) pos[size_t(t[size_t(a)])] = int(a);
  Eigen::MatrixXd FG = Eigen::MatrixXd::Zero(k, N), Grows(k, N);  // (F G)(t,:), G(t,:)
  for (int e = b.start[size_t(l)]; e < b.start[size_t(l) + 1]; ++e) {
    const Entry& en = b.entries[size_t(e)];
    FG.row(pos[size_t(en.r)]) += en.v * G.row(en.c);
    if (en.r != en.c) FG.row(pos[size_t(en.c)]) += en.v * G.row(en.r);
  }
  for (Eigen::Index a = 0; a < k; ++a) {
    Grows.row(a) = G.row(t[size_t(a)]);
    pos[size_t(t[size_t(a)])] = -1;
  }
  const Eigen::MatrixXd T = Grows.transpose() * FG;
  Eigen::Index q = 0;
  for (Eigen::Index c = 0; c < N; ++c)
    for (Eigen::Index r = 0; r <= c; ++r, ++q)
      col[q] = r == c ? T(r, c) : std::sqrt(0.5) * (T(r, c) + T(c, r));
}

void LogDetBarrier::scaled_gram(const std::vector<Eigen::MatrixXd>& G, Eigen::MatrixXd* M) const {
  resize_workspace(M, m_, m_);
  M->setZero();
  for (size_t j = 0; j < blocks_.size(); ++j) {
    const Block& b = blocks_[j];
    const Eigen::Index nv = Eigen::Index(b.vars.size());
    if (nv == 0) continue;
    // Kept between calls: at n >= 24 the factor exceeds glibc's mmap threshold (32 MB), and a
    // fresh one per iteration cost 1 GB of page faults (2 s of system time) on thm1_n32.
    Eigen::MatrixXd& A = b.gram_factor;
    resize_workspace(&A, gram_rows(b), nv);
    A.setZero();
    GramWork w(b, G[j]);
    for (Eigen::Index l = 0; l < nv; ++l) gram_column(b, int(l), w, A.col(l));
    // The main iteration's dominant cost at n >= 16 (nv^2 N^2 / 2 flops): dense_blas.hpp.
    gram(A, &b.gram_matrix);
    const Eigen::MatrixXd& Mj = b.gram_matrix;
    for (Eigen::Index q = 0; q < nv; ++q)
      for (Eigen::Index p = 0; p < nv; ++p) (*M)(b.vars[size_t(p)], b.vars[size_t(q)]) += Mj(p, q);
  }
}

void LogDetBarrier::scaled_gram_factor(const std::vector<Eigen::MatrixXd>& G,
                                       const GramLayout& layout, Eigen::MatrixXd* A) const {
  Eigen::Index rows = 0;
  for (const Block& b : blocks_) rows += gram_rows(b);
  resize_workspace(A, rows, m_);
  A->setZero();
  Eigen::Index off = 0;
  for (const int j : layout.block_order) {
    const Block& b = blocks_[size_t(j)];
    GramWork w(b, G[size_t(j)]);
    for (size_t l = 0; l < b.vars.size(); ++l)
      gram_column(b, int(l), w,
                  A->col(layout.column[size_t(b.vars[l])]).segment(off, gram_rows(b)));
    off += gram_rows(b);
  }
}

LogDetBarrier::GramLayout LogDetBarrier::gram_layout() const {
  GramLayout out;
  const int nb = int(blocks_.size());
  for (int j = 0; j < nb; ++j) out.block_order.push_back(j);
  int first = 0;
  for (int j = 1; j < nb; ++j)
    if (gram_rows(blocks_[size_t(j)]) > gram_rows(blocks_[size_t(first)])) first = j;
  std::swap(out.block_order[0], out.block_order[size_t(first)]);
  std::vector<char> later(size_t(m_), 0);
  for (int j = 0; j < nb; ++j)
    if (j != first)
      for (const int v : blocks_[size_t(j)].vars) later[size_t(v)] = 1;
  out.column.assign(size_t(m_), 0);
  int next = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < m_; ++i)
      if (later[size_t(i)] == pass) out.column[size_t(i)] = next++;
  const Eigen::Index lead = std::count(later.begin(), later.end(), 0);
  // One stage when the first block alone cannot carry R, or when nothing would be saved.
  if (gram_rows(blocks_[size_t(first)]) >= m_ && lead > 0 && nb > 1) {
    out.split_row = gram_rows(blocks_[size_t(first)]);
    out.split_col = lead;
  }
  return out;
}

double LogDetBarrier::ray_max_eigenvalue(const Eigen::VectorXd& d) const {
  // lambda_max(sum_i d_i F_ji) over blocks, in units of its rounding level 64 eps sum_i |d_i|
  // ||F_ji||: a value <= 1 means sum_i d_i F_ji <= 0 to working accuracy.
  double worst = -1e300;
  for (const auto& b : blocks_) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(b.N, b.N);
    double scale = 0.0;
    for (size_t l = 0; l < b.vars.size(); ++l) {
      const double di = d[b.vars[l]];
      double norm = 0.0;
      for (int e = b.start[l]; e < b.start[l + 1]; ++e) {
        const Entry& en = b.entries[e];
        D(en.r, en.c) += di * en.v;
        if (en.r != en.c) D(en.c, en.r) += di * en.v;
        norm += mult(en.r, en.c) * en.v * en.v;
      }
      scale += std::abs(di) * std::sqrt(norm);
    }
    if (scale == 0.0) continue;
    const double lmax =
        b.diagonal ? D.diagonal().maxCoeff()
                   : Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D, Eigen::EigenvaluesOnly)
                         .eigenvalues()
                         .maxCoeff();
    worst =
        std::max(worst, lmax / (kRoundingFactor * std::numeric_limits<double>::epsilon() * scale));
  }
  return worst;
}

}  // namespace filtersynth::synthesis::internal
