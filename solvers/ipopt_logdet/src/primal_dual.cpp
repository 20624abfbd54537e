#include "primal_dual.hpp"

#include "dense_blas.hpp"

#include "filtersynth/lmi/jacobi.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace filtersynth::synthesis::internal {
namespace {

using Clock = std::chrono::steady_clock;
using Blocks = std::vector<Eigen::MatrixXd>;
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrtHalf = std::sqrt(0.5);
// Fraction of the distance to the boundary a step may cover. Measured on thm1_n4..n16 (gap at the
// stall) and the shared set: 0.98 stalls earliest on Theorem-1 LMIs; 0.7-0.8 stall later but end
// the region/H2 tests within rounding of their boundary optima (independent check fails). SDPT3's
// adaptive rule 0.9 + 0.09 min(alpha_P, alpha_D) was measured at stop 22 (docs/solver.md,
// "Limits"): 1-3 iterations fewer on the Theorem-1 family, but 14 of the 300 INS sweep points (3 at
// 0.9) then stall after a step to 0.98 of the boundary leaves the iterate badly centred.
constexpr double kStepFraction = 0.9;
// Gap reductions smaller than this factor over kStallWindow iterations count as a stall.
constexpr double kStallFactor = 0.5;
constexpr int kStallWindow = 4;
// A dual step below kCollapsedDualStep has collapsed: Y, hence every later certificate, barely
// moves. On degenerate LMIs (no dual interior) it collapses once the Newton system's rounding
// reaches the face Y must vanish on; after kCollapsedSteps such steps in a row without a better
// gap no Theorem-1 instance raised its bound again (one collapsed step may recover: thm1_n16;
// docs/solver.md "Limits").
constexpr double kCollapsedDualStep = 1e-2;
constexpr int kCollapsedSteps = 2;
// The dual equation's defect after refinement, relative to ||r_D||, above which the normal
// equations (Cholesky of the formed M = A'A: the dual equation to eps cond(A)^2) hand over to the
// QR factor of the Gram factor A (eps cond(A)) for the rest of the run. On the Theorem-1 family
// the defect grows from 1e-2 to 4e2 ||r_D|| over the three iterations before the dual step
// collapses (mu 1e-6 .. 1e-7); with QR from there mu reaches 1e-12 (docs/solver.md, "Limits").
constexpr double kQrSwitchDefect = 0.05;
// Early iterations form M entry-wise, M_ik = sum_j tr(F_ji W_j F_jk W_j) (SDPA's formulas,
// LogDetBarrier::scaled_hessian), which uses the coefficients' sparsity: on thm1_n32 it costs
// 0.04 s against the Gram form's 0.18 s. It sums terms over W's whole range, so it loses accuracy
// first; the run goes over to the Gram form for good once Cholesky needs more than kStaticDelta
// or the refined dual-equation defect exceeds kEntrywiseDefect ||r_D||. Measured on the
// Theorem-1 family (docs/solver.md, "Limits", stop 19): with 1e-3 the switch came at mu of about
// 1e-6 and the runs ended with larger certified gaps (7 of 15 solved, against 8 for the Gram form
// throughout); with 1e-9 it comes after 7-8 iterations, with 9 of 15 solved, 10-15 % faster.
// At stop 22 the 1e-9 switch was seen to be set off by the defect's own rounding floor (the Gram
// form's refined defect at the same iterate is the same: thm1_n32, iterations 5-9, 1.4e-11 against
// 1.8e-11 of ||r_D|| = 6.5e-3); switching only at 1e-6 (at the first regularised Cholesky factor,
// thm1_n32: iteration 10 instead of 7) saved 5-10 % at n = 24, 32 but solved 7 of 15, not 9.
// Endgames that start from a barrier centre (small mu) use the Gram form throughout.
constexpr double kEntrywiseDefect = 1e-9;
// A defect that asks for the QR finish has ended the entry-wise M too (scale() tries it first).
static_assert(kEntrywiseDefect < kQrSwitchDefect);
// Past the gap target, an iteration counts as still converging when it cut the gap at least by
// this factor (Endgame::finished).
constexpr double kSharpenFall = 0.5;
// Below this smallest eig(Y S) / mu the corrector aims at a point nearer the central path.
constexpr double kPoorCentrality = 1e-2;
constexpr double kRecentre = 0.5;
// A ball whose radius is above kBallDropRatio times the iterate's norm is dropped once the
// normal equations lose the dual equation, so that the QR finish can run: the ball keeps the
// barrier's iterates bounded, but the phase-I point it is sized by can lie 1e5 times further out
// than the solution (the INS sweep: ||x|| 9.6e5 against 3e2), and with it the endgame stalled at a
// collapsed dual step (passive, alpha 1.83, lambda 0.18: gap 5e-7 against a target of 2.7e-7).
// Without the ball the endgame's bounds hold over max(min_radius, kCertificateRadius ||x||), the
// main iteration's rule.
constexpr double kBallDropRatio = 100.0;
// Static regularisation of the Jacobi-scaled Schur complement (unit diagonal).
constexpr double kStaticDelta = 1e-14;
// Iterative refinement rounds on the Newton system, at most.
constexpr int kRefinements = 8;
// Halvings of a primal step whose slack fails its Cholesky factorisation, at most.
constexpr int kStepHalvings = 30;

// NT scaling of one block at (S, Y): W S W = Y, W = G G', G' S G = G^-1 Y G^-T = diag(v).
struct Scaling {
  bool diagonal = false;
  Eigen::MatrixXd L;     // chol(S), lower (dense)
  Eigen::MatrixXd G;     // dense: L^-T U D^{1/4};  diagonal: sqrt(w) as a column
  Eigen::MatrixXd W;     // dense: G G';           diagonal: w = sqrt(y/s) as a column
  Eigen::MatrixXd Ginv;  // dense: G^-1 = D^{-1/4} U' L' (only while the QR finish is wanted)
  Eigen::VectorXd v;     // sqrt of the eigenvalues of Y S
  Eigen::MatrixXd
      LY;  // chol(Y), lower (dense; empty if Y fails Cholesky), for the dual step length
};

// with_inverse: also G^-1 (for the QR finish's scaled right-hand side).
bool nt_scaling(bool diagonal, const Eigen::MatrixXd& S, const Eigen::MatrixXd& Y,
                bool with_inverse, Scaling* sc) {
  sc->diagonal = diagonal;
  if (diagonal) {
    const Eigen::ArrayXd s = S.col(0).array(), y = Y.col(0).array();
    if (!((s > 0.0).all() && (y > 0.0).all())) return false;
    sc->W = (y / s).sqrt().matrix();
    sc->G = sc->W.array().sqrt().matrix();
    sc->v = (y * s).sqrt().matrix();
    return true;
  }
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return false;
  sc->L = llt.matrixL();
  Eigen::LLT<Eigen::MatrixXd> ly(Y);
  sc->LY = ly.info() == Eigen::Success ? Eigen::MatrixXd(ly.matrixL()) : Eigen::MatrixXd();
  const Eigen::MatrixXd K = sc->L.transpose() * Y * sc->L;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (K + K.transpose()));
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0)) return false;
  const Eigen::VectorXd d = eig.eigenvalues();
  sc->v = d.cwiseSqrt();
  // G = L^-T U D^{1/4}
  sc->G = sc->L.transpose().triangularView<Eigen::Upper>().solve(
      eig.eigenvectors() * d.cwiseSqrt().cwiseSqrt().asDiagonal());
  sc->W.noalias() = sc->G * sc->G.transpose();
  if (with_inverse)
    sc->Ginv.noalias() = d.cwiseSqrt().cwiseSqrt().cwiseInverse().asDiagonal() *
                         eig.eigenvectors().transpose() * sc->L.transpose();
  return true;
}

// Largest step a with X + a dX > 0 for X = L L' (dense) or the column X (diagonal); +inf if none
// binds.
double max_step_dense(const Eigen::MatrixXd& L, const Eigen::MatrixXd& dX) {
  const auto Lt = L.triangularView<Eigen::Lower>();
  Eigen::MatrixXd T = Lt.solve(dX);
  T = Lt.solve(T.transpose()).eval();
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (T + T.transpose()),
                                                                     Eigen::EigenvaluesOnly)
                          .eigenvalues()
                          .minCoeff();
  return lmin < 0.0 ? -1.0 / lmin : kInf;
}

double max_step_diagonal(const Eigen::VectorXd& x, const Eigen::VectorXd& dx) {
  double a = kInf;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (dx[i] < 0.0) a = std::min(a, -x[i] / dx[i]);
  return a;
}

double inner(bool diagonal, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return diagonal ? A.col(0).dot(B.col(0)) : (A.array() * B.array()).sum();
}

// The ball ||x|| <= R as the second-order cone u = (R, x) in Q = {u0 >= ||u_bar||}, with its dual
// z in Q and the NT scaling of Andersen, Roos & Terlaky (2003) as ECOS writes it:
//   gamma(u) = sqrt(u'Ju), J = diag(1, -I);  w = (z/gamma(z) + J u/gamma(u)) / (2 g),
//   g = sqrt((1 + z'u / (gamma(z) gamma(u))) / 2);  eta = sqrt(gamma(z) / gamma(u));
//   W = eta [a q'; q I + q q'/(1 + a)] (a = w_0, q = w_bar),  W u = W^-1 z = lambda,
//   W^2 = eta^2 (2 w w' - J), so the Schur complement gains E'W^2E = eta^2 (I + 2 q q'), E = [0;
//   I].
// It is the barrier path's ball (docs/solver.md, "Bounded iterates") kept as a constraint: on LMIs
// with a zero-cost recession direction it keeps the endgame's iterates from drifting along it,
// and its multiplier makes the dual strictly feasible.
struct BallCone {
  double R = 0.0;
  Eigen::VectorXd z;  // dual (m + 1)
  double eta = 1.0, a = 1.0;
  Eigen::VectorXd w, q, lambda;  // scaling point, its tail, lambda = W u

  static double det(const Eigen::VectorXd& v) {
    return v[0] * v[0] - v.tail(v.size() - 1).squaredNorm();
  }
  static bool interior(const Eigen::VectorXd& v) { return v[0] > 0.0 && det(v) > 0.0; }
  Eigen::VectorXd u(const Eigen::VectorXd& x) const {
    Eigen::VectorXd v(x.size() + 1);
    v[0] = R;
    v.tail(x.size()) = x;
    return v;
  }
  bool scale(const Eigen::VectorXd& x) {
    const Eigen::VectorXd uu = u(x);
    if (!interior(uu) || !interior(z)) return false;
    const double gu = std::sqrt(det(uu)), gz = std::sqrt(det(z));
    Eigen::VectorXd ju = uu / gu;
    ju.tail(ju.size() - 1) *= -1.0;
    const double g = std::sqrt(0.5 * (1.0 + z.dot(uu) / (gz * gu)));
    w = (z / gz + ju) / (2.0 * g);
    a = w[0];
    q = w.tail(w.size() - 1);
    eta = std::sqrt(gz / gu);
    lambda = apply_W(uu);
    return true;
  }
  Eigen::VectorXd apply_W(const Eigen::VectorXd& v) const {
    const Eigen::Index m = v.size() - 1;
    const double qv = q.dot(v.tail(m));
    Eigen::VectorXd out(v.size());
    out[0] = a * v[0] + qv;
    out.tail(m) = q * v[0] + v.tail(m) + q * (qv / (1.0 + a));
    return eta * out;
  }
  Eigen::VectorXd apply_W2(const Eigen::VectorXd& v) const {
    Eigen::VectorXd jv = v;
    jv.tail(v.size() - 1) *= -1.0;
    return eta * eta * (2.0 * w.dot(v) * w - jv);
  }
  void add_schur(Eigen::MatrixXd* M) const {
    M->noalias() += (2.0 * eta * eta) * q * q.transpose();
    M->diagonal().array() += eta * eta;
  }
  // Jordan product and its inverse: (x o y) = (x'y, x0 y_bar + y0 x_bar); solve lambda o h = v.
  static Eigen::VectorXd jordan(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    Eigen::VectorXd out(x.size());
    out[0] = x.dot(y);
    out.tail(x.size() - 1) = x[0] * y.tail(y.size() - 1) + y[0] * x.tail(x.size() - 1);
    return out;
  }
  Eigen::VectorXd jordan_solve(const Eigen::VectorXd& v) const {
    const Eigen::Index m = v.size() - 1;
    const double l0 = lambda[0];
    const auto lb = lambda.tail(m);
    Eigen::VectorXd h(v.size());
    h[0] = (l0 * v[0] - lb.dot(v.tail(m))) / det(lambda);
    h.tail(m) = (v.tail(m) - lb * h[0]) / l0;
    return h;
  }
  // Largest a with v + a dv in Q (+inf if none binds).
  static double max_step(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
    // det(v + a dv) = A a^2 + 2 B a + C with C > 0; also v0 + a dv0 > 0.
    const Eigen::Index m = v.size() - 1;
    const double A = det(dv), B = v[0] * dv[0] - v.tail(m).dot(dv.tail(m)), C = det(v);
    double step = kInf;
    if (dv[0] < 0.0) step = -v[0] / dv[0];
    if (A == 0.0) {
      if (B < 0.0) step = std::min(step, -C / (2.0 * B));
    } else {
      const double disc = B * B - A * C;
      if (disc >= 0.0) {
        const double sq = std::sqrt(disc);
        for (const double root : {(-B - sq) / A, (-B + sq) / A})
          if (root > 0.0) step = std::min(step, root);
      }
    }
    return step;
  }
};

// Factorisation of the Schur complement M in Jacobi-scaled form (D M D, D = diag(M)^-1/2). Near
// the optimum of a degenerate LMI M is singular to working accuracy (its smallest eigenvalue falls
// like mu); it is regularised by kStaticDelta I (times 100 while Cholesky still fails), and
// iterative refinement against the exact operator removes the bias.
struct SchurSolver {
  Eigen::VectorXd D;
  Eigen::MatrixXd L;  // lower Cholesky factor of D M D + delta I (LAPACK dpotrf)
  double delta = 0.0;

  bool factor(const Eigen::MatrixXd& M) {
    D = jacobi_scaling(M.diagonal());
    resize_workspace(&L, M.rows(), M.cols());
    for (delta = kStaticDelta; delta < 1e-2; delta *= 100.0) {
      scaled_lower(M);
      L.diagonal().array() += delta;
      if (cholesky_lower(&L)) return true;
    }
    return false;
  }

  // L's lower triangle = that of D M D, the only one the factorisation reads: one pass over half
  // of M. Until stop 27 D M D was formed whole in a scratch matrix and copied into L for every
  // attempt, four passes over m^2 entries (thm1_n32: 26 MB each) per factorisation.
  void scaled_lower(const Eigen::MatrixXd& M) {
    const Eigen::Index n = M.rows();
    for (Eigen::Index c = 0; c < n; ++c)
      L.col(c).tail(n - c) = (M.col(c).tail(n - c).array() * D.tail(n - c).array() * D[c]).matrix();
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    Eigen::VectorXd y = D.asDiagonal() * b;
    cholesky_solve(L, &y);
    return D.asDiagonal() * y;
  }
};

// One run of the endgame: the current pair (x, S, Y) with the ball's (u, z), the NT scalings,
// the Schur complement and the Gram matrix, and the named steps of one iteration.
class Endgame {
 public:
  Endgame(const LogDetBarrier& op, const Eigen::VectorXd& c, const Eigen::VectorXd& x0, Blocks Y,
          const EndgameOptions& o)
      : op_(op), c_(c), o_(o), nb_(op.num_blocks()), m_(int(c.size())), x_(x0), Y_(std::move(Y)) {
    const size_t nbs = size_t(nb_);
    S_.resize(nbs), dS_.resize(nbs), dY_.resize(nbs), Rc_.resize(nbs), sc_.resize(nbs);
    for (int j = 0; j < nb_; ++j) {
      n_ += op.block_size(j);
      S_[size_t(j)] = op.slack(j, x_);
    }
    if (o.initial_slack.size() == nbs) {  // infeasible start: rP = S + F(x) != 0
      feasible_ = false;
      entrywise_ = true;  // mu starts large (kEntrywiseDefect)
      rP_.resize(nbs);
      for (size_t k = 0; k < nbs; ++k) rP_[k] = o.initial_slack[k] - S_[k];
      Sx_ = std::move(S_);
      S_ = o.initial_slack;
    }
    res_.feasible = feasible_;
    res_.x = x_;
    res_.objective = c.dot(x_);
    has_ball_ = feasible_ && o.ball_radius > 0.0 && o.ball_dual.size() == m_ + 1;
    if (has_ball_) {
      ball_.R = o.ball_radius;
      ball_.z = o.ball_dual;
    }
    factor_gram();
    layout_ = op.gram_layout();
    qr_.split_row = layout_.split_row;
    qr_.split_col = layout_.split_col;
  }

  EndgameResult run() {
    for (;; ++res_.iterations) {
      if (drop_ball_) drop_ball();
      const double ys = certify_current();
      if (finished()) break;
      const double mu = ys / (n_ + (has_ball_ ? 1 : 0));
      double lo = 0.0;
      if (!scale(mu, &lo)) break;
      const Eigen::VectorXd rD = -residual(Y_);
      const double sigma = predictor(rD, ys, lo);
      corrector_rhs(sigma, mu);
      const Eigen::VectorXd dx = direction(rD);
      if (!take_step(dx)) break;
      if (o_.stop && o_.stop(x_)) {
        res_.stopped = true;
        res_.detail = "stop predicate";
        ++res_.iterations;
        break;
      }
    }
    return res_;
  }

 private:
  Eigen::VectorXd tail(const Eigen::VectorXd& v) const { return v.tail(m_); }
  Eigen::VectorXd lift(const Eigen::VectorXd& v) const {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m_ + 1);
    u.tail(m_) = v;
    return u;
  }
  Eigen::VectorXd adjoint(const Blocks& Ys) const {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(m_);
    for (int j = 0; j < nb_; ++j) op_.add_adjoint(j, Ys[size_t(j)], &a);
    return a;
  }
  // r = c + A*(Y) - z_bar of a dual point.
  Eigen::VectorXd residual(const Blocks& Yc) const {
    Eigen::VectorXd rr = c_ + adjoint(Yc);
    if (has_ball_) rr -= tail(ball_.z);
    return rr;
  }
  // tr(Y S) + z'u of a dual point.
  double complementarity(const Blocks& Yc) const {
    double v = has_ball_ ? ball_.z.dot(ball_.u(x_)) : 0.0;
    for (int j = 0; j < nb_; ++j)
      v += inner(op_.block_is_diagonal(j), Yc[size_t(j)], S_[size_t(j)]);
    return v;
  }
  // W X W, the NT scaling of the linearised complementarity (diagonal blocks: w^2 x).
  Eigen::MatrixXd scaled(size_t k, const Eigen::MatrixXd& X) const {
    const Scaling& s = sc_[k];
    if (s.diagonal) return s.W.array().square() * X.array();
    const Eigen::MatrixXd T = s.W * X * s.W;
    return 0.5 * (T + T.transpose());
  }
  // E(rP) per block: the primal residual's term in the Newton equations (infeasible start).
  Blocks scaled_residual() const {
    Blocks out(static_cast<size_t>(nb_));
    for (size_t k = 0; k < out.size(); ++k) out[k] = scaled(k, rP_[k]);
    return out;
  }
  // Every block's ||rP||_F within kRoundingFactor N eps of the size of the terms of F(x).
  bool primal_residual_at_rounding() const {
    for (int j = 0; j < nb_; ++j) {
      const double level = kRoundingFactor * op_.block_size(j) *
                           std::numeric_limits<double>::epsilon() * op_.block_scale(j, x_);
      if (rP_[size_t(j)].norm() > level) return false;
    }
    return true;
  }
  // Every block finite and positive definite to working accuracy (Cholesky succeeds; diagonal
  // blocks: entries > 0, or >= 0 with `semidefinite`, as a dual point may vanish on an LP row).
  // Eigen's LLT lets NaN pivots through, hence the finiteness test.
  bool factorable(const Blocks& X, bool semidefinite = false) const {
    for (int j = 0; j < nb_; ++j) {
      const Eigen::MatrixXd& b = X[size_t(j)];
      const bool ok =
          b.allFinite() &&
          (op_.block_is_diagonal(j)
               ? (semidefinite ? (b.col(0).array() >= 0.0).all() : (b.col(0).array() > 0.0).all())
               : Eigen::LLT<Eigen::MatrixXd>(b).info() == Eigen::Success);
      if (!ok) return false;
    }
    return true;
  }
  // A dual point certifiably positive semidefinite: diagonal blocks entry-wise >= 0 (exact);
  // dense blocks with their smallest eigenvalue above (N + 1) eps max_i |X_ii| (Cholesky of X
  // minus that multiple of I succeeds), a margin over Cholesky's own backward error. A plain
  // Cholesky success leaves a negative eigenvalue of that order possible, which would cost the
  // bound up to that times tr(S), about 1e-9 on thm1_n32 (stop-23 review).
  bool certifiably_psd(const Blocks& X) const {
    Blocks shifted = X;
    for (int j = 0; j < nb_; ++j) {
      if (op_.block_is_diagonal(j)) continue;
      Eigen::MatrixXd& b = shifted[size_t(j)];
      b.diagonal().array() -= (op_.block_size(j) + 1) * std::numeric_limits<double>::epsilon() *
                              b.diagonal().cwiseAbs().maxCoeff();
    }
    return factorable(shifted, true);
  }

  void factor_gram();
  void certify(const Blocks& Yc);
  // The endgame goes on as if it had started without the ball (kBallDropRatio).
  void drop_ball() {
    has_ball_ = false;
    drop_ball_ = false;
    if (o_.verbosity >= 1)
      std::fprintf(stderr, "   ball dropped (radius %.3e, ||x|| %.3e): QR finish\n", ball_.R,
                   x_.norm());
  }
  void keep_bound(double bound, double radius, double floor);  // if it beats res_.bound
  double certify_current();
  double recent_gap() const;
  bool finished();
  bool scale(double mu, double* lo);
  void form_dY(const Eigen::VectorXd& dx);
  Eigen::VectorXd defect_of(const Eigen::VectorXd& rD) const;
  Eigen::VectorXd direction(const Eigen::VectorXd& rD);
  void steps(double* ap, double* ad) const;
  double predictor(const Eigen::VectorXd& rD, double ys, double lo);
  void corrector_rhs(double sigma, double mu);
  bool take_step(const Eigen::VectorXd& dx);
  bool take_feasible_step(const Eigen::VectorXd& dx, double ap);
  bool take_infeasible_step(const Eigen::VectorXd& dx, double ap);

  const LogDetBarrier& op_;
  const Eigen::VectorXd& c_;
  const EndgameOptions& o_;
  const Clock::time_point start_ = Clock::now();
  const int nb_, m_;
  int n_ = 0;
  EndgameResult res_;
  Eigen::VectorXd x_;
  Blocks Y_, S_, dS_, dY_, Rc_;
  bool feasible_ = true;  // S = -F(x); false: infeasible start, S tracked with rP = S + F(x)
  Blocks rP_, Sx_;        // primal residual and true slack -F(x) (infeasible start only)
  std::vector<Scaling> sc_;
  std::vector<double> gaps_;
  // The Newton system through the QR factor of the Gram factor (direction_qr): wanted once the
  // normal equations lose the dual equation, in use when this iteration's factor is QR.
  bool qr_wanted_ = false, qr_in_use_ = false;
  // M formed entry-wise (kEntrywiseDefect) until it loses accuracy.
  bool entrywise_ = false;  // set for a cold start, whose first iterations have mu large
  bool factor_entrywise();
  Householder qr_;
  LogDetBarrier::GramLayout layout_;  // the QR form's row and column order (two stages)
  Eigen::VectorXd direction_qr(const Eigen::VectorXd& rD);
  Eigen::VectorXd scaled_corrector() const;
  void set_dY_from_scaled(const Eigen::VectorXd& dYh);
  int collapsed_steps_ = 0;  // consecutive iterations whose dual step fell below kCollapsedDualStep
  int sharpened_ = 0;        // iterations run past gap_target towards sharper_target
  SchurSolver schur_, gram_;
  Eigen::MatrixXd M_;
  BallCone ball_;
  bool has_ball_ = false, drop_ball_ = false;
  Eigen::VectorXd rc_ball_, dz_;  // the ball's right-hand side and dual step
  Eigen::VectorXd dS_x_;          // the last primal direction dx (the ball's du = (0, dx))
};

// Gram matrix [tr(F_i F_k)] of the constraint map, for the dual projection of the certificate.
void Endgame::factor_gram() {
  const Eigen::MatrixXd Gm = op_.frobenius_gram();
  gram_.factor(Gm);
}

// The bound tr(F0 Y) - R (z0 + ||r||) of a dual point (z: the ball's dual; without a ball
// tr(F0 Y) - R ||r||), kept if it is the best. For every x with F(x) <= 0 and ||x|| <= R,
// c'x = r'x + tr(F0 Y) - tr(F(x) Y) + z_bar'x >= tr(F0 Y) - R ||r|| - z0 R (docs/solver.md,
// "Dual bound"); both sums are formed with error-free transformations (accurate_dual), so the
// rounding level is eps times their size, not eps times Y's pairings with the coefficients: the
// latter, times R, had held thm1_n32_1 at 2e-8 relative (stop 24).
void Endgame::certify(const Blocks& Yc) {
  // The ball's radius follows a feasible iterate; an infeasible one says nothing of where the
  // minimisers lie, so it certifies nothing.
  if (!feasible_) return;
  // The bound holds over ||x|| <= radius, at least kCertificateRadius times the iterate's norm.
  // A ball the iterate presses against is paid for beyond it: (radius - R)(z0 + ||r||).
  const double radius =
      std::max({has_ball_ ? ball_.R : 0.0, o_.min_radius, kCertificateRadius * x_.norm()});
  const LogDetBarrier::AccurateDual free = op_.accurate_dual(c_, Eigen::VectorXd(), Yc);
  if (has_ball_ && ball_.z[0] >= ball_.z.tail(m_).norm()) {
    const LogDetBarrier::AccurateDual ball = op_.accurate_dual(c_, tail(ball_.z), Yc);
    const double slope = ball_.z[0] + ball.r.norm();
    const double bound = ball.f0_pairing - radius * slope;
    // z0 + ||r|| rounds once more (eps of it).
    const double floor =
        ball.f0_error + radius * (ball.r_error + std::numeric_limits<double>::epsilon() * slope);
    keep_bound(bound, radius, floor);
  }
  // The same Y without the ball's dual z: r' = c + A*(Y), which bounds the problem without the
  // ball over any radius (z need not lie in its cone); the ball's own R (the phase-I point's
  // scale, up to 1e6 times the solution's on the INS sweep) is paid only by the bound above.
  // Sized like the main iteration's, max(min_radius, kCertificateRadius ||x||), it reaches the
  // gap target where the ball's bound stops at its rounding floor.
  const DualCertificate no_ball{free.f0_pairing, free.r.norm(), free.f0_error, free.r_error};
  const double radius_free = std::max(o_.min_radius, kCertificateRadius * x_.norm());
  if (!std::isfinite(no_ball.bound(radius_free))) return;
  res_.certificates.push_back(no_ball);
  keep_bound(no_ball.bound(radius_free), radius_free, no_ball.floor_at(radius_free));
}

void Endgame::keep_bound(double bound, double radius, double floor) {
  if (!std::isfinite(bound) || !(bound > res_.bound)) return;
  res_.bound = bound;
  res_.bound_radius = radius;
  res_.floor = floor;
  res_.certified = true;
}

// Certificates of the current pair: Y itself, and Y + A(z) with (A*A) z = -r, the nearest
// (Frobenius) point on the dual affine set, which removes the residual that the Newton steps
// leave (their Schur complement loses accuracy like 1/mu) when it keeps Y positive
// semidefinite. Returns tr(Y S) + z'u of the current pair.
double Endgame::certify_current() {
  // A bound holds over the ball it was computed for (radius 10 ||x|| at its iterate); an iterate
  // beyond half that radius has moved far along a direction the ball may cut off, which makes the
  // bound stale: only the current pair's certificates count.
  if (x_.norm() > kStaleBound * res_.bound_radius) {
    res_.bound = -1e300;
    res_.certified = false;
  }
  const double ys = complementarity(Y_);
  certify(Y_);
  Blocks Yp = Y_;
  for (int round = 0; round < 2; ++round) {
    const Eigen::VectorXd g = gram_.solve(-residual(Yp));
    if (!g.allFinite()) break;
    for (int j = 0; j < nb_; ++j) Yp[size_t(j)] += op_.apply(j, g);
  }
  if (certifiably_psd(Yp)) certify(Yp);
  // An infeasible x has no gap: its c'x bounds nothing.
  gaps_.push_back(feasible_ ? std::min(res_.objective - res_.bound, recent_gap()) : kInf);
  if (o_.verbosity >= 1) {
    double ynorm = 0.0, pres = 0.0;
    for (const auto& y : Y_) ynorm = std::max(ynorm, y.norm());
    for (const auto& rp : rP_) pres = std::max(pres, rp.norm());
    std::fprintf(stderr,
                 "endgame %2d  obj %+.12e  bound %+.12e  mu %.3e  dual-res %.2e  primal-res %.2e  "
                 "|x| %.2e  |Y| %.2e\n",
                 res_.iterations, c_.dot(x_), res_.bound, ys / (n_ + (has_ball_ ? 1 : 0)),
                 residual(Y_).norm(), pres, x_.norm(), ynorm);
  }
  return ys;
}

// The least gap of the last kReturnCandidates iterates (the current one among them) under every
// certificate so far, each over the ball its own norm sizes (best_bound_for), where the caller
// returns the best of those iterates (EndgameOptions::returned_gap is set: the main iteration).
// Along a zero-cost recession direction the iterates drift in the last steps, and the newest dual
// point then certifies an earlier, smaller iterate better than the current one: thm1_n32, iteration
// 20, ||x|| 181 -> 909, the current iterate's gap 2.3e-8 (R ||r|| alone 2.3e-8) against 5.8e-9 for
// its predecessor, with a target of 8.7e-9 (scaled); five more iterations were spent there.
double Endgame::recent_gap() const {
  if (!o_.returned_gap || res_.certificates.empty()) return kInf;
  const size_t n = res_.iterates.size();
  double best = kInf;
  for (size_t k = n > kReturnCandidates ? n - kReturnCandidates : 0; k < n; ++k) {
    const Eigen::VectorXd& xk = res_.iterates[k];
    const double bound =
        best_bound_for(xk.norm(), o_.min_radius, res_.certificates, res_.iterates, c_).first;
    best = std::min(best, c_.dot(xk) - bound);
  }
  return best;
}

// The stopping rule: gap target, rounding floor, limits, stall.
bool Endgame::finished() {
  const double best_gap = gaps_.back();
  const bool out_of_iterations = res_.iterations >= o_.max_iterations;
  const bool out_of_time =
      std::chrono::duration<double>(Clock::now() - start_).count() > o_.time_limit;
  res_.converged = false;  // of the current iterate: a finishing iteration may have left it
  if (best_gap <= o_.gap_target(res_.objective)) {
    res_.converged = true;
    res_.detail = "gap target reached";
    // Only while the gap still falls: an iteration that raised it ends the run here, inside the
    // target, rather than later outside it.
    const bool falling = gaps_.size() < 2 || best_gap < gaps_[gaps_.size() - 2];
    // Worth another iteration while the gap still falls fast above the sharper target (the
    // absolute part of gap_target can be met long before its relative part), or while the point
    // returned would break the target after its pull into the interior (thm1_n16_2: gap 1.1e-9,
    // pull 1.2e-9, target 1.9e-9, scaled units). Once the gap stalls (the iterates drift along
    // near-null directions of the Schur complement: thm1_n24, ||x|| 278 -> 2.7e4 over four
    // iterations at a gap of 9e-10) more iterations only enlarge the ball the bound is paid over.
    // (returned_gap is tested last: each call is a whole returned_point.)
    const bool falling_fast =
        gaps_.size() >= 2 && best_gap <= kSharpenFall * gaps_[gaps_.size() - 2];
    const auto worth_it = [&] {
      if (o_.sharper_target && best_gap > o_.sharper_target(res_.objective) && falling_fast &&
          best_gap > res_.floor)
        return true;
      return o_.returned_gap && o_.returned_gap(x_, res_) > o_.gap_target(res_.objective);
    };
    if (falling && !out_of_iterations && !out_of_time && sharpened_ < kSharpenIterations &&
        worth_it()) {
      ++sharpened_;
      return false;
    }
  } else if (best_gap <= res_.floor) {
    res_.detail = "gap at rounding level";
  } else if (out_of_iterations) {
    res_.detail = "iteration limit";
  } else if (out_of_time) {
    res_.detail = "time limit";
  } else if (int(gaps_.size()) > kStallWindow &&
             best_gap > kStallFactor * gaps_[gaps_.size() - 1 - kStallWindow]) {
    res_.detail = "stalled";
  } else if (feasible_ && collapsed_steps_ >= kCollapsedSteps &&
             !(best_gap < gaps_[gaps_.size() - 1 - size_t(kCollapsedSteps)])) {
    res_.detail = "stalled";
  } else if (!feasible_ && primal_residual_at_rounding()) {
    // The interior is thinner than rounding where the iteration looks: a path that scales the
    // variables up (the barrier's phase I) has to find it.
    res_.detail = "primal residual at rounding level without a strictly feasible iterate";
  } else {
    return false;
  }
  return true;
}

// NT scalings of every block (and the ball), the Schur complement and its factorisation. *lo is
// the centrality min eig(Y S) / mu: far from the central path the Newton system loses accuracy
// first, and the step then leans on centering.
bool Endgame::scale(double mu, double* lo) {
  bool ok = !has_ball_ || ball_.scale(x_);
  for (int j = 0; j < nb_ && ok; ++j)
    ok = nt_scaling(op_.block_is_diagonal(j), S_[size_t(j)], Y_[size_t(j)], qr_wanted_,
                    &sc_[size_t(j)]);
  if (!ok) {
    res_.detail = "scaling failed (S or Y not positive definite to working accuracy)";
    return false;
  }
  double l = kInf, hi = 0.0;
  for (const auto& q : sc_) {
    l = std::min(l, q.v.minCoeff());
    hi = std::max(hi, q.v.maxCoeff());
  }
  *lo = l * l / mu;
  if (o_.verbosity >= 2)
    std::fprintf(stderr, "   centrality: eig(YS)/mu in [%.3e, %.3e]\n", *lo, hi * hi / mu);
  // M entry-wise while it is accurate (kEntrywiseDefect), then as the Gram matrix of
  // vec(G' F_i G): near the optimum of a degenerate LMI the entry-wise formulas sum terms over W's
  // whole range and lose definiteness first.
  Blocks G(static_cast<size_t>(nb_));
  for (int j = 0; j < nb_; ++j) G[size_t(j)] = sc_[size_t(j)].G;
  // Without rows to spare (more variables than Gram rows) or with a rank-deficient factor the
  // QR form is not available and the normal equations stay.
  qr_in_use_ = false;
  if (entrywise_ && factor_entrywise()) return true;
  if (qr_wanted_) {
    op_.scaled_gram_factor(G, layout_, &qr_.qr);
    qr_in_use_ = qr_.factor();
    qr_wanted_ = qr_in_use_;
    if (qr_in_use_) return true;
  }
  op_.scaled_gram(G, &M_);
  if (has_ball_) ball_.add_schur(&M_);
  if (!schur_.factor(M_)) {
    res_.detail = "Schur complement factorisation failed";
    return false;
  }
  return true;
}

// M entry-wise from the NT scalings W_j (kEntrywiseDefect), factored; false (and the Gram form
// from now on) when the factorisation needs regularisation beyond kStaticDelta.
bool Endgame::factor_entrywise() {
  Blocks W(static_cast<size_t>(nb_));
  for (int j = 0; j < nb_; ++j) W[size_t(j)] = sc_[size_t(j)].W;
  op_.scaled_hessian(W, &M_);
  if (has_ball_) ball_.add_schur(&M_);
  const bool factored = schur_.factor(M_);
  entrywise_ = factored && schur_.delta <= kStaticDelta;
  if (!entrywise_ && o_.verbosity >= 1)
    std::fprintf(stderr, "   Schur complement: the Gram form from here (entry-wise M %s)\n",
                 factored ? "needs regularisation" : "fails Cholesky");
  return entrywise_;
}

// dS, dY (and dz for the ball) from dx and the right-hand side R_c.
void Endgame::form_dY(const Eigen::VectorXd& dx) {
  if (has_ball_) dz_ = rc_ball_ - ball_.apply_W2(lift(dx));
  for (int j = 0; j < nb_; ++j) {
    const size_t k = size_t(j);
    dS_[k] = -op_.apply(j, dx);
    if (!feasible_) dS_[k] -= rP_[k];
    dY_[k] = Rc_[k] - scaled(k, dS_[k]);
  }
}

// Dual equation residual of a direction: r_D - (A*(dY) - dz_bar).
Eigen::VectorXd Endgame::defect_of(const Eigen::VectorXd& rD) const {
  Eigen::VectorXd d = rD - adjoint(dY_);
  if (has_ball_) d += tail(dz_);
  return d;
}

// dx for the right-hand side R_c, then dS, dY. The dual equation A*(dY) - dz_bar = r_D decides
// the dual residual of every later iterate, and M's smallest eigenvalue falls like mu on
// degenerate LMIs: iterative refinement with A* applied to the dY actually formed, then the Gram
// projection, keep that residual at rounding level.
Eigen::VectorXd Endgame::direction(const Eigen::VectorXd& rD) {
  if (qr_in_use_) return direction_qr(rD);
  Eigen::VectorXd rhs = rD - adjoint(Rc_);
  if (has_ball_) rhs += tail(rc_ball_);
  if (!feasible_) rhs -= adjoint(scaled_residual());
  Eigen::VectorXd dx = schur_.solve(rhs);
  form_dY(dx);
  double last = kInf;  // refinement rounds until the defect stops shrinking by half
  for (int round = 0; round < kRefinements; ++round) {
    const Eigen::VectorXd defect = defect_of(rD);
    const double size = defect.norm();
    if (o_.verbosity >= 2)
      std::fprintf(stderr, "   refine %d  |defect| %.3e  |rD| %.3e\n", round, size, rD.norm());
    if (!(size < 0.5 * last)) break;
    last = size;
    const Eigen::VectorXd before = dx;
    dx += schur_.solve(defect);
    form_dY(dx);
    if (!dx.allFinite()) {
      dx = before;
      form_dY(dx);
      break;
    }
  }
  const Eigen::VectorXd defect = defect_of(rD);
  if (entrywise_ && defect.norm() > kEntrywiseDefect * rD.norm()) {
    entrywise_ = false;
    if (o_.verbosity >= 1)
      std::fprintf(stderr, "   Schur complement: the Gram form from here (defect %.1e of %.1e)\n",
                   defect.norm(), rD.norm());
  }
  // The QR form has no rows for the ball's cone: a ball the iterate is far inside is dropped from
  // the next iteration on (drop_ball()); one it is near keeps the normal equations.
  if (feasible_ && defect.norm() > kQrSwitchDefect * rD.norm()) {
    drop_ball_ = has_ball_ && o_.allow_ball_drop && kBallDropRatio * x_.norm() < ball_.R;
    qr_wanted_ = !has_ball_ || drop_ball_;
  }
  // What refinement could not remove (the regularisation acts on directions along which M is
  // singular) is projected out in the Frobenius metric, with the constant Gram matrix.
  const Eigen::VectorXd z = gram_.solve(defect);
  if (z.allFinite())
    for (int j = 0; j < nb_; ++j) dY_[size_t(j)] += op_.apply(j, z);
  dS_x_ = dx;
  return dx;
}

// The corrector's R_c in the NT-scaled space, H = G^-1 R_c G^-T per block (diagonal blocks:
// R_c / w), packed like the Gram factor's rows (off-diagonal entries times sqrt 2).
Eigen::VectorXd Endgame::scaled_corrector() const {
  Eigen::VectorXd h(qr_.qr.rows());
  Eigen::Index off = 0;
  for (const int j : layout_.block_order) {
    const size_t k = size_t(j);
    const Scaling& s = sc_[k];
    if (s.diagonal) {
      const Eigen::Index N = Rc_[k].rows();
      h.segment(off, N) = Rc_[k].col(0).array() / s.W.col(0).array();
      off += N;
      continue;
    }
    const Eigen::MatrixXd H = s.Ginv * Rc_[k] * s.Ginv.transpose();
    for (Eigen::Index c = 0; c < H.cols(); ++c)
      for (Eigen::Index r = 0; r <= c; ++r)
        h[off++] = r == c ? H(r, c) : kSqrtHalf * (H(r, c) + H(c, r));
  }
  return h;
}

// dY = G dY^ G' per block from the packed scaled direction (the inverse of scaled_corrector).
void Endgame::set_dY_from_scaled(const Eigen::VectorXd& dYh) {
  Eigen::Index off = 0;
  for (const int j : layout_.block_order) {
    const size_t k = size_t(j);
    const Scaling& s = sc_[k];
    const Eigen::Index N = Rc_[k].rows();
    if (s.diagonal) {
      dY_[k] = (dYh.segment(off, N).array() * s.W.col(0).array()).matrix();
      off += N;
      continue;
    }
    Eigen::MatrixXd T(N, N);
    for (Eigen::Index c = 0; c < N; ++c)
      for (Eigen::Index r = 0; r <= c; ++r, ++off)
        T(r, c) = T(c, r) = r == c ? dYh[off] : kSqrtHalf * dYh[off];
    const Eigen::MatrixXd Y = s.G * T * s.G.transpose();
    dY_[k] = 0.5 * (Y + Y.transpose());
  }
}

// The feasible Newton system in the NT-scaled space, A = Q R the Gram factor (column i: the packed
// G' F_i G, so A'A = M): dS^ = -A dx, dY^ + dS^ = H, A' dY^ = r_D. Write dY^ = Q Q' dY^ + the rest:
// then Q' dY^ = y := R^-T r_D, and dY^ = H + Q (y - Q'H), R dx = y - Q'H. The dual equation then
// holds to the backward error of one triangular solve with R (cond R = sqrt(cond M)), and dY^ does
// not depend on dx, whose error (cond R) only moves the primal along M's near-null directions.
Eigen::VectorXd Endgame::direction_qr(const Eigen::VectorXd& rD) {
  const Eigen::VectorXd h = scaled_corrector();
  const Eigen::VectorXd qh = qr_.apply_qt(h).head(m_);
  const auto R = qr_.R();
  // The factor's columns are the variables in layout_.column's order.
  Eigen::VectorXd rDc(m_);
  for (int i = 0; i < m_; ++i) rDc[layout_.column[size_t(i)]] = rD[i];
  const Eigen::VectorXd u = R.transpose().triangularView<Eigen::Lower>().solve(rDc) - qh;
  const Eigen::VectorXd dxc = R.triangularView<Eigen::Upper>().solve(u);
  Eigen::VectorXd dx(m_);
  for (int i = 0; i < m_; ++i) dx[i] = dxc[layout_.column[size_t(i)]];
  Eigen::VectorXd qu = Eigen::VectorXd::Zero(h.size());
  qu.head(m_) = u;
  set_dY_from_scaled(h + qr_.apply_q(qu));
  for (int j = 0; j < nb_; ++j) dS_[size_t(j)] = -op_.apply(j, dx);
  if (o_.verbosity >= 2)
    std::fprintf(stderr, "   qr direction  |defect| %.3e  |rD| %.3e\n", defect_of(rD).norm(),
                 rD.norm());
  dS_x_ = dx;
  return dx;
}

// Step lengths to the boundary for S and Y along dS, dY.
void Endgame::steps(double* ap, double* ad) const {
  *ap = kInf;
  *ad = kInf;
  for (int j = 0; j < nb_; ++j) {
    const size_t k = size_t(j);
    if (sc_[k].diagonal) {
      *ap = std::min(*ap, max_step_diagonal(S_[k].col(0), dS_[k].col(0)));
      *ad = std::min(*ad, max_step_diagonal(Y_[k].col(0), dY_[k].col(0)));
    } else {
      *ap = std::min(*ap, max_step_dense(sc_[k].L, dS_[k]));
      *ad = std::min(*ad, sc_[k].LY.size() > 0 ? max_step_dense(sc_[k].LY, dY_[k]) : 0.0);
    }
  }
  if (has_ball_) {
    *ap = std::min(*ap, BallCone::max_step(ball_.u(x_), lift(dS_x_)));
    *ad = std::min(*ad, BallCone::max_step(ball_.z, dz_));
  }
}

// The affine-scaling (predictor) direction and Mehrotra's centering weight sigma from it.
double Endgame::predictor(const Eigen::VectorXd& rD, double ys, double lo) {
  for (int j = 0; j < nb_; ++j) Rc_[size_t(j)] = -Y_[size_t(j)];
  if (has_ball_) rc_ball_ = -ball_.z;
  direction(rD);
  double ap = 0.0, ad = 0.0;
  steps(&ap, &ad);
  ap = std::min(1.0, ap);
  ad = std::min(1.0, ad);
  double ys_aff = 0.0;
  for (int j = 0; j < nb_; ++j) {
    const size_t k = size_t(j);
    ys_aff += inner(sc_[k].diagonal, Y_[k] + ad * dY_[k], S_[k] + ap * dS_[k]);
  }
  if (has_ball_) ys_aff += (ball_.z + ad * dz_).dot(ball_.u(x_ + ap * dS_x_));
  double sigma = std::clamp(std::pow(std::max(ys_aff, 0.0) / ys, 3.0), 0.0, 1.0);
  if (lo < kPoorCentrality) sigma = std::max(sigma, kRecentre);
  return sigma;
}

// Corrector right-hand side: R = 2 sigma mu I - 2 V^2 - (dY^ dS^ + dS^ dY^) with the predictor's
// directions, H_ab = R_ab / (v_a + v_b), R_c = G H G'; for the ball
// v = sigma mu e - lambda o lambda - (W du) o (W^-1 dz), W^-1 dz = -lambda - W du.
void Endgame::corrector_rhs(double sigma, double mu) {
  for (int j = 0; j < nb_; ++j) {
    const size_t k = size_t(j);
    const Scaling& s = sc_[k];
    if (s.diagonal) {
      const Eigen::ArrayXd v = s.v.array(), g2 = s.W.col(0).array();
      const Eigen::ArrayXd dSh = g2 * dS_[k].col(0).array();  // G' dS G = w dS
      const Eigen::ArrayXd dYh = -v - dSh;
      const Eigen::ArrayXd R = 2.0 * sigma * mu - 2.0 * v * v - 2.0 * dYh * dSh;
      Rc_[k] = (g2 * R / (2.0 * v)).matrix();
    } else {
      const Eigen::MatrixXd dSh = s.G.transpose() * dS_[k] * s.G;
      Eigen::MatrixXd dYh = -dSh;
      dYh.diagonal() -= s.v;
      Eigen::MatrixXd R = -(dYh * dSh + dSh * dYh);
      R.diagonal().array() += 2.0 * sigma * mu - 2.0 * s.v.array().square();
      for (Eigen::Index a = 0; a < R.rows(); ++a)
        for (Eigen::Index b = 0; b < R.cols(); ++b) R(a, b) /= s.v[a] + s.v[b];
      Rc_[k] = s.G * R * s.G.transpose();
      Rc_[k] = (0.5 * (Rc_[k] + Rc_[k].transpose())).eval();
    }
  }
  if (has_ball_) {
    const Eigen::VectorXd Wdu = ball_.apply_W(lift(dS_x_));
    Eigen::VectorXd v = -BallCone::jordan(ball_.lambda, ball_.lambda) -
                        BallCone::jordan(Wdu, Eigen::VectorXd(-ball_.lambda - Wdu));
    v[0] += sigma * mu;
    rc_ball_ = ball_.apply_W(ball_.jordan_solve(v));
  }
}

// Steps kStepFraction of the way to the boundary, primal (feasible or infeasible start) and dual.
// false: no step was possible.
bool Endgame::take_step(const Eigen::VectorXd& dx) {
  double ap = 0.0, ad = 0.0;
  steps(&ap, &ad);
  if (o_.verbosity >= 2)
    std::fprintf(stderr, "   steps %.3e %.3e  delta %.1e\n", ap, ad, schur_.delta);
  ap = std::min(1.0, kStepFraction * ap);
  ad = std::min(1.0, kStepFraction * ad);
  collapsed_steps_ = ad < kCollapsedDualStep ? collapsed_steps_ + 1 : 0;
  const bool moved = feasible_ ? take_feasible_step(dx, ap) : take_infeasible_step(dx, ap);
  for (int j = 0; j < nb_; ++j) Y_[size_t(j)] += ad * dY_[size_t(j)];
  if (has_ball_) ball_.z += ad * dz_;
  if (!moved && !(ad > 0.0)) {
    res_.detail = "no step possible";
    return false;
  }
  if (feasible_) res_.iterates.push_back(x_);
  res_.x = x_;
  res_.objective = c_.dot(x_);
  return true;
}

// A feasible step: S is recomputed from x (so S = -F(x) holds exactly); a primal step whose
// recomputed slack fails its Cholesky factorisation (rounding at the boundary) is halved.
// false: not even the smallest step kept S positive definite.
bool Endgame::take_feasible_step(const Eigen::VectorXd& dx, double ap) {
  for (int tries = 0; tries < kStepHalvings; ++tries, ap *= 0.5) {
    const Eigen::VectorXd xn = x_ + ap * dx;
    if (ball_.R > 0.0 && !(xn.norm() < ball_.R)) continue;  // a dropped ball still bounds x
    Blocks Sn(static_cast<size_t>(nb_));
    for (int j = 0; j < nb_; ++j) Sn[size_t(j)] = op_.slack(j, xn);
    if (!factorable(Sn)) continue;
    x_ = xn;
    S_ = std::move(Sn);
    return true;
  }
  return false;
}

// Infeasible start: x and the tracked S move together (S + dS > 0 by the step length), so the
// residual rP = S + F(x) becomes (1 - ap) rP; the true slack -F(x) is recomputed, and once it is
// positive definite on every block the run continues feasible from it. false: x did not move.
bool Endgame::take_infeasible_step(const Eigen::VectorXd& dx, double ap) {
  x_ += ap * dx;
  for (int j = 0; j < nb_; ++j) {
    const size_t k = size_t(j);
    S_[k] += ap * dS_[k];
    Sx_[k] = op_.slack(j, x_);
    rP_[k] = S_[k] - Sx_[k];
  }
  if (!factorable(Sx_)) return ap > 0.0;
  feasible_ = res_.feasible = true;
  S_ = std::move(Sx_);
  rP_.clear();
  if (o_.verbosity >= 1) std::fprintf(stderr, "endgame %2d  primal feasible\n", res_.iterations);
  return true;
}

}  // namespace

EndgameResult primal_dual_endgame(const LogDetBarrier& op, const Eigen::VectorXd& c,
                                  const Eigen::VectorXd& x0, Blocks Y, const EndgameOptions& o) {
  return Endgame(op, c, x0, std::move(Y), o).run();
}

std::pair<double, double> best_bound_for(double norm, double min_radius,
                                         const std::vector<DualCertificate>& certificates,
                                         const std::vector<Eigen::VectorXd>& known,
                                         const Eigen::VectorXd& c) {
  double radius = std::max(min_radius, kCertificateRadius * norm);
  std::pair<double, double> best;
  for (size_t pass = 0; pass <= known.size(); ++pass) {
    best = {-kInf, 0.0};
    for (const auto& cert : certificates)
      if (cert.bound(radius) > best.first) best = {cert.bound(radius), cert.floor_at(radius)};
    double needed = radius;
    for (const auto& x : known)
      if (x.norm() > radius && c.dot(x) < best.first)
        needed = std::max(needed, x.norm() / kStaleBound);
    if (needed == radius) break;
    radius = needed;
  }
  return best;
}

}  // namespace filtersynth::synthesis::internal
