#include "csdp_interface.hpp"

extern "C" {
#include <csdp/declarations.h>
}

#include <chrono>
#include <cstdlib>
#include <new>

namespace filtersynth::synthesis::internal {
namespace {

using Clock = std::chrono::steady_clock;

// What user_exit() reports to and asks of the solve running on this thread.
struct Monitor {
  const blockrec* iterate_x = nullptr;  // X.blocks of sdp()'s own iterate (not the affine trial)
  Clock::time_point start;
  double time_limit = 0.0;
  int iterations = 0;
  bool timed_out = false;
  std::vector<CsdpIterate> iterates;
  std::vector<Eigen::VectorXd> y;  // the iterate's y, one per iteration
};
thread_local Monitor* active_monitor = nullptr;

template <class T>
T* csdp_alloc(size_t count) {
  // CSDP frees with free(): its memory comes from calloc. Zeroed, so partly built data frees
  // cleanly.
  void* p = std::calloc(count, sizeof(T));
  if (!p) throw std::bad_alloc();
  return static_cast<T*>(p);
}

// CSDP's problem data and its solution (X, y, Z), freed by free_prob() on every path.
struct CsdpProblem {
  int n = 0, k = 0;
  blockmatrix C{0, nullptr};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
  blockmatrix X{0, nullptr}, Z{0, nullptr};
  double* y = nullptr;
  CsdpProblem() = default;
  CsdpProblem(const CsdpProblem&) = delete;
  CsdpProblem& operator=(const CsdpProblem&) = delete;
  ~CsdpProblem() { free_prob(n, k, C, a, constraints, X, y, Z); }
};

// A block goes to CSDP as DIAG when it is flagged diagonal or all of its data lies on the
// diagonal (CSDP's own reader does the same for such "hidden LP blocks").
bool is_diagonal(const SdpBlock& b) {
  if (b.diagonal || b.size == 1) return true;
  for (int col = 0; col < b.data.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, col); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      if (r != c && it.value() != 0.0) return false;
    }
  }
  return true;
}

// C = F_0 blockwise (dense, 1-based, Fortran order as CSDP stores it).
void build_c(const SdpProblem& p, CsdpProblem* q) {
  const int nb = int(p.blocks.size());
  q->C.blocks = csdp_alloc<blockrec>(size_t(nb) + 1);
  q->C.nblocks = nb;
  for (int j = 0; j < nb; ++j) {
    const SdpBlock& b = p.blocks[size_t(j)];
    blockrec& rec = q->C.blocks[j + 1];
    rec.blocksize = b.size;
    rec.blockcategory = is_diagonal(b) ? DIAG : MATRIX;
    q->n += b.size;
    const bool diag = rec.blockcategory == DIAG;
    double* data = diag ? csdp_alloc<double>(size_t(b.size) + 1)
                        : csdp_alloc<double>(size_t(b.size) * size_t(b.size));
    rec.data.vec = data;
    for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, p.num_variables()); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      if (diag) {
        data[r + 1] = it.value();
      } else {
        data[ijtok(r + 1, c + 1, b.size)] = it.value();
        data[ijtok(c + 1, r + 1, b.size)] = it.value();
      }
    }
  }
}

// a = c and A_t = -F_i for the t-th kept variable i: one sparse block per block that depends on
// x_i, upper triangle (i <= j), 1-based, in increasing block order.
void build_constraints(const SdpProblem& p, const std::vector<int>& kept, CsdpProblem* q) {
  q->k = int(kept.size());
  q->a = csdp_alloc<double>(kept.size() + 1);
  q->constraints = csdp_alloc<constraintmatrix>(kept.size() + 1);
  for (int t = 1; t <= q->k; ++t) {
    const int i = kept[size_t(t - 1)];
    q->a[t] = p.c[i];
    sparseblock** tail = &q->constraints[t].blocks;
    for (size_t j = 0; j < p.blocks.size(); ++j) {
      const SdpBlock& b = p.blocks[j];
      int count = 0;
      for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, i); it; ++it)
        count += it.value() != 0.0;
      if (count == 0) continue;
      sparseblock* sb = csdp_alloc<sparseblock>(1);
      *tail = sb;  // linked in first, so free_prob() frees it if an allocation below fails
      tail = &sb->next;
      sb->entries = csdp_alloc<double>(size_t(count) + 1);
      sb->iindices = csdp_alloc<int>(size_t(count) + 1);
      sb->jindices = csdp_alloc<int>(size_t(count) + 1);
      sb->numentries = count;
      sb->blocknum = int(j) + 1;
      sb->blocksize = b.size;
      sb->constraintnum = t;
      int e = 0;
      for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, i); it; ++it) {
        if (it.value() == 0.0) continue;
        const auto [r, c] = SdpBlock::unpack_index(it.row());
        ++e;
        sb->iindices[e] = r + 1;
        sb->jindices[e] = c + 1;
        sb->entries[e] = -it.value();
      }
    }
  }
}

// The storage sdp() works in (what easy_sdp() allocates), freed on every path.
struct Workspace {
  blockmatrix work1{0, nullptr}, work2{0, nullptr}, work3{0, nullptr}, Zi{0, nullptr},
      dZ{0, nullptr}, dX{0, nullptr};
  blockmatrix bestx{0, nullptr}, bestz{0, nullptr}, cholxinv{0, nullptr}, cholzinv{0, nullptr};
  std::vector<std::vector<double>> workvec;  // workvec1..8, then diagO
  std::vector<double> rhs, dy, dy1, Fp, besty, O;
  std::vector<sparseblock*> byblocks;
  constraintmatrix fill{nullptr};

  Workspace(const CsdpProblem& q)
      : workvec(9, std::vector<double>(size_t(std::max(q.n, q.k)) + 1)) {
    for (blockmatrix* m : {&work1, &work2, &work3, &Zi, &dZ, &dX}) alloc_mat(q.C, m);
    for (blockmatrix* m : {&bestx, &bestz, &cholxinv, &cholzinv}) alloc_mat_packed(q.C, m);
    for (std::vector<double>* v : {&rhs, &dy, &dy1, &Fp, &besty}) v->assign(size_t(q.k) + 1, 0.0);
    const size_t ldam = size_t(q.k % 2 == 0 ? q.k + 1 : q.k);  // as easy_sdp: odd, for the cache
    O.assign(ldam * ldam, 0.0);
    byblocks.assign(size_t(q.C.nblocks) + 1, nullptr);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  ~Workspace() {
    for (blockmatrix m : {work1, work2, work3, Zi, dZ, dX})
      if (m.blocks) free_mat(m);
    for (blockmatrix m : {bestx, bestz, cholxinv, cholzinv})
      if (m.blocks) free_mat_packed(m);
    for (sparseblock* p = fill.blocks; p;) {
      sparseblock* next = p->next;
      std::free(p->entries);
      std::free(p->iindices);
      std::free(p->jindices);
      std::free(p);
      p = next;
    }
  }
};

// The set-up easy_sdp() does before sdp(): CSDP's sparsity heuristic per constraint block
// (the 0.125 is CSDP's hand-tuned constant), the links between blocks of equal block number in
// constraint order, the fill pattern and sorted entries. easy_sdp()'s input checks, which call
// exit(), are not needed: the data is built valid by construction.
void prepare(CsdpProblem& q, Workspace& w) {
  std::vector<sparseblock*> last(size_t(q.C.nblocks) + 1, nullptr);
  for (int i = 1; i <= q.k; ++i) {
    for (sparseblock* p = q.constraints[i].blocks; p; p = p->next) {
      const double ne = p->numentries, bs = p->blocksize;
      const bool dense =
          1.0 * q.k * q.k * ne * ne > 0.125 * (1.0 * q.k * bs * bs * bs) && p->numentries > 5;
      p->issparse = q.C.blocks[p->blocknum].blockcategory == DIAG || !dense;
      p->nextbyblock = nullptr;
      sparseblock*& tail = last[size_t(p->blocknum)];
      if (tail)
        tail->nextbyblock = p;
      else
        w.byblocks[size_t(p->blocknum)] = p;
      tail = p;
    }
  }
  makefill(q.k, q.C, q.constraints, &w.fill, w.work1, 0);
  sort_entries(q.k, q.C, q.constraints);
}

paramstruc to_params(const CsdpSolver::Options& o) {
  paramstruc s{};
  s.axtol = o.axtol;
  s.atytol = o.atytol;
  s.objtol = o.objtol;
  s.pinftol = o.pinftol;
  s.dinftol = o.dinftol;
  s.maxiter = o.max_iterations;
  s.minstepfrac = o.minstepfrac;
  s.maxstepfrac = o.maxstepfrac;
  s.minstepp = o.minstepp;
  s.minstepd = o.minstepd;
  s.usexzgap = o.usexzgap ? 1 : 0;
  s.tweakgap = o.tweakgap ? 1 : 0;
  s.affine = o.affine ? 1 : 0;
  s.perturbobj = o.perturbobj;
  s.fastmode = o.fastmode ? 1 : 0;
  return s;
}

Eigen::MatrixXd to_dense(const blockrec& b) {
  const int n = b.blocksize;
  if (b.blockcategory == DIAG)
    return Eigen::Map<const Eigen::VectorXd>(b.data.vec + 1, n).asDiagonal();
  return Eigen::Map<const Eigen::MatrixXd>(b.data.mat, n, n);
}

// Clears active_monitor however sdp() is left.
struct MonitorScope {
  explicit MonitorScope(Monitor* m) { active_monitor = m; }
  MonitorScope(const MonitorScope&) = delete;
  MonitorScope& operator=(const MonitorScope&) = delete;
  ~MonitorScope() { active_monitor = nullptr; }
};

}  // namespace

CsdpRun run_csdp(const SdpProblem& p, const std::vector<int>& kept,
                 const CsdpSolver::Options& options, double time_limit) {
  CsdpProblem q;
  build_c(p, &q);
  build_constraints(p, kept, &q);
  initsoln(q.n, q.k, q.C, q.a, q.constraints, &q.X, &q.y, &q.Z);
  Workspace w(q);
  prepare(q, w);
  Monitor monitor;
  monitor.iterate_x = q.X.blocks;
  monitor.start = Clock::now();
  monitor.time_limit = time_limit;
  CsdpRun run;
  {
    MonitorScope scope(&monitor);
    std::vector<std::vector<double>>& v = w.workvec;
    run.return_code =
        sdp(q.n, q.k, q.C, q.a, p.c0, q.constraints, w.byblocks.data(), w.fill, q.X, q.y, q.Z,
            w.cholxinv, w.cholzinv, &run.primal_objective, &run.dual_objective, w.work1, w.work2,
            w.work3, v[0].data(), v[1].data(), v[2].data(), v[3].data(), v[4].data(), v[5].data(),
            v[6].data(), v[7].data(), v[8].data(), w.bestx, w.besty.data(), w.bestz, w.Zi,
            w.O.data(), w.rhs.data(), w.dZ, w.dX, w.dy.data(), w.dy1.data(), w.Fp.data(),
            options.print_level, to_params(options));
  }
  run.iterations = monitor.iterations;
  run.timed_out = monitor.timed_out;
  run.iterates = std::move(monitor.iterates);
  run.iterate_y = std::move(monitor.y);
  run.y = Eigen::Map<const Eigen::VectorXd>(q.y + 1, q.k);
  for (int j = 1; j <= q.C.nblocks; ++j) {
    run.X.push_back(to_dense(q.X.blocks[j]));
    run.Z.push_back(to_dense(q.Z.blocks[j]));
  }
  return run;
}

}  // namespace filtersynth::synthesis::internal

// CSDP's per-iteration hook (csdpuser.pdf, "The User Exit Routine"), replacing the library's
// default, which returns 0. Returning 1 makes sdp() stop with code 10. Outside run_csdp() no
// monitor is active and the default behaviour is kept.
extern "C" int user_exit(int n, int k, struct blockmatrix C, double* a, double dobj, double pobj,
                         double constant_offset, struct constraintmatrix* constraints,
                         struct blockmatrix X, double* y, struct blockmatrix Z,
                         struct paramstruc params) {
  static_cast<void>(n), static_cast<void>(C), static_cast<void>(a);
  static_cast<void>(constant_offset), static_cast<void>(constraints), static_cast<void>(y),
      static_cast<void>(Z);
  static_cast<void>(params);
  using filtersynth::synthesis::internal::active_monitor;
  auto* m = active_monitor;
  if (!m || X.blocks != m->iterate_x) return 0;  // not ours, or the trial point of an affine step
  ++m->iterations;
  m->iterates.push_back({pobj, dobj});
  m->y.emplace_back(Eigen::Map<const Eigen::VectorXd>(y + 1, k));
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - m->start).count();
  if (elapsed > m->time_limit) {
    m->timed_out = true;
    return 1;
  }
  return 0;
}
