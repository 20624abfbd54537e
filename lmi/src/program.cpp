#include "filtersynth/lmi/program.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

std::string dims(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + "x" + std::to_string(c);
}
[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument(what);
}

std::string block_name(const std::string& lmi, int i, int j, const std::string& label) {
  std::string s = "LMI '" + lmi + "' block (" + std::to_string(i) + "," + std::to_string(j) + ")";
  if (!label.empty()) s += " '" + label + "'";
  return s;
}

using Triplet = Eigen::Triplet<double>;

// Positions (p, q) of the ones in the k-th basis matrix E_k of a variable.
void basis_positions(const detail::VariableData& v, int k, std::vector<std::pair<int, int>>& out) {
  out.clear();
  switch (v.kind) {
    case VariableKind::kSymmetric: {
      int j = 0, remaining = k;
      while (remaining >= v.rows - j) remaining -= v.rows - j++;
      const int i = j + remaining;
      out.emplace_back(i, j);
      if (i != j) out.emplace_back(j, i);
      break;
    }
    case VariableKind::kFull:
      out.emplace_back(k % v.rows, k / v.rows);
      break;
    case VariableKind::kDiagonal:
      out.emplace_back(k, k);
      break;
    case VariableKind::kScalar:
      out.emplace_back(0, 0);
      break;
  }
}

int num_scalars(const detail::VariableData& v) {
  switch (v.kind) {
    case VariableKind::kSymmetric:
      return v.rows * (v.rows + 1) / 2;
    case VariableKind::kFull:
      return v.rows * v.cols;
    case VariableKind::kDiagonal:
      return v.rows;
    case VariableKind::kScalar:
      return 1;
  }
  return 0;
}

// Adds sign * expr, placed at (ro, co) of an N x N matrix stored column-major (row index r + N c),
// to the triplets; with mirror, also its transpose at (co, ro). Column = scalar variable index,
// or `constant_col` for the constant part.
void accumulate(const Expr& e, double sign, int ro, int co, bool mirror, int N,
                const std::vector<int>& offsets, const void* owner, int constant_col,
                std::vector<Triplet>& out) {
  auto put = [&](int r, int c, int col, double v) {
    if (v == 0.0) return;
    out.emplace_back(int(ro + r + Eigen::Index(N) * (co + c)), col, v);
    if (mirror) out.emplace_back(int(co + c + Eigen::Index(N) * (ro + r)), col, v);
  };
  std::vector<std::pair<int, int>> pos;
  for (const Term& t : e.terms()) {
    const double s = sign * t.scale();
    if (!std::isfinite(s)) fail("term coefficient is not finite (check the parameters' values)");
    if (s == 0.0) continue;
    if (t.var && t.var->owner != owner) {
      fail("variable '" + t.var->name + "' belongs to another program");
    }
    if (!t.var || t.var->kind == VariableKind::kScalar) {
      const int col = t.var ? offsets[t.var->id] : constant_col;
      for (int c = 0; c < t.K.cols(); ++c)
        for (int r = 0; r < t.K.rows(); ++r) put(r, c, col, s * t.K(r, c));
      continue;
    }
    const auto& v = *t.var;
    const int ns = num_scalars(v);
    for (int k = 0; k < ns; ++k) {
      basis_positions(v, k, pos);
      for (auto [p, q] : pos) {
        if (t.transposed) std::swap(p, q);
        // L E_pq R = L(:, p) R(q, :).
        for (int c = 0; c < t.R.cols(); ++c) {
          const double rv = t.R(q, c);
          if (rv == 0.0) continue;
          for (int r = 0; r < t.L.rows(); ++r) put(r, c, offsets[v.id] + k, s * t.L(r, p) * rv);
        }
      }
    }
  }
}

Relation make(const BlockMatrix& m, Sense s) {
  return Relation{m, s};
}
Relation make(const Expr& e, int zero, Sense s) {
  if (zero != 0)
    fail("matrix inequality: right-hand side 0 expected, " + std::to_string(zero) + " given");
  BlockMatrix m(1);
  m.set(0, 0, e);
  return Relation{m, s};
}

}  // namespace

BlockMatrix::BlockMatrix(int n) : n_(n) {
  if (n < 1) fail("BlockMatrix: at least 1 block row expected, " + std::to_string(n) + " given");
}

BlockMatrix& BlockMatrix::set(int i, int j, const Expr& e, std::string label) {
  if (i < 0 || j < 0 || i >= n_ || j >= n_) {
    fail("BlockMatrix::set: block (" + std::to_string(i) + "," + std::to_string(j) +
         ") outside a " + std::to_string(n_) + "x" + std::to_string(n_) + " block matrix");
  }
  Expr stored = i <= j ? e : e.T();
  const int a = std::min(i, j), b = std::max(i, j);
  for (const auto& en : entries_) {
    if (en.i == a && en.j == b) {
      fail("BlockMatrix::set: block (" + std::to_string(a) + "," + std::to_string(b) +
           ") given twice (directly or through its symmetric counterpart)");
    }
  }
  entries_.push_back(Entry{a, b, std::move(stored), std::move(label)});
  return *this;
}

std::vector<int> BlockMatrix::block_sizes(const std::string& name) const {
  std::vector<int> size(n_, -1);
  std::vector<std::string> source(n_);
  auto claim = [&](int k, int s, const Entry& en, const char* what) {
    if (size[k] == -1) {
      size[k] = s;
      source[k] = block_name(name, en.i, en.j, en.label);
    } else if (size[k] != s) {
      fail(block_name(name, en.i, en.j, en.label) + ": " + what + " " + std::to_string(size[k]) +
           " expected (from " + source[k] + "), " + std::to_string(s) + " given");
    }
  };
  for (const auto& en : entries_) {
    if (en.expr.empty()) continue;
    if (en.i == en.j && en.expr.rows() != en.expr.cols()) {
      fail(block_name(name, en.i, en.j, en.label) + ": diagonal block must be square, " +
           dims(en.expr.rows(), en.expr.cols()) + " given");
    }
    claim(en.i, en.expr.rows(), en, "rows");
    claim(en.j, en.expr.cols(), en, "columns");
  }
  for (int k = 0; k < n_; ++k) {
    if (size[k] <= 0) {
      fail("LMI '" + name + "': size of block row " + std::to_string(k) +
           " cannot be inferred (every block in row and column " + std::to_string(k) +
           " is empty)");
    }
  }
  return size;
}

Relation operator<(const BlockMatrix& m, int zero) {
  if (zero != 0) fail("matrix inequality: right-hand side 0 expected");
  return make(m, Sense::kNegativeDefinite);
}
Relation operator<=(const BlockMatrix& m, int zero) {
  if (zero != 0) fail("matrix inequality: right-hand side 0 expected");
  return make(m, Sense::kNegativeSemidefinite);
}
Relation operator>(const BlockMatrix& m, int zero) {
  if (zero != 0) fail("matrix inequality: right-hand side 0 expected");
  return make(m, Sense::kPositiveDefinite);
}
Relation operator>=(const BlockMatrix& m, int zero) {
  if (zero != 0) fail("matrix inequality: right-hand side 0 expected");
  return make(m, Sense::kPositiveSemidefinite);
}
Relation operator<(const Expr& e, int zero) {
  return make(e, zero, Sense::kNegativeDefinite);
}
Relation operator<=(const Expr& e, int zero) {
  return make(e, zero, Sense::kNegativeSemidefinite);
}
Relation operator>(const Expr& e, int zero) {
  return make(e, zero, Sense::kPositiveDefinite);
}
Relation operator>=(const Expr& e, int zero) {
  return make(e, zero, Sense::kPositiveSemidefinite);
}
Relation operator<(const Expr& a, const Expr& b) {
  return make(a - b, 0, Sense::kNegativeDefinite);
}
Relation operator>(const Expr& a, const Expr& b) {
  return make(a - b, 0, Sense::kPositiveDefinite);
}

Matrix VariableLayout::value(const Variable& v, const Vector& x) const {
  const int id = v.data()->id;
  if (id < 0 || id >= int(variables.size()) || variables[id].data() != v.data()) {
    fail("variable '" + v.name() + "' is not a variable of this program");
  }
  if (x.size() != num_scalars) {
    fail("solution vector: " + std::to_string(num_scalars) + " entries expected, " +
         std::to_string(x.size()) + " given");
  }
  return v.from_scalars(x.segment(offsets[id], v.num_scalars()));
}

Valuation VariableLayout::valuation(const Vector& x) const {
  Valuation out;
  for (const auto& v : variables) out.emplace(v.data()->id, value(v, x));
  return out;
}

Variable Program::add_variable(const std::string& name, VariableKind kind, int rows, int cols) {
  if (name.empty()) fail("variable: a non-empty name expected");
  if (rows < 1 || cols < 1)
    fail("variable '" + name + "': positive size expected, " + dims(rows, cols) + " given");
  for (const auto& v : variables_) {
    if (v.name() == name) fail("variable '" + name + "': name already used");
  }
  auto d = std::make_shared<detail::VariableData>(
      detail::VariableData{name, kind, rows, cols, int(variables_.size()), this});
  variables_.push_back(Variable(std::move(d)));
  return variables_.back();
}

Variable Program::symmetric(const std::string& name, int n) {
  return add_variable(name, VariableKind::kSymmetric, n, n);
}
Variable Program::full(const std::string& name, int rows, int cols) {
  return add_variable(name, VariableKind::kFull, rows, cols);
}
Variable Program::diagonal(const std::string& name, int n) {
  return add_variable(name, VariableKind::kDiagonal, n, n);
}
Variable Program::scalar(const std::string& name) {
  return add_variable(name, VariableKind::kScalar, 1, 1);
}

Parameter Program::parameter(const std::string& name, double value) {
  if (name.empty()) fail("parameter: a non-empty name expected");
  if (!std::isfinite(value)) fail("parameter '" + name + "': finite value expected");
  if (find_parameter(name)) fail("parameter '" + name + "': name already used");
  parameters_.push_back(
      Parameter(std::make_shared<detail::ParameterData>(detail::ParameterData{name, value})));
  return parameters_.back();
}

std::optional<Parameter> Program::find_parameter(const std::string& name) const {
  for (const auto& p : parameters_)
    if (p.name() == name) return p;
  return std::nullopt;
}

const Lmi& Program::add(const std::string& name, const Relation& rel, double margin) {
  if (name.empty()) fail("LMI: a non-empty name expected");
  for (const auto& l : lmis_) {
    if (l.name == name) fail("LMI '" + name + "': name already used");
  }
  if (!std::isfinite(margin) || margin < 0.0) {
    fail("LMI '" + name + "': margin >= 0 expected, " + std::to_string(margin) + " given");
  }
  if (margin > 0.0 && !is_strict(rel.sense)) {
    fail("LMI '" + name + "': a margin applies to strict inequalities (< or >) only");
  }
  Lmi l{name, rel.matrix, rel.sense, margin, rel.matrix.block_sizes(name), 0};
  for (int s : l.block_sizes) l.size += s;
  lmis_.push_back(std::move(l));
  return lmis_.back();
}

void Program::minimize(const Expr& objective) {
  if (objective.rows() != 1 || objective.cols() != 1) {
    fail("objective: 1x1 expression expected, " + dims(objective.rows(), objective.cols()) +
         " given");
  }
  objective_ = objective;
  maximize_ = false;
}

void Program::maximize(const Expr& objective) {
  minimize(-objective);
  maximize_ = true;
}

VariableLayout Program::layout() const {
  VariableLayout out;
  out.variables = variables_;
  for (const auto& v : variables_) {
    out.offsets.push_back(out.num_scalars);
    out.num_scalars += v.num_scalars();
  }
  return out;
}

void Program::add_face_hint(const std::string& name,
                            const std::vector<std::pair<Variable, Matrix>>& direction) {
  for (const auto& [v, M] : direction) {
    if (v.data()->owner != this)
      fail("face hint '" + name + "': variable '" + v.name() + "' belongs to another program");
    if (M.rows() != v.rows() || M.cols() != v.cols())
      fail("face hint '" + name + "': " + v.name() + " is " + std::to_string(v.rows()) + "x" +
           std::to_string(v.cols()) + ", a " + std::to_string(M.rows()) + "x" +
           std::to_string(M.cols()) + " direction given");
  }
  face_hints_.emplace_back(name, direction);
}

SdpProblem Program::canonicalize() const {
  if (lmis_.empty()) fail("program: at least one LMI expected, none given");
  const VariableLayout lay = layout();
  const int m = lay.num_scalars;
  SdpProblem p;
  p.c = Vector::Zero(m);
  for (const auto& v : variables_) {
    for (int k = 0; k < v.num_scalars(); ++k) {
      std::string n = v.name();
      if (v.kind() != VariableKind::kScalar) {
        std::vector<std::pair<int, int>> pos;
        basis_positions(*v.data(), k, pos);
        n += "(" + std::to_string(pos[0].first) + "," + std::to_string(pos[0].second) + ")";
      }
      p.variable_names.push_back(std::move(n));
    }
  }
  {
    std::vector<Triplet> t;
    accumulate(objective_, 1.0, 0, 0, false, 1, lay.offsets, this, m, t);
    for (const auto& tr : t) {
      if (tr.col() == m)
        p.c0 += tr.value();
      else
        p.c[tr.col()] += tr.value();
    }
  }
  for (const auto& lmi : lmis_) {
    const int N = lmi.size;
    std::vector<int> off(lmi.block_sizes.size(), 0);
    for (size_t k = 1; k < off.size(); ++k) off[k] = off[k - 1] + lmi.block_sizes[k - 1];
    const bool negative =
        lmi.sense == Sense::kNegativeDefinite || lmi.sense == Sense::kNegativeSemidefinite;
    std::vector<Triplet> t;
    for (const auto& en : lmi.matrix.entries()) {
      if (en.expr.empty()) continue;
      if (en.expr.rows() != lmi.block_sizes[en.i] || en.expr.cols() != lmi.block_sizes[en.j]) {
        fail(block_name(lmi.name, en.i, en.j, en.label) + ": " +
             dims(lmi.block_sizes[en.i], lmi.block_sizes[en.j]) + " expected, " +
             dims(en.expr.rows(), en.expr.cols()) + " given");
      }
      accumulate(en.expr, negative ? 1.0 : -1.0, off[en.i], off[en.j], en.i != en.j, N, lay.offsets,
                 this, m, t);
    }
    if (lmi.margin > 0.0) {
      for (int a = 0; a < N; ++a) t.emplace_back(int(a + Eigen::Index(N) * a), m, lmi.margin);
    }
    const Eigen::Index NN = Eigen::Index(N) * N;
    Eigen::SparseMatrix<double> A(NN, m + 1), At(NN, m + 1);
    A.setFromTriplets(t.begin(), t.end());
    for (auto& tr : t) tr = Triplet(int((tr.row() % N) * N + tr.row() / N), tr.col(), tr.value());
    At.setFromTriplets(t.begin(), t.end());
    // Symmetry of the diagonal blocks: E - E' must vanish relative to E's entries.
    const Eigen::SparseMatrix<double> D = A - At;
    for (int k = 0; k <= m; ++k) {
      double scale = 0.0, asym = 0.0;
      Eigen::Index where = -1;
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
        scale = std::max(scale, std::abs(it.value()));
      for (Eigen::SparseMatrix<double>::InnerIterator it(D, k); it; ++it) {
        if (std::abs(it.value()) > asym) {
          asym = std::abs(it.value());
          where = it.row();
        }
      }
      if (asym > 1e-12 * std::max(scale, 1e-300) && asym > 0.0) {
        const int r = int(where % N);
        int bi = 0;
        while (bi + 1 < int(off.size()) && off[bi + 1] <= r) ++bi;
        std::string label;
        for (const auto& en : lmi.matrix.entries())
          if (en.i == bi && en.j == bi) label = en.label;
        fail(block_name(lmi.name, bi, bi, label) + ": diagonal block is not symmetric in its " +
             (k == m ? std::string("constant part") : "coefficient of " + p.variable_names[k]) +
             " (largest |E - E'| = " + std::to_string(asym) + ")");
      }
    }
    std::vector<Triplet> packed;
    const Eigen::SparseMatrix<double> S = 0.5 * (A + At);
    for (int k = 0; k <= m; ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(S, k); it; ++it) {
        const int r = int(it.row() % N), c = int(it.row() / N);
        if (r <= c && it.value() != 0.0)
          packed.emplace_back(int(SdpBlock::packed_index(r, c)), k, it.value());
      }
    }
    SdpBlock b;
    b.name = lmi.name;
    b.size = N;
    b.data.resize(Eigen::Index(N) * (N + 1) / 2, m + 1);
    b.data.setFromTriplets(packed.begin(), packed.end());
    b.data.prune([](Eigen::Index, Eigen::Index, double v) { return v != 0.0; });
    b.data.makeCompressed();
    p.blocks.push_back(std::move(b));
  }
  for (const auto& [name, direction] : face_hints_) {
    SdpProblem::FaceHint h{name, Vector::Zero(m)};
    for (const auto& [v, M] : direction)
      h.direction.segment(lay.offsets[size_t(v.data()->id)], v.num_scalars()) = v.to_scalars(M);
    p.face_hints.push_back(std::move(h));
  }
  p.validate();
  return p;
}

Matrix Program::evaluate_lmi(int k, const Vector& x) const {
  if (k < 0 || k >= int(lmis_.size()))
    fail("evaluate_lmi: LMI index " + std::to_string(k) + " out of range");
  const Lmi& lmi = lmis_[k];
  const Valuation val = layout().valuation(x);
  std::vector<int> off(lmi.block_sizes.size(), 0);
  for (size_t b = 1; b < off.size(); ++b) off[b] = off[b - 1] + lmi.block_sizes[b - 1];
  Matrix E = Matrix::Zero(lmi.size, lmi.size);
  for (const auto& en : lmi.matrix.entries()) {
    if (en.expr.empty()) continue;
    const Matrix B = en.expr.evaluate(val);
    E.block(off[en.i], off[en.j], B.rows(), B.cols()) += B;
    if (en.i != en.j) E.block(off[en.j], off[en.i], B.cols(), B.rows()) += B.transpose();
  }
  return E;
}

}  // namespace filtersynth::synthesis
