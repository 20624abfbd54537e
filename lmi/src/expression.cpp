#include "filtersynth/lmi/expression.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

std::string dims(int r, int c) {
  return std::to_string(r) + "x" + std::to_string(c);
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument(what);
}

bool is_scalar_variable(const Term& t) {
  return t.var && t.var->kind == VariableKind::kScalar;
}

}  // namespace

std::string to_string(VariableKind kind) {
  switch (kind) {
    case VariableKind::kSymmetric:
      return "symmetric";
    case VariableKind::kFull:
      return "full";
    case VariableKind::kDiagonal:
      return "diagonal";
    case VariableKind::kScalar:
      return "scalar";
  }
  return "unknown";
}

int Variable::num_scalars() const {
  switch (kind()) {
    case VariableKind::kSymmetric:
      return rows() * (rows() + 1) / 2;
    case VariableKind::kFull:
      return rows() * cols();
    case VariableKind::kDiagonal:
      return rows();
    case VariableKind::kScalar:
      return 1;
  }
  return 0;
}

Matrix Variable::from_scalars(const Eigen::Ref<const Vector>& s) const {
  if (s.size() != num_scalars()) {
    fail("variable '" + name() + "': " + std::to_string(num_scalars()) + " scalars expected, " +
         std::to_string(s.size()) + " given");
  }
  Matrix X = Matrix::Zero(rows(), cols());
  int k = 0;
  switch (kind()) {
    case VariableKind::kSymmetric:
      for (int j = 0; j < cols(); ++j)
        for (int i = j; i < rows(); ++i, ++k) X(i, j) = X(j, i) = s[k];
      break;
    case VariableKind::kFull:
      for (int j = 0; j < cols(); ++j)
        for (int i = 0; i < rows(); ++i, ++k) X(i, j) = s[k];
      break;
    case VariableKind::kDiagonal:
      for (int i = 0; i < rows(); ++i) X(i, i) = s[i];
      break;
    case VariableKind::kScalar:
      X(0, 0) = s[0];
      break;
  }
  return X;
}

Vector Variable::to_scalars(const Matrix& X) const {
  if (X.rows() != rows() || X.cols() != cols()) {
    fail("variable '" + name() + "': value " + dims(rows(), cols()) + " expected, " +
         dims(int(X.rows()), int(X.cols())) + " given");
  }
  Vector s(num_scalars());
  int k = 0;
  switch (kind()) {
    case VariableKind::kSymmetric:
      for (int j = 0; j < cols(); ++j)
        for (int i = j; i < rows(); ++i) s[k++] = X(i, j);
      break;
    case VariableKind::kFull:
      for (int j = 0; j < cols(); ++j)
        for (int i = 0; i < rows(); ++i) s[k++] = X(i, j);
      break;
    case VariableKind::kDiagonal:
      s = X.diagonal();
      break;
    case VariableKind::kScalar:
      s[0] = X(0, 0);
      break;
  }
  return s;
}

void Parameter::set(double value) {
  if (!std::isfinite(value)) fail("parameter '" + name() + "': finite value expected");
  data_->value = value;
}

double Term::scale() const {
  double s = coeff;
  for (const auto& p : params) s *= p->value;
  return s;
}

Expr::Expr(const Matrix& constant) : rows_(int(constant.rows())), cols_(int(constant.cols())) {
  if (!constant.allFinite()) fail("constant " + dims(rows_, cols_) + ": contains NaN or Inf");
  Term t;
  t.K = constant;
  terms_.push_back(std::move(t));
}

Expr::Expr(const Variable& v) : rows_(v.rows()), cols_(v.cols()) {
  Term t;
  t.var = v.data();
  if (v.kind() == VariableKind::kScalar) {
    t.K = Matrix::Ones(1, 1);
  } else {
    t.L = Matrix::Identity(v.rows(), v.rows());
    t.R = Matrix::Identity(v.cols(), v.cols());
  }
  terms_.push_back(std::move(t));
}

Expr Expr::zero(int rows, int cols) {
  if (rows < 0 || cols < 0) fail("Expr::zero: negative size " + dims(rows, cols));
  return Expr(rows, cols);
}

Expr Expr::identity(int n) {
  return Expr(Matrix(Matrix::Identity(n, n)));
}

bool Expr::is_constant() const {
  for (const auto& t : terms_)
    if (t.var) return false;
  return true;
}

Expr Expr::T() const {
  Expr out(cols_, rows_);
  out.terms_ = terms_;
  for (auto& t : out.terms_) {
    if (t.var && !is_scalar_variable(t)) {
      Matrix L = t.R.transpose();
      t.R = t.L.transpose();
      t.L = std::move(L);
      t.transposed = !t.transposed;
    } else {
      t.K.transposeInPlace();
    }
  }
  return out;
}

Expr& Expr::operator+=(const Expr& other) {
  if (other.empty()) return *this;
  if (empty()) return *this = other;
  if (rows_ != other.rows_ || cols_ != other.cols_) {
    fail("sum: " + dims(rows_, cols_) + " + " + dims(other.rows_, other.cols_));
  }
  terms_.insert(terms_.end(), other.terms_.begin(), other.terms_.end());
  return *this;
}

Expr& Expr::operator-=(const Expr& other) {
  return *this += -other;
}

Expr& Expr::operator*=(double s) {
  if (!std::isfinite(s)) fail("scalar factor: finite value expected");
  for (auto& t : terms_) t.coeff *= s;
  return *this;
}

Matrix Expr::evaluate(const Valuation& values) const {
  Matrix out = Matrix::Zero(rows_, cols_);
  for (const auto& t : terms_) {
    const double s = t.scale();
    if (!t.var) {
      out += s * t.K;
      continue;
    }
    auto it = values.find(t.var->id);
    if (it == values.end()) fail("evaluate: no value for variable '" + t.var->name + "'");
    const Matrix& X = it->second;
    if (X.rows() != t.var->rows || X.cols() != t.var->cols) {
      fail("evaluate: variable '" + t.var->name + "' is " + dims(t.var->rows, t.var->cols) +
           ", value " + dims(int(X.rows()), int(X.cols())) + " given");
    }
    if (is_scalar_variable(t)) {
      out += (s * X(0, 0)) * t.K;
    } else if (t.transposed) {
      out += s * (t.L * X.transpose() * t.R);
    } else {
      out += s * (t.L * X * t.R);
    }
  }
  return out;
}

Expr operator+(Expr a, const Expr& b) {
  return a += b;
}
Expr operator-(Expr a, const Expr& b) {
  return a -= b;
}
Expr operator-(const Expr& a) {
  return -1.0 * a;
}

Expr Expr::left_multiply(const Matrix& m) const {
  const Expr& e = *this;
  if (!m.allFinite()) fail("product M*E: M contains NaN or Inf");
  if (m.cols() == e.rows()) {
    Expr out(int(m.rows()), e.cols());
    out.terms_ = e.terms_;
    for (auto& t : out.terms_) {
      if (t.var && !is_scalar_variable(t)) {
        t.L = m * t.L;
      } else {
        t.K = m * t.K;
      }
    }
    return out;
  }
  if (e.rows() == 1 && e.cols() == 1) return e.right_multiply(m);
  fail("product M*E: " + dims(int(m.rows()), int(m.cols())) + " * " + dims(e.rows(), e.cols()));
}

Expr Expr::right_multiply(const Matrix& m) const {
  const Expr& e = *this;
  if (!m.allFinite()) fail("product E*M: M contains NaN or Inf");
  if (e.cols() == m.rows()) {
    Expr out(e.rows(), int(m.cols()));
    out.terms_ = e.terms_;
    for (auto& t : out.terms_) {
      if (t.var && !is_scalar_variable(t)) {
        t.R = t.R * m;
      } else {
        t.K = t.K * m;
      }
    }
    return out;
  }
  if (e.rows() == 1 && e.cols() == 1) {
    // Scalar expression times a matrix: every term must be constant or a scalar variable.
    Expr out(int(m.rows()), int(m.cols()));
    out.terms_ = e.terms_;
    for (auto& t : out.terms_) {
      if (t.var && !is_scalar_variable(t)) {
        fail("scalar * matrix: the 1x1 expression involves matrix variable '" + t.var->name +
             "', which cannot scale a " + dims(int(m.rows()), int(m.cols())) + " matrix");
      }
      t.K = t.K(0, 0) * m;
    }
    return out;
  }
  fail("product E*M: " + dims(e.rows(), e.cols()) + " * " + dims(int(m.rows()), int(m.cols())));
}

Expr operator*(double s, const Expr& e) {
  Expr out = e;
  out *= s;
  return out;
}

Expr operator*(const Parameter& p, const Expr& e) {
  Expr out = e;
  for (auto& t : out.terms_) t.params.push_back(p.data());
  return out;
}

Expr sym(const Expr& e) {
  if (e.rows() != e.cols())
    fail("sym(E): square E expected, " + dims(e.rows(), e.cols()) + " given");
  return e + e.T();
}

Expr trace(const Expr& e) {
  if (e.rows() != e.cols()) {
    fail("trace(E): square E expected, " + dims(e.rows(), e.cols()) + " given");
  }
  Expr out = Expr::zero(1, 1);
  for (int i = 0; i < e.rows(); ++i) {
    const Matrix row = Matrix::Identity(e.rows(), e.rows()).row(i);
    out += e.left_multiply(row).right_multiply(row.transpose());
  }
  return out;
}

}  // namespace filtersynth::synthesis
