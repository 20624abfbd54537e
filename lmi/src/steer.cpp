// Steering a point off the boundary at constant objective: lmi/solver.hpp, steer_into_interior.
#include "filtersynth/lmi/jacobi.hpp"
#include "filtersynth/lmi/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace filtersynth::synthesis {
namespace {

// Rounds of linearise-and-correct, at most: each round's first-order step leaves a second-order
// error (the squared step over the eigenvalue gaps), far below the room when the step is small.
constexpr int kSteerRounds = 4;
// The eigenvalues steered are aimed kSteerAim times the room below 0, so that a second-order
// error of the step leaves them clear.
constexpr double kSteerAim = 1.5;
// Eigenvalues above -kWatchWindow times the room are watched: a step at constant objective has to
// raise some eigenvalue on the dual's range (tr(Y A(d)) = -c'd = 0), and on thm1_n16_2 the
// least-norm step that lowered the one at rounding level raised one at -1e-9 through 0. A watched
// eigenvalue that the step would raise above -room is held at -kSteerAim room (an active set).
constexpr double kWatchWindow = 1e6;
// Active-set rounds of one linearisation, at most.
constexpr int kActiveRounds = 8;
// More eigenvalues than this at rounding level: a face too thick for a few linear conditions.
constexpr int kMaxSteered = 12;
// A steered point farther than this (relative to 1 + ||x0||) from x0 is declined: the step is a
// correction at rounding level, and a point moved far would be certified over a larger ball.
constexpr double kMaxSteerShift = 1e-6;
// Watched eigenvalues per block, at most (the nearest to 0): each keeps its eigenvector.
constexpr size_t kMaxWatched = 64;
// Conditions whose Gram matrix has a relative eigenvalue below this are dependent on c (or on
// each other): the objective cannot stay constant while they move, and steering gives up.
constexpr double kDependentConditions = 1e-10;

// One condition of the step d: sum_i d_i (u' F_i w) = target.
struct Condition {
  Eigen::VectorXd g;
  double target = 0.0;
};

// A watched eigenvalue of block `block` with eigenvector v: lambda + v' A(d) v is its first-order
// value after the step d; tau the room. Its condition's m pairings are formed only if it is held.
struct Watched {
  size_t block = 0;
  Eigen::VectorXd v;
  double lambda = 0.0, tau = 0.0;
  bool held = false;
};

// u' F_i w for every variable i of block b (packed upper triangle; an off-diagonal entry (r, c)
// stands for F(r, c) = F(c, r)).
Eigen::VectorXd pairing(const SdpBlock& b, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                        int m) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i)
    for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, i); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      out[i] += it.value() * (r == c ? u[r] * w[r] : u[r] * w[c] + u[c] * w[r]);
    }
  return out;
}

// Block b at x: the eigenvalues above -room (room times the block's rounding level) must move to
// -kSteerAim room with their eigenvectors' span kept, V' F(x + d) V = diag(targets) to first order
// (one condition per entry, pushed to *conds); those down to -kWatchWindow room are watched.
// *clear: no eigenvalue above -room. false when more than kMaxSteered are.
bool block_conditions(const SdpBlock& b, size_t block, const Eigen::VectorXd& x, double room, int m,
                      std::vector<Condition>* conds, std::vector<Watched>* watched, bool* clear) {
  const Eigen::MatrixXd F = b.value(x);
  const double tau = room * kRoundingFactor * std::numeric_limits<double>::epsilon() * F.norm();
  Eigen::VectorXd lambda;
  Eigen::MatrixXd V;  // eigenvectors (dense blocks; a diagonal block's are the unit vectors)
  if (b.diagonal) {
    lambda = F.diagonal();
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(F);
    lambda = es.eigenvalues();
    V = es.eigenvectors();
  }
  const auto vec = [&](Eigen::Index k) {
    return b.diagonal ? Eigen::VectorXd(Eigen::VectorXd::Unit(b.size, k))
                      : Eigen::VectorXd(V.col(k));
  };
  std::vector<Eigen::Index> hot, near;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    if (!(lambda[k] < -tau)) {  // not clear (0 is not clear of a zero level; NaN is not clear)
      hot.push_back(k);
    } else if (lambda[k] > -kWatchWindow * tau) {
      near.push_back(k);
    }
  }
  if (int(hot.size()) > kMaxSteered) return false;
  *clear = *clear && hot.empty();
  if (near.size() > kMaxWatched) {
    std::partial_sort(near.begin(), near.begin() + long(kMaxWatched), near.end(),
                      [&](Eigen::Index a, Eigen::Index c) { return lambda[a] > lambda[c]; });
    near.resize(kMaxWatched);
  }
  for (const Eigen::Index k : near) {
    watched->push_back({block, vec(k), lambda[k], tau, false});
  }
  for (size_t a = 0; a < hot.size(); ++a)
    for (size_t q = a; q < hot.size() && (q == a || !b.diagonal); ++q) {
      const double target = q == a ? -kSteerAim * tau - lambda[hot[a]] : 0.0;
      conds->push_back({pairing(b, vec(hot[a]), vec(hot[q]), m), target});
    }
  return true;
}

// The least-norm d with c'd = 0 and every condition met: d = P G mu, (G' P G) mu = targets,
// P = I - c c' / c'c. Empty when the conditions are dependent on c or on each other.
Eigen::VectorXd least_step(const Eigen::VectorXd& c, const std::vector<Condition>& conds) {
  const Eigen::Index m = c.size(), q = Eigen::Index(conds.size());
  Eigen::MatrixXd PG(m, q);
  Eigen::VectorXd t(q);
  const double cc = c.squaredNorm();
  for (Eigen::Index k = 0; k < q; ++k) {
    PG.col(k) = conds[size_t(k)].g;
    if (cc > 0.0) PG.col(k) -= c * (c.dot(PG.col(k)) / cc);
    t[k] = conds[size_t(k)].target;
  }
  const Eigen::MatrixXd N = PG.transpose() * PG;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(N);
  const double top = es.eigenvalues().maxCoeff();
  if (!(top > 0.0) || es.eigenvalues().minCoeff() < kDependentConditions * top) return {};
  const Eigen::VectorXd mu = es.eigenvectors() * (es.eigenvalues().cwiseInverse().asDiagonal() *
                                                  (es.eigenvectors().transpose() * t));
  return PG * mu;
}

// One linearised step: the least-norm step for the conditions, with every watched eigenvalue that
// it would raise above -tau held at -kSteerAim tau, until none is (kActiveRounds at most).
Eigen::VectorXd active_set_step(const SdpProblem& p, std::vector<Condition> conds,
                                std::vector<Watched> watched) {
  const int m = p.num_variables();
  Eigen::VectorXd d;
  for (int round = 0; round < kActiveRounds; ++round) {
    d = least_step(p.c, conds);
    if (d.size() == 0) return d;
    std::vector<Eigen::MatrixXd> Ad(p.blocks.size());  // A_j(d), formed for watched blocks
    bool added = false;
    for (auto& w : watched) {
      if (w.held) continue;
      const SdpBlock& b = p.blocks[w.block];
      if (Ad[w.block].size() == 0) Ad[w.block] = b.linear_value(d);
      if (w.lambda + w.v.dot(Ad[w.block] * w.v) > -w.tau) {
        conds.push_back({pairing(b, w.v, w.v, m), -kSteerAim * w.tau - w.lambda});
        w.held = added = true;
      }
    }
    if (!added) return d;
  }
  return d;
}

}  // namespace

std::optional<Eigen::VectorXd> steer_into_interior(const SdpProblem& p, const Eigen::VectorXd& x0,
                                                   double room) {
  const int m = p.num_variables();
  if (x0.size() != m || !x0.allFinite()) return std::nullopt;
  Eigen::VectorXd x = x0;
  for (int round = 0; round <= kSteerRounds; ++round) {
    std::vector<Condition> conds;
    std::vector<Watched> watched;
    bool clear = true;
    for (size_t j = 0; j < p.blocks.size(); ++j)
      if (!block_conditions(p.blocks[j], j, x, room, m, &conds, &watched, &clear))
        return std::nullopt;
    if (clear) return x;
    if (round == kSteerRounds) break;
    const Eigen::VectorXd d = active_set_step(p, std::move(conds), std::move(watched));
    if (d.size() != m || !d.allFinite()) return std::nullopt;
    x += d;
    if ((x - x0).norm() > kMaxSteerShift * (1.0 + x0.norm())) return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace filtersynth::synthesis
