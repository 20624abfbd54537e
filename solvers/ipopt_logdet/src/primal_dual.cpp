#include "primal_dual.hpp"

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
// Fraction of the distance to the boundary a step may cover.
constexpr double kStepFraction = 0.98;
// Gap reductions smaller than this factor over kStallWindow iterations count as a stall.
constexpr double kStallFactor = 0.5;
constexpr int kStallWindow = 4;
// Below this smallest eig(Y S) / mu the corrector aims at a point nearer the central path.
constexpr double kPoorCentrality = 1e-2;
constexpr double kRecentre = 0.5;
// Static regularisation of the Jacobi-scaled Schur complement (unit diagonal).
constexpr double kStaticDelta = 1e-10;
// Iterative refinement rounds on the Newton system, at most.
constexpr int kRefinements = 8;
// The certificate's ball: ||x|| <= R with R = kRadiusFactor ||x|| (at least min_radius).
constexpr double kRadiusFactor = 10.0;

// NT scaling of one block at (S, Y): W S W = Y, W = G G', G' S G = G^-1 Y G^-T = diag(v).
struct Scaling {
  bool diagonal = false;
  Eigen::MatrixXd L;  // chol(S), lower (dense)
  Eigen::MatrixXd G;  // dense: L^-T U D^{1/4};  diagonal: sqrt(w) as a column
  Eigen::MatrixXd W;  // dense: G G';           diagonal: w = sqrt(y/s) as a column
  Eigen::VectorXd v;  // sqrt of the eigenvalues of Y S
  Eigen::MatrixXd
      LY;  // chol(Y), lower (dense; empty if Y fails Cholesky), for the dual step length
};

bool nt_scaling(bool diagonal, const Eigen::MatrixXd& S, const Eigen::MatrixXd& Y, Scaling* sc) {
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
  const Eigen::MatrixXd K = sc->L.transpose() * Y * sc->L;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (K + K.transpose()));
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0)) return false;
  const Eigen::VectorXd d = eig.eigenvalues();
  sc->v = d.cwiseSqrt();
  // G = L^-T U D^{1/4}
  sc->G = sc->L.transpose().triangularView<Eigen::Upper>().solve(
      eig.eigenvectors() * d.cwiseSqrt().cwiseSqrt().asDiagonal());
  sc->W.noalias() = sc->G * sc->G.transpose();
  Eigen::LLT<Eigen::MatrixXd> ly(Y);
  sc->LY = ly.info() == Eigen::Success ? Eigen::MatrixXd(ly.matrixL()) : Eigen::MatrixXd();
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
  Eigen::LLT<Eigen::MatrixXd> llt;
  double delta = 0.0;

  bool factor(const Eigen::MatrixXd& M) {
    D = jacobi_scaling(M.diagonal());
    Eigen::MatrixXd Ms = D.asDiagonal() * M * D.asDiagonal();
    delta = kStaticDelta;
    Ms.diagonal().array() += delta;
    llt.compute(Ms);
    for (; llt.info() != Eigen::Success && delta < 1e-2; delta *= 100.0) {
      Ms.diagonal().array() += 99.0 * delta;
      llt.compute(Ms);
    }
    return llt.info() == Eigen::Success;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    return D.asDiagonal() * llt.solve(D.asDiagonal() * b);
  }
};

}  // namespace

EndgameResult primal_dual_endgame(const LogDetBarrier& op, const Eigen::VectorXd& c,
                                  const Eigen::VectorXd& x0, Blocks Y, const EndgameOptions& o) {
  const Clock::time_point start = Clock::now();
  const int nb = op.num_blocks(), m = int(c.size());
  int n = 0;
  for (int j = 0; j < nb; ++j) n += op.block_size(j);
  EndgameResult res;
  Eigen::VectorXd x = x0;
  const size_t nbs = size_t(nb);
  Blocks S(nbs), dS(nbs), dY(nbs), Rc(nbs);
  for (int j = 0; j < nb; ++j) S[size_t(j)] = op.slack(j, x);
  std::vector<Scaling> sc(nbs);
  std::vector<double> gaps;
  SchurSolver schur;
  Eigen::MatrixXd M;
  res.x = x;
  res.objective = c.dot(x);
  BallCone ball;
  const bool has_ball = o.ball_radius > 0.0 && o.ball_dual.size() == m + 1;
  if (has_ball) {
    ball.R = o.ball_radius;
    ball.z = o.ball_dual;
  }
  Eigen::VectorXd rc_ball, dz;  // the ball's right-hand side and dual step
  Eigen::VectorXd dS_x;         // the last primal direction dx (the ball's du = (0, dx))
  auto tail = [m](const Eigen::VectorXd& v) { return Eigen::VectorXd(v.tail(m)); };
  auto lift = [m](const Eigen::VectorXd& v) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m + 1);
    u.tail(m) = v;
    return u;
  };

  // Gram matrix [tr(F_i F_k)] of the constraint map, for the dual projection of the certificate.
  SchurSolver gram;
  {
    Blocks I(nbs);
    for (int j = 0; j < nb; ++j) {
      const int N = op.block_size(j);
      I[size_t(j)] = op.block_is_diagonal(j) ? Eigen::MatrixXd(Eigen::MatrixXd::Ones(N, 1))
                                             : Eigen::MatrixXd(Eigen::MatrixXd::Identity(N, N));
    }
    Eigen::MatrixXd Gm;
    op.scaled_hessian(I, &Gm);
    gram.factor(Gm);
  }
  // dx for the right-hand side R_c, then dS, dY (and dz for the ball). The dual equation
  // A*(dY) - dz_bar = r_D decides the dual residual of every later iterate, and M's smallest
  // eigenvalue falls like mu on degenerate LMIs: iterative refinement with A* applied to the dY
  // actually formed, then the Gram projection, keep that residual at rounding level.
  auto form_dY = [&](const Eigen::VectorXd& dx) {
    if (has_ball) dz = rc_ball - ball.apply_W2(lift(dx));
    for (int j = 0; j < nb; ++j) {
      const size_t k = size_t(j);
      dS[k] = -op.apply(j, dx);
      if (sc[k].diagonal) {
        dY[k] = Rc[k].array() - sc[k].W.array().square() * dS[k].array();
      } else {
        dY[k] = Rc[k] - sc[k].W * dS[k] * sc[k].W;
        dY[k] = (0.5 * (dY[k] + dY[k].transpose())).eval();
      }
    }
  };
  auto adjoint = [&](const Blocks& Ys) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(m);
    for (int j = 0; j < nb; ++j) op.add_adjoint(j, Ys[size_t(j)], &a);
    return a;
  };
  // Dual equation residual of a direction: r_D - (A*(dY) - dz_bar).
  auto defect_of = [&](const Eigen::VectorXd& rD) {
    Eigen::VectorXd d = rD - adjoint(dY);
    if (has_ball) d += tail(dz);
    return d;
  };
  auto direction = [&](const Eigen::VectorXd& rD) {
    Eigen::VectorXd rhs = rD - adjoint(Rc);
    if (has_ball) rhs += tail(rc_ball);
    Eigen::VectorXd dx = schur.solve(rhs);
    form_dY(dx);
    // Refinement rounds until the defect stops shrinking by half (at most kRefinements).
    double last = kInf;
    for (int round = 0; round < kRefinements; ++round) {
      const Eigen::VectorXd defect = defect_of(rD);
      const double size = defect.norm();
      if (o.verbosity >= 2)
        std::fprintf(stderr, "   refine %d  |defect| %.3e  |rD| %.3e\n", round, size, rD.norm());
      if (!(size < 0.5 * last)) break;
      last = size;
      const Eigen::VectorXd before = dx;
      dx += schur.solve(defect);
      form_dY(dx);
      if (!dx.allFinite()) {
        dx = before;
        form_dY(dx);
        break;
      }
    }
    // What refinement could not remove (the regularisation acts on directions along which
    // M is singular) is projected out in the Frobenius metric, with the constant Gram matrix.
    {
      const Eigen::VectorXd defect = defect_of(rD);
      const Eigen::VectorXd z = gram.solve(defect);
      if (z.allFinite())
        for (int j = 0; j < nb; ++j) dY[size_t(j)] += op.apply(j, z);
    }
    dS_x = dx;
    return dx;
  };
  // Step lengths to the boundary for S and Y along dS, dY.
  auto steps = [&](double* ap, double* ad) {
    *ap = kInf;
    *ad = kInf;
    for (int j = 0; j < nb; ++j) {
      const size_t k = size_t(j);
      if (sc[k].diagonal) {
        *ap = std::min(*ap, max_step_diagonal(S[k].col(0), dS[k].col(0)));
        *ad = std::min(*ad, max_step_diagonal(Y[k].col(0), dY[k].col(0)));
      } else {
        *ap = std::min(*ap, max_step_dense(sc[k].L, dS[k]));
        *ad = std::min(*ad, sc[k].LY.size() > 0 ? max_step_dense(sc[k].LY, dY[k]) : 0.0);
      }
    }
    if (has_ball) {
      *ap = std::min(*ap, BallCone::max_step(ball.u(x), lift(dS_x)));
      *ad = std::min(*ad, BallCone::max_step(ball.z, dz));
    }
  };

  for (;; ++res.iterations) {
    // Certificates of the current pair: Y itself, and Y + A(z) with (A*A) z = -r, the nearest
    // (Frobenius) point on the dual affine set, which removes the residual that the Newton steps
    // leave (their Schur complement loses accuracy like 1/mu) when it keeps Y positive
    // semidefinite.
    const double radius = has_ball ? ball.R : std::max(o.min_radius, kRadiusFactor * x.norm());
    const double zu = has_ball ? ball.z.dot(ball.u(x)) : 0.0;  // z'u, the ball's complementarity
    // r = c + A*(Y) - z_bar and tr(Y S) + z'u of a dual point.
    auto residual = [&](const Blocks& Yc) {
      Eigen::VectorXd rr = c + adjoint(Yc);
      if (has_ball) rr -= tail(ball.z);
      return rr;
    };
    auto complementarity = [&](const Blocks& Yc) {
      double v = zu;
      for (int j = 0; j < nb; ++j) v += inner(op.block_is_diagonal(j), Yc[size_t(j)], S[size_t(j)]);
      return v;
    };
    auto certify = [&](const Blocks& Yc, const Eigen::VectorXd& rr, double ys_c) {
      if (has_ball && ball.z[0] < ball.z.tail(m).norm()) return;  // z outside the dual cone
      double fl = 0.0;
      for (int j = 0; j < nb; ++j) fl += Yc[size_t(j)].norm() * op.block_scale(j, x);
      const double bound = c.dot(x) - (ys_c + x.dot(rr) + radius * rr.norm());
      if (std::isfinite(bound) && bound > res.bound) {
        res.bound = bound;
        res.floor = double(n) * std::numeric_limits<double>::epsilon() * fl;
        res.certified = true;
      }
    };
    const Eigen::VectorXd r = residual(Y);
    const double ys = complementarity(Y);
    certify(Y, r, ys);
    {
      Blocks Yp = Y;
      for (int round = 0; round < 2; ++round) {
        const Eigen::VectorXd g = gram.solve(-residual(Yp));
        if (!g.allFinite()) break;
        for (int j = 0; j < nb; ++j) Yp[size_t(j)] += op.apply(j, g);
      }
      bool psd = true;
      for (int j = 0; j < nb && psd; ++j) {
        const Eigen::MatrixXd& y = Yp[size_t(j)];
        psd = op.block_is_diagonal(j) ? (y.col(0).array() >= 0.0).all()
                                      : Eigen::LLT<Eigen::MatrixXd>(y).info() == Eigen::Success;
      }
      if (psd) certify(Yp, residual(Yp), complementarity(Yp));
    }
    const double best_gap = res.objective - res.bound;
    gaps.push_back(best_gap);
    if (o.verbosity >= 1) {
      double ynorm = 0.0;
      for (const auto& y : Y) ynorm = std::max(ynorm, y.norm());
      std::fprintf(
          stderr,
          "endgame %2d  obj %+.12e  gap %.3e  mu %.3e  dual-res %.2e  |x| %.2e  |Y| %.2e  R %.2e\n",
          res.iterations, c.dot(x), best_gap, ys / (n + (has_ball ? 1 : 0)), r.norm(), x.norm(),
          ynorm, radius);
    }
    if (best_gap <= o.gap_target(res.objective)) {
      res.converged = true;
      res.detail = "gap target reached";
      break;
    }
    if (best_gap <= res.floor) {
      res.detail = "gap at rounding level";
      break;
    }
    if (res.iterations >= o.max_iterations) {
      res.detail = "iteration limit";
      break;
    }
    if (std::chrono::duration<double>(Clock::now() - start).count() > o.time_limit) {
      res.detail = "time limit";
      break;
    }
    if (int(gaps.size()) > kStallWindow &&
        best_gap > kStallFactor * gaps[gaps.size() - 1 - kStallWindow]) {
      res.detail = "stalled";
      break;
    }
    const double mu = ys / (n + (has_ball ? 1 : 0));
    bool ok = !has_ball || ball.scale(x);
    for (int j = 0; j < nb && ok; ++j)
      ok = nt_scaling(op.block_is_diagonal(j), S[size_t(j)], Y[size_t(j)], &sc[size_t(j)]);
    if (!ok) {
      res.detail = "scaling failed (S or Y not positive definite to working accuracy)";
      break;
    }
    // Centrality: the spread of eig(Y S) / mu. Far from the central path the Newton system loses
    // accuracy first; the step then leans on centering (sigma >= kRecentre).
    double lo = kInf, hi = 0.0;
    for (const auto& q : sc) {
      lo = std::min(lo, q.v.minCoeff());
      hi = std::max(hi, q.v.maxCoeff());
    }
    lo = lo * lo / mu;
    hi = hi * hi / mu;
    if (o.verbosity >= 2)
      std::fprintf(stderr, "   centrality: eig(YS)/mu in [%.3e, %.3e]\n", lo, hi);
    Blocks W(nbs);
    for (int j = 0; j < nb; ++j) W[size_t(j)] = sc[size_t(j)].W;
    op.scaled_hessian(W, &M);
    if (has_ball) ball.add_schur(&M);
    if (!schur.factor(M)) {
      res.detail = "Schur complement factorisation failed";
      break;
    }
    const Eigen::VectorXd rD = -r;
    // Predictor.
    for (int j = 0; j < nb; ++j) Rc[size_t(j)] = -Y[size_t(j)];
    if (has_ball) rc_ball = -ball.z;
    direction(rD);
    double ap = 0.0, ad = 0.0;
    steps(&ap, &ad);
    ap = std::min(1.0, ap);
    ad = std::min(1.0, ad);
    double ys_aff = 0.0;
    for (int j = 0; j < nb; ++j) {
      const size_t k = size_t(j);
      ys_aff += inner(sc[k].diagonal, Y[k] + ad * dY[k], S[k] + ap * dS[k]);
    }
    if (has_ball) ys_aff += (ball.z + ad * dz).dot(ball.u(x + ap * dS_x));
    double sigma = std::clamp(std::pow(std::max(ys_aff, 0.0) / ys, 3.0), 0.0, 1.0);
    if (lo < kPoorCentrality) sigma = std::max(sigma, kRecentre);
    // Corrector: R = 2 sigma mu I - 2 V^2 - (dY^ dS^ + dS^ dY^), H_ab = R_ab / (v_a + v_b), R_c = G
    // H G'.
    for (int j = 0; j < nb; ++j) {
      const size_t k = size_t(j);
      const Scaling& s = sc[k];
      if (s.diagonal) {
        const Eigen::ArrayXd v = s.v.array(), g2 = s.W.col(0).array();
        const Eigen::ArrayXd dSh = g2 * dS[k].col(0).array();  // G' dS G = w dS
        const Eigen::ArrayXd dYh = -v - dSh;
        const Eigen::ArrayXd R = 2.0 * sigma * mu - 2.0 * v * v - 2.0 * dYh * dSh;
        Rc[k] = (g2 * R / (2.0 * v)).matrix();
      } else {
        const Eigen::MatrixXd dSh = s.G.transpose() * dS[k] * s.G;
        Eigen::MatrixXd dYh = -dSh;
        dYh.diagonal() -= s.v;
        Eigen::MatrixXd R = -(dYh * dSh + dSh * dYh);
        R.diagonal().array() += 2.0 * sigma * mu - 2.0 * s.v.array().square();
        for (Eigen::Index a = 0; a < R.rows(); ++a)
          for (Eigen::Index b = 0; b < R.cols(); ++b) R(a, b) /= s.v[a] + s.v[b];
        Rc[k] = s.G * R * s.G.transpose();
        Rc[k] = (0.5 * (Rc[k] + Rc[k].transpose())).eval();
      }
    }
    if (has_ball) {
      // v = sigma mu e - lambda o lambda - (W du) o (W^-1 dz), W^-1 dz = -lambda - W du
      // (predictor).
      const Eigen::VectorXd Wdu = ball.apply_W(lift(dS_x));
      Eigen::VectorXd v = -BallCone::jordan(ball.lambda, ball.lambda) -
                          BallCone::jordan(Wdu, Eigen::VectorXd(-ball.lambda - Wdu));
      v[0] += sigma * mu;
      rc_ball = ball.apply_W(ball.jordan_solve(v));
    }
    const Eigen::VectorXd dx = direction(rD);
    steps(&ap, &ad);
    if (o.verbosity >= 2)
      std::fprintf(stderr, "   sigma %.3e  steps %.3e %.3e  delta %.1e\n", sigma, ap, ad,
                   schur.delta);
    ap = std::min(1.0, kStepFraction * ap);
    ad = std::min(1.0, kStepFraction * ad);
    // Primal step: S is recomputed from x (so S = -F(x) holds exactly); a step whose recomputed
    // slack fails its Cholesky factorisation (rounding at the boundary) is halved.
    bool moved = false;
    for (int tries = 0; tries < 30 && !moved; ++tries, ap *= 0.5) {
      const Eigen::VectorXd xn = x + ap * dx;
      Blocks Sn(nbs);
      bool pd = !has_ball || xn.norm() < ball.R;
      for (int j = 0; j < nb && pd; ++j) {
        Sn[size_t(j)] = op.slack(j, xn);
        if (op.block_is_diagonal(j)) {
          pd = (Sn[size_t(j)].col(0).array() > 0.0).all();
        } else {
          pd = Eigen::LLT<Eigen::MatrixXd>(Sn[size_t(j)]).info() == Eigen::Success;
        }
      }
      if (pd) {
        x = xn;
        S = std::move(Sn);
        moved = true;
      }
    }
    for (int j = 0; j < nb; ++j) Y[size_t(j)] += ad * dY[size_t(j)];
    if (has_ball) ball.z += ad * dz;
    if (!moved && !(ad > 0.0)) {
      res.detail = "no step possible";
      break;
    }
    res.iterates.push_back(x);
    res.x = x;
    res.objective = c.dot(x);
    if (o.stop && o.stop(x)) {
      res.stopped = true;
      res.detail = "stop predicate";
      ++res.iterations;
      break;
    }
  }
  return res;
}

}  // namespace filtersynth::synthesis::internal
