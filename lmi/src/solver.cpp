#include "filtersynth/lmi/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace filtersynth::synthesis {
namespace {

// lambda_max, rounding level and binding diagonal block of a symmetric matrix.
LmiMargin margin_of(const std::string& name, const Matrix& F, const std::vector<int>& block_sizes,
                    bool diagonal) {
  LmiMargin mg;
  mg.name = name;
  mg.rounding = kRoundingFactor * std::numeric_limits<double>::epsilon() * F.norm();
  if (diagonal) {
    Eigen::Index k = 0;
    mg.max_eigenvalue = F.diagonal().maxCoeff(&k);
    return mg;
  }
  Eigen::SelfAdjointEigenSolver<Matrix> es(F);
  const Eigen::Index top = F.rows() - 1;
  mg.max_eigenvalue = es.eigenvalues()[top];
  const Vector v = es.eigenvectors().col(top);
  double best = -1.0;
  int off = 0;
  for (size_t b = 0; b < block_sizes.size(); ++b) {
    const double mass = v.segment(off, block_sizes[b]).squaredNorm();
    if (mass > best) {
      best = mass;
      mg.binding_block = int(b);
    }
    off += block_sizes[b];
  }
  return mg;
}

// The Jacobi-scaled definiteness test of LmiMargin (see its doc comment).
void add_scaled_margin(const SdpBlock& b, const Eigen::VectorXd& x, LmiMargin* mg) {
  const Matrix F = b.value(x);
  const Matrix Fabs = b.absolute_value_bound(x);
  const Vector d = jacobi_scaling(F.diagonal());
  const Matrix Fs = d.asDiagonal() * F * d.asDiagonal();
  mg->scaled_max_eigenvalue =
      b.diagonal ? Fs.diagonal().maxCoeff()
                 : Eigen::SelfAdjointEigenSolver<Matrix>(Fs, Eigen::EigenvaluesOnly)
                       .eigenvalues()
                       .maxCoeff();
  mg->scaled_rounding = kRoundingFactor * std::numeric_limits<double>::epsilon() *
                        (d.asDiagonal() * Fabs * d.asDiagonal()).norm();
}

}  // namespace

std::string to_string(SolutionStatus s) {
  switch (s) {
    case SolutionStatus::kNotSolved:
      return "not-solved";
    case SolutionStatus::kSolved:
      return "solved";
    case SolutionStatus::kSolvedInaccurate:
      return "solved-inaccurate";
    case SolutionStatus::kInfeasible:
      return "infeasible";
    case SolutionStatus::kUnbounded:
      return "unbounded";
    case SolutionStatus::kIterationLimit:
      return "iteration-limit";
    case SolutionStatus::kNumericalError:
      return "numerical-error";
    case SolutionStatus::kInvalidInput:
      return "invalid-input";
  }
  return "unknown";
}

std::vector<LmiMargin> compute_margins(const SdpProblem& p, const Eigen::VectorXd& x) {
  std::vector<LmiMargin> out;
  for (const auto& b : p.blocks) {
    out.push_back(margin_of(b.name, b.value(x), {b.size}, b.diagonal));
    add_scaled_margin(b, x, &out.back());
  }
  return out;
}

namespace {

// lambda_max of F and its rounding level (the plain test of margin_of()), eigenvalues only.
std::pair<double, double> plain_maximum(const SdpBlock& b, const Matrix& F) {
  const double lmax = b.diagonal ? F.diagonal().maxCoeff()
                                 : Eigen::SelfAdjointEigenSolver<Matrix>(F, Eigen::EigenvaluesOnly)
                                       .eigenvalues()[F.rows() - 1];
  return {lmax, kRoundingFactor * std::numeric_limits<double>::epsilon() * F.norm()};
}

}  // namespace

BlockMaxima block_maxima(const SdpProblem& p, const Eigen::VectorXd& x) {
  BlockMaxima out;
  for (const auto& b : p.blocks) out.push_back(plain_maximum(b, b.value(x)));
  return out;
}

bool clear_by(const SdpProblem& p, const Eigen::VectorXd& x, double room) {
  for (const auto& b : p.blocks) {
    LmiMargin mg;
    std::tie(mg.max_eigenvalue, mg.rounding) = plain_maximum(b, b.value(x));
    if (mg.clear_by(room)) continue;
    add_scaled_margin(b, x, &mg);
    if (!mg.clear_by(room)) return false;
  }
  return true;
}

std::optional<PullBack> pull_into_interior(const SdpProblem& p,
                                           const std::vector<Eigen::VectorXd>& candidates,
                                           Eigen::VectorXd* x, double room) {
  std::vector<BlockMaxima> maxima;
  for (const auto& xk : candidates) maxima.push_back(block_maxima(p, xk));
  return pull_into_interior(p, candidates, maxima, x, room);
}

std::optional<PullBack> pull_into_interior(const SdpProblem& p,
                                           const std::vector<Eigen::VectorXd>& candidates,
                                           const std::vector<BlockMaxima>& candidate_maxima,
                                           Eigen::VectorXd* x, double room) {
  if (candidate_maxima.size() != candidates.size())
    throw std::invalid_argument("pull_into_interior: one block_maxima per candidate expected, " +
                                std::to_string(candidate_maxima.size()) + " for " +
                                std::to_string(candidates.size()) + " found");
  const auto at_x = block_maxima(p, *x);
  double best_cost = std::numeric_limits<double>::infinity();
  std::optional<PullBack> best;
  for (int k = int(candidates.size()) - 1; k >= 0; --k) {
    const BlockMaxima& at_k = candidate_maxima[size_t(k)];
    if (at_k.size() != at_x.size())
      throw std::invalid_argument("pull_into_interior: block_maxima of another problem (" +
                                  std::to_string(at_k.size()) + " blocks, " +
                                  std::to_string(at_x.size()) + " expected)");
    double t = 0.0;
    bool inside = true;
    for (size_t j = 0; j < at_x.size() && inside; ++j) {
      const double level = room * std::max(at_x[j].second, at_k[j].second);
      const double e = at_x[j].first, lk = at_k[j].first;
      inside = lk < -level && !std::isnan(e);  // a NaN at either end decides nothing
      if (inside && e > -level) t = std::max(t, (e + level) / (e - lk));
    }
    if (!inside) continue;
    const double cost = t * p.c.dot(candidates[size_t(k)] - *x);
    if (cost < best_cost) best_cost = cost, best = PullBack{t, k};
  }
  if (best) *x += best->step * (candidates[size_t(best->from)] - *x);
  return best;
}

MarginCheck check_margins(const std::vector<LmiMargin>& margins) {
  MarginCheck out;
  const LmiMargin* worst = nullptr;
  for (const auto& mg : margins) {
    out.violated = out.violated || (mg.max_eigenvalue > mg.rounding && !mg.strictly_satisfied());
    out.near_zero = out.near_zero || !mg.strictly_satisfied();
    if (!worst || mg.max_eigenvalue > worst->max_eigenvalue) worst = &mg;
  }
  if (worst) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "': lambda_max %.3e (rounding %.1e)", worst->max_eigenvalue,
                  worst->rounding);
    out.summary = "block '" + worst->name + buf;
  }
  return out;
}

Matrix ProgramResult::value(const Variable& v) const {
  if (!is_success()) {
    throw std::invalid_argument("variable '" + v.name() +
                                "': no value, the solve ended with status " +
                                to_string(sdp.status));
  }
  return layout.value(v, sdp.x);
}

bool ProgramResult::is_feasible_point() const {
  if (sdp.x.size() != layout.num_scalars || sdp.x.size() == 0 || sdp.margins.empty()) return false;
  for (const auto& mg : sdp.margins)
    if (!mg.strictly_satisfied()) return false;
  return true;
}

Matrix ProgramResult::point_value(const Variable& v) const {
  if (!is_feasible_point())
    throw std::invalid_argument("variable '" + v.name() +
                                "': the solve returned no strictly feasible point (status " +
                                to_string(sdp.status) + ")");
  return layout.value(v, sdp.x);
}

ProgramResult solve(const Program& program, const SdpSolver& solver) {
  return solve(program, solver, Eigen::VectorXd());
}

ProgramResult solve(const Program& program, const SdpSolver& solver, const Eigen::VectorXd& hint) {
  ProgramResult out;
  out.layout = program.layout();
  SdpProblem p;
  try {
    p = program.canonicalize();
  } catch (const std::invalid_argument& e) {
    out.sdp.status = SolutionStatus::kInvalidInput;
    out.sdp.message = e.what();
    return out;
  }
  out.sdp = hint.size() == p.num_variables() && hint.allFinite() ? solver.solve_from(p, hint)
                                                                 : solver.solve(p);
  if (out.sdp.x.size() != out.layout.num_scalars) return out;
  // Re-check every LMI from the program's own expressions, in the canonical sign convention.
  std::vector<LmiMargin> margins;
  for (size_t k = 0; k < program.lmis().size(); ++k) {
    const Lmi& l = program.lmis()[k];
    Matrix E = program.evaluate_lmi(int(k), out.sdp.x);
    const bool negative =
        l.sense == Sense::kNegativeDefinite || l.sense == Sense::kNegativeSemidefinite;
    if (!negative) E = -E;
    E.diagonal().array() += l.margin;
    margins.push_back(margin_of(l.name, E, l.block_sizes, false));
  }
  // Jacobi-scaled test with an entrywise rounding bound, from the canonical blocks (same LMIs).
  for (auto& mg : margins)
    for (const auto& b : p.blocks)
      if (b.name == mg.name) add_scaled_margin(b, out.sdp.x, &mg);
  if (out.sdp.is_success()) {
    for (const auto& mg : margins) {
      if (!mg.strictly_satisfied()) {
        out.sdp.status = SolutionStatus::kNumericalError;
        out.sdp.message = "independent check of LMI '" + mg.name + "' failed: lambda_max " +
                          std::to_string(mg.max_eigenvalue) + " >= 0 (block " +
                          std::to_string(mg.binding_block) + ")";
      }
    }
  }
  out.sdp.margins = std::move(margins);
  const double obj = out.sdp.objective;
  out.objective = program.is_maximization() ? -obj : obj;
  return out;
}

}  // namespace filtersynth::synthesis
