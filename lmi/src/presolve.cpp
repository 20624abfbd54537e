#include "filtersynth/lmi/presolve.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace filtersynth::synthesis {
namespace {

using InnerIt = Eigen::SparseMatrix<double>::InnerIterator;
using RowMask = std::vector<char>;

// -F_ji,SS must have its eigenvalues below -kDefiniteTol ||F_ji,SS||: a face decided from exact
// data, never from rounding (an eigenvalue near 0 means the step is not taken).
constexpr double kDefiniteTol = 1e-10;
// Lifted x_i = t* + max(|t*|, kLiftFloor (1 + ||x||_inf)): strictly above the threshold t*.
constexpr double kLiftFloor = 1e-9;
// Passes over the variables: a step can make an earlier variable monotone, rarely more than once.
constexpr int kMaxPasses = 4;
// Variables named in the report before "...".
constexpr int kNamesReported = 3;

// Rows of block b that the variables with d_i != 0 touch among the alive rows (ascending):
// decided from the sparsity structure, so no rounding enters the face.
std::vector<int> support(const SdpBlock& b, const Eigen::VectorXd& d, const RowMask& alive) {
  std::vector<int> rows;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d[i] == 0.0) continue;
    for (InnerIt it(b.data, int(i)); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      if (it.value() == 0.0 || !alive[size_t(r)] || !alive[size_t(c)]) continue;
      rows.push_back(r);
      rows.push_back(c);
    }
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

// Position of row r in the ascending list idx, or -1.
int position(const std::vector<int>& idx, int r) {
  const auto it = std::lower_bound(idx.begin(), idx.end(), r);
  return it != idx.end() && *it == r ? int(it - idx.begin()) : -1;
}

// Dense sum_i d_i F_i of block b on the ascending rows `idx` (cost: the nonzeros of the moved
// columns, not the block size).
Eigen::MatrixXd combined(const SdpBlock& b, const Eigen::VectorXd& d, const std::vector<int>& idx) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(Eigen::Index(idx.size()), Eigen::Index(idx.size()));
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d[i] == 0.0) continue;
    for (InnerIt it(b.data, int(i)); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      const int pr = position(idx, r), pc = position(idx, c);
      if (pr < 0 || pc < 0) continue;
      M(pr, pc) += d[i] * it.value();
      if (pr != pc) M(pc, pr) += d[i] * it.value();
    }
  }
  return M;
}

std::vector<int> all_rows(int n) {
  std::vector<int> r(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) r[size_t(k)] = k;
  return r;
}

// True when -C is positive definite beyond kDefiniteTol (relative).
bool negative_definite(const Eigen::MatrixXd& C) {
  const double scale = C.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || (C.diagonal().array() >= 0.0).any()) return false;
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C).eigenvalues();
  return ev.maxCoeff() < -kDefiniteTol * scale;
}

// The rows S_j of every block that direction d enters, if sum d_i F_ji is negative definite on
// each of them (and d enters some block).
std::optional<std::vector<std::vector<int>>> face_rows(const SdpProblem& p,
                                                       const Eigen::VectorXd& d,
                                                       const std::vector<RowMask>& alive) {
  std::vector<std::vector<int>> rows(p.blocks.size());
  bool enters = false;
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    rows[j] = support(p.blocks[j], d, alive[j]);
    if (rows[j].empty()) continue;
    enters = true;
    if (!negative_definite(combined(p.blocks[j], d, rows[j]))) return std::nullopt;
  }
  if (!enters) return std::nullopt;
  return rows;
}

Eigen::VectorXd unit(int m, int i) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  e[i] = 1.0;
  return e;
}

bool enters_alive_rows(const SdpProblem& p, int i, const std::vector<RowMask>& alive) {
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    for (InnerIt it(p.blocks[j].data, i); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      if (it.value() != 0.0 && alive[j][size_t(r)] && alive[j][size_t(c)]) return true;
    }
  }
  return false;
}

// Removing these rows must not strand a variable with a cost: that would read as "unbounded"
// although the rows it entered are only satisfiable for a large step along the face.
bool strands_a_cost(const SdpProblem& p, const std::vector<RowMask>& alive_after,
                    const std::vector<char>& alive_var) {
  for (int k = 0; k < p.num_variables(); ++k)
    if (alive_var[size_t(k)] && p.c[k] != 0.0 && !enters_alive_rows(p, k, alive_after)) return true;
  return false;
}

// Takes the step along d if it is a face: zero cost, negative definite on its rows, every moved
// variable left in no remaining row (else d would stay a free direction of the reduced problem),
// no cost stranded.
bool try_face(const SdpProblem& p, const std::string& name, int variable, const Eigen::VectorXd& d,
              std::vector<RowMask>* alive, std::vector<char>* alive_var,
              std::vector<FaceStep>* steps) {
  if (d.size() != p.num_variables() || !d.allFinite()) return false;
  const double tol = 1e-14 * p.c.lpNorm<1>() * d.lpNorm<Eigen::Infinity>();
  if (!(std::abs(p.c.dot(d)) <= tol)) return false;
  for (Eigen::Index i = 0; i < d.size(); ++i)
    if (d[i] != 0.0 && !(*alive_var)[size_t(i)]) return false;
  const auto rows = face_rows(p, d, *alive);
  if (!rows) return false;
  std::vector<RowMask> after = *alive;
  for (size_t j = 0; j < rows->size(); ++j)
    for (int r : (*rows)[j]) after[j][size_t(r)] = 0;
  std::vector<char> vars_after = *alive_var;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d[i] == 0.0) continue;
    if (enters_alive_rows(p, int(i), after)) return false;
    vars_after[size_t(i)] = 0;
  }
  if (strands_a_cost(p, after, vars_after)) return false;
  *alive = std::move(after);
  *alive_var = std::move(vars_after);
  steps->push_back({variable, name, d, *rows});
  return true;
}

// Facial-reduction steps: the builder's hints first, then every monotone free variable, until
// none applies; alive rows and variables are updated in place.
std::vector<FaceStep> reduce_faces(const SdpProblem& p, std::vector<RowMask>* alive,
                                   std::vector<char>* alive_var) {
  std::vector<FaceStep> steps;
  for (const auto& h : p.face_hints) try_face(p, h.name, -1, h.direction, alive, alive_var, &steps);
  for (int pass = 0, changed = 1; changed && pass < kMaxPasses; ++pass) {
    changed = 0;
    for (int i = 0; i < p.num_variables(); ++i)
      if ((*alive_var)[size_t(i)] && p.c[i] == 0.0)
        changed |= int(try_face(p, p.variable_name(i), i, unit(p.num_variables(), i), alive,
                                alive_var, &steps));
  }
  return steps;
}

// Block b restricted to the rows `rows` and the variable columns `kept` (and F0, the last).
SdpBlock restrict_block(const SdpBlock& b, const std::vector<int>& rows,
                        const std::vector<int>& kept, int m) {
  std::vector<int> pos(size_t(b.size), -1);
  for (size_t k = 0; k < rows.size(); ++k) pos[size_t(rows[k])] = int(k);
  SdpBlock nb;
  nb.name = b.name;
  nb.size = int(rows.size());
  nb.diagonal = b.diagonal;
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k <= kept.size(); ++k) {
    const int src = k < kept.size() ? kept[k] : m;
    for (InnerIt it(b.data, src); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      if (pos[size_t(r)] < 0 || pos[size_t(c)] < 0) continue;
      t.emplace_back(int(SdpBlock::packed_index(pos[size_t(r)], pos[size_t(c)])), int(k),
                     it.value());
    }
  }
  nb.data.resize(Eigen::Index(nb.size) * (nb.size + 1) / 2, Eigen::Index(kept.size() + 1));
  nb.data.setFromTriplets(t.begin(), t.end());
  return nb;
}

std::vector<int> rows_of(const RowMask& alive) {
  std::vector<int> r;
  for (size_t k = 0; k < alive.size(); ++k)
    if (alive[k]) r.push_back(int(k));
  return r;
}

std::string face_report(const SdpProblem& p, const std::vector<FaceStep>& faces) {
  std::string names;
  std::vector<int> per_block(p.blocks.size(), 0);
  for (size_t s = 0; s < faces.size(); ++s) {
    if (s < size_t(kNamesReported)) names += (s ? ", " : "") + faces[s].name;
    for (size_t j = 0; j < p.blocks.size(); ++j) per_block[j] += int(faces[s].rows[j].size());
  }
  if (faces.size() > size_t(kNamesReported)) names += ", ...";
  std::string where;
  for (size_t j = 0; j < p.blocks.size(); ++j)
    if (per_block[j] > 0)
      where += std::string(where.empty() ? "" : ", ") + std::to_string(per_block[j]) +
               " of block '" + p.blocks[j].name + "'";
  return std::string(kFacialReductionReport) + " " + std::to_string(faces.size()) +
         " recession direction(s) at zero cost (" + names +
         ") removed with the rows they alone make feasible (" + where +
         "), lifted after the solve (Finsler's lemma: same objective, strictly feasible)";
}

// Threshold t* above which F + t C is negative definite on K u S, given F_KK < 0 and C_SS < 0
// supported on S; nullopt if F_KK is not negative definite.
std::optional<double> lift_threshold(const SdpBlock& b, const Eigen::MatrixXd& C,
                                     const Eigen::VectorXd& x, const std::vector<int>& K,
                                     const std::vector<int>& S) {
  const Eigen::MatrixXd F = b.value(x);
  auto sub = [](const Eigen::MatrixXd& M, const std::vector<int>& r, const std::vector<int>& c) {
    Eigen::MatrixXd out(Eigen::Index(r.size()), Eigen::Index(c.size()));
    for (size_t a = 0; a < r.size(); ++a)
      for (size_t k = 0; k < c.size(); ++k) out(Eigen::Index(a), Eigen::Index(k)) = M(r[a], c[k]);
    return out;
  };
  Eigen::MatrixXd T = sub(F, S, S);
  if (!K.empty() && !b.diagonal) {
    const Eigen::LLT<Eigen::MatrixXd> negA(-sub(F, K, K));
    if (negA.info() != Eigen::Success) return std::nullopt;
    const Eigen::MatrixXd B = sub(F, K, S);
    T += B.transpose() * negA.solve(B);  // F_SS - F_SK F_KK^{-1} F_KS
  }                                      // a diagonal block's rows do not couple: K does not enter
  const Eigen::LLT<Eigen::MatrixXd> L(-sub(C, S, S));
  if (L.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd Li = L.matrixL().solve(Eigen::MatrixXd::Identity(T.rows(), T.cols()));
  const Eigen::MatrixXd M = Li * T * Li.transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()))
      .eigenvalues()
      .maxCoeff();
}

std::vector<int> merged(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace

Eigen::VectorXd Presolved::to_original(const Eigen::VectorXd& reduced) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(original_size);
  for (size_t k = 0; k < kept.size(); ++k) x[kept[k]] = reduced[Eigen::Index(k)];
  std::vector<std::vector<int>> current = kept_rows;
  for (auto step = faces.rbegin(); step != faces.rend(); ++step) {
    std::optional<double> t;
    bool liftable = true;
    for (size_t j = 0; j < step->rows.size() && liftable; ++j) {
      if (step->rows[j].empty()) continue;
      const SdpBlock& b = original.blocks[j];
      const auto tj = lift_threshold(b, combined(b, step->direction, all_rows(b.size)), x,
                                     current[j], step->rows[j]);
      liftable = tj.has_value();
      if (tj) t = std::max(t.value_or(*tj), *tj);
    }
    if (liftable && t)
      x += (*t + std::max(std::abs(*t), kLiftFloor * (1.0 + x.lpNorm<Eigen::Infinity>()))) *
           step->direction;
    for (size_t j = 0; j < step->rows.size(); ++j) current[j] = merged(current[j], step->rows[j]);
  }
  return x;
}

Eigen::VectorXd Presolved::to_reduced(const Eigen::VectorXd& full) const {
  if (full.size() != original_size) return {};
  Eigen::VectorXd x(Eigen::Index(kept.size()));
  for (size_t k = 0; k < kept.size(); ++k) x[Eigen::Index(k)] = full[kept[k]];
  return x;
}

std::vector<Eigen::MatrixXd> Presolved::to_original_dual(
    const std::vector<Eigen::MatrixXd>& reduced, bool diagonal_as_column) const {
  if (reduced.size() != kept_blocks.size()) return {};
  if (faces.empty()) return reduced;  // same blocks, same rows
  std::vector<Eigen::MatrixXd> out;
  for (const auto& b : original.blocks) {
    const bool column = b.diagonal && diagonal_as_column;
    out.push_back(Eigen::MatrixXd::Zero(b.size, column ? 1 : b.size));
  }
  for (size_t k = 0; k < reduced.size(); ++k) {
    const int j = kept_blocks[k];
    const std::vector<int>& r = kept_rows[size_t(j)];
    const bool column = original.blocks[size_t(j)].diagonal && diagonal_as_column;
    if (reduced[k].rows() != Eigen::Index(r.size()) ||
        reduced[k].cols() != (column ? 1 : Eigen::Index(r.size())))
      return {};
    for (size_t a = 0; a < r.size(); ++a) {
      if (column) {
        out[size_t(j)](r[a], 0) = reduced[k](Eigen::Index(a), 0);
        continue;
      }
      for (size_t c = 0; c < r.size(); ++c)
        out[size_t(j)](r[a], r[c]) = reduced[k](Eigen::Index(a), Eigen::Index(c));
    }
  }
  return out;
}

Presolved presolve(const SdpProblem& p, bool facial_reduction) {
  Presolved out;
  const int m = p.num_variables();
  out.original_size = m;
  std::vector<RowMask> alive;
  for (const auto& b : p.blocks) alive.emplace_back(size_t(b.size), 1);
  std::vector<char> alive_var(size_t(m), 1);
  if (facial_reduction) out.faces = reduce_faces(p, &alive, &alive_var);
  bool any_row = false;
  for (const auto& a : alive) any_row = any_row || std::count(a.begin(), a.end(), 1) > 0;
  if (!any_row) {  // nothing would be left to solve: keep the problem whole
    out.faces.clear();
    for (auto& a : alive) std::fill(a.begin(), a.end(), 1);
    std::fill(alive_var.begin(), alive_var.end(), 1);
  }
  int unused = 0;
  for (int i = 0; i < m; ++i) {
    if (!alive_var[size_t(i)]) continue;
    if (enters_alive_rows(p, i, alive)) {
      out.kept.push_back(i);
      continue;
    }
    if (p.c[i] != 0.0) {
      out.unbounded = "variable " + p.variable_name(i) + " has cost " + std::to_string(p.c[i]) +
                      " and enters no constraint: the objective is unbounded below";
      return out;
    }
    ++unused;
  }
  for (const auto& a : alive) out.kept_rows.push_back(rows_of(a));
  if (out.faces.empty() && unused == 0) {
    out.problem = p;
    for (size_t j = 0; j < p.blocks.size(); ++j) out.kept_blocks.push_back(int(j));
    return out;
  }
  out.problem.c.resize(Eigen::Index(out.kept.size()));
  for (size_t k = 0; k < out.kept.size(); ++k) out.problem.c[Eigen::Index(k)] = p.c[out.kept[k]];
  out.problem.c0 = p.c0;
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    if (out.kept_rows[j].empty()) continue;
    out.kept_blocks.push_back(int(j));
    out.problem.blocks.push_back(restrict_block(p.blocks[j], out.kept_rows[j], out.kept, m));
  }
  if (!p.variable_names.empty())
    for (int k : out.kept) out.problem.variable_names.push_back(p.variable_names[size_t(k)]);
  if (!out.faces.empty()) {
    out.original = p;
    out.report = face_report(p, out.faces);
  }
  if (unused > 0)
    out.report += std::string(out.report.empty() ? "" : "; ") + "removed " +
                  std::to_string(unused) +
                  " variable(s) that enter no block and have no cost (fixed at 0)";
  return out;
}

SdpResult lift_result(const Presolved& pre, const SdpProblem& original, SdpResult reduced) {
  SdpResult r = std::move(reduced);
  r.presolve = pre.report + (r.presolve.empty() || pre.report.empty() ? "" : "; ") + r.presolve;
  if (!r.farkas.empty()) {
    r.farkas = pre.to_original_dual(r.farkas);
    if (!r.farkas.empty()) r.farkas_check = check_farkas(original, &r.farkas);
  }
  if (r.x.size() != pre.problem.num_variables() || r.x.size() == 0) return r;
  r.x = pre.to_original(r.x);
  r.objective = original.c.dot(r.x) + original.c0;
  if (r.dual_bound > -1e300) r.suboptimality = std::max(0.0, r.objective - r.dual_bound);
  r.margins = compute_margins(original, r.x);
  if (!r.is_success()) return r;
  const MarginCheck mc = check_margins(r.margins);
  if (mc.violated) {
    r.status = SolutionStatus::kNumericalError;
    r.message = "the lifted point (presolve) is not feasible: " + mc.summary;
  } else if (mc.near_zero && r.status == SolutionStatus::kSolved) {
    r.status = SolutionStatus::kSolvedInaccurate;
    r.message += "; the lifted point is feasible only to within rounding: " + mc.summary;
  }
  return r;
}

bool settles_problem(const SdpResult& r) {
  switch (r.status) {
    case SolutionStatus::kSolved:
    case SolutionStatus::kSolvedInaccurate:
    case SolutionStatus::kInfeasible:
    case SolutionStatus::kUnbounded:
    case SolutionStatus::kInvalidInput:
      return true;
    default:
      break;
  }
  return r.x.size() > 0 && !r.margins.empty() &&
         std::all_of(r.margins.begin(), r.margins.end(),
                     [](const LmiMargin& m) { return m.strictly_satisfied(); });
}

SdpResult prefer_settled(SdpResult reduced, SdpResult whole) {
  if (!settles_problem(whole)) {
    reduced.message +=
        "; the whole problem (no facial reduction) ended " + to_string(whole.status) + " too";
    reduced.seconds += whole.seconds;
    return reduced;
  }
  whole.presolve = "facial reduction tried first and undone (the reduced problem ended " +
                   to_string(reduced.status) + ")" +
                   (whole.presolve.empty() ? "" : "; " + whole.presolve);
  whole.seconds += reduced.seconds;
  whole.iterations += reduced.iterations;
  return whole;
}

}  // namespace filtersynth::synthesis
