#pragma once
// Affine matrix expressions in matrix decision variables: the language LMIs are written in.
//
// An expression is a sum of terms, each one of
//   coeff * p1 * ... * pk * K                 (constant; K a dense matrix)
//   coeff * p1 * ... * pk * x * K             (x a scalar variable)
//   coeff * p1 * ... * pk * L * X * R         (X a matrix variable, or X' when transposed)
// where p1..pk are named parameters. Parameters are read when a problem is canonicalised, so a
// parameter's value can change and the problem be re-solved without rebuilding it.

#include <Eigen/Dense>

#include <memory>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace filtersynth::synthesis {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

/// Structure of a matrix decision variable; decides how many free scalars it has.
enum class VariableKind {
  kSymmetric,  ///< n x n, X = X'; n(n+1)/2 scalars (lower triangle, column by column).
  kFull,       ///< m x n, no structure; m*n scalars (column-major).
  kDiagonal,   ///< n x n diagonal; n scalars.
  kScalar,     ///< 1 x 1; one scalar.
};

/// Human-readable name of a variable kind ("symmetric", "full", ...).
std::string to_string(VariableKind kind);

namespace detail {
struct VariableData {
  std::string name;
  VariableKind kind;
  int rows;
  int cols;
  int id;  ///< Position in the owning program's variable list.
  const void* owner;
};
struct ParameterData {
  std::string name;
  double value;
};
}  // namespace detail

/// A matrix decision variable. Cheap to copy (shared handle); created by Program.
class Variable {
 public:
  /// The name given at creation, used in error messages and results.
  const std::string& name() const { return data_->name; }
  VariableKind kind() const { return data_->kind; }
  int rows() const { return data_->rows; }
  int cols() const { return data_->cols; }
  /// Number of free scalars (see VariableKind).
  int num_scalars() const;
  /// Matrix value of this variable from its free scalars (size num_scalars()).
  /// @throws std::invalid_argument if the size is wrong.
  Matrix from_scalars(const Eigen::Ref<const Vector>& scalars) const;
  /// Inverse of from_scalars (reads the lower triangle of symmetric matrices).
  Vector to_scalars(const Matrix& value) const;

  const std::shared_ptr<const detail::VariableData>& data() const { return data_; }

 private:
  friend class Program;
  explicit Variable(std::shared_ptr<const detail::VariableData> d) : data_(std::move(d)) {}
  std::shared_ptr<const detail::VariableData> data_;
};

/// A named real parameter (alpha, lambda, ...). Its current value is read when the problem is
/// canonicalised, so set() then re-solve needs no rebuild. Cheap to copy (shared handle).
class Parameter {
 public:
  const std::string& name() const { return data_->name; }
  double value() const { return data_->value; }
  /// @throws std::invalid_argument if value is NaN or infinite.
  void set(double value);
  const std::shared_ptr<detail::ParameterData>& data() const { return data_; }

 private:
  friend class Program;
  explicit Parameter(std::shared_ptr<detail::ParameterData> d) : data_(std::move(d)) {}
  std::shared_ptr<detail::ParameterData> data_;
};

/// One term of an affine expression (see the file comment).
struct Term {
  double coeff = 1.0;
  std::vector<std::shared_ptr<const detail::ParameterData>> params;
  std::shared_ptr<const detail::VariableData> var;  ///< Null for a constant term.
  bool transposed = false;                          ///< Matrix variables: L * X' * R.
  Matrix L, R;                                      ///< Matrix variables only.
  Matrix K;                                         ///< Constant and scalar-variable terms.

  /// coeff times the current values of the parameters.
  double scale() const;
};

/// Values of variables, keyed by variable id, used to evaluate expressions.
using Valuation = std::unordered_map<int, Matrix>;

/// An affine matrix expression (see the file comment). Dimension errors throw
/// std::invalid_argument naming the operation and both sizes.
class Expr {
 public:
  /// The 0 x 0 empty expression; adding anything to it yields that thing.
  Expr() = default;
  /// A constant. @throws std::invalid_argument if it holds NaN or Inf.
  Expr(const Matrix& constant);  // NOLINT(google-explicit-constructor): constants read naturally.
  /// The variable itself.
  Expr(const Variable& v);  // NOLINT(google-explicit-constructor)

  static Expr zero(int rows, int cols);
  static Expr identity(int n);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  bool empty() const { return rows_ == 0 && cols_ == 0; }
  const std::vector<Term>& terms() const { return terms_; }
  /// True when no term involves a variable.
  bool is_constant() const;

  /// Transpose.
  Expr T() const;

  Expr& operator+=(const Expr& other);
  Expr& operator-=(const Expr& other);
  Expr& operator*=(double s);

  /// Value with the given variable values and the parameters' current values.
  /// @throws std::invalid_argument if a variable has no value or a value of the wrong size.
  Matrix evaluate(const Valuation& values) const;

  /// M * E. If E is 1x1 and M's columns do not match, this is scalar scaling (M times the
  /// scalar E), allowed only when E involves no matrix variable.
  /// @throws std::invalid_argument on a dimension mismatch, naming both sizes.
  Expr left_multiply(const Matrix& m) const;
  /// E * M, with the same scalar rule.
  Expr right_multiply(const Matrix& m) const;

  friend Expr operator*(double s, const Expr& e);
  friend Expr operator*(const Parameter& p, const Expr& e);

 private:
  Expr(int rows, int cols) : rows_(rows), cols_(cols) {}
  int rows_ = 0;
  int cols_ = 0;
  std::vector<Term> terms_;
};

Expr operator+(Expr a, const Expr& b);
Expr operator-(Expr a, const Expr& b);
Expr operator-(const Expr& a);
/// Expr or Variable: the operand types of the constant products below. They are templates so that
/// Matrix * Matrix stays Eigen's product (no implicit conversion to Expr takes part).
template <class E>
concept ExprLike = std::is_same_v<E, Expr> || std::is_same_v<E, Variable>;
/// Left multiplication by a constant (see Expr::left_multiply).
template <ExprLike E>
Expr operator*(const Matrix& m, const E& e) {
  return Expr(e).left_multiply(m);
}
/// Right multiplication by a constant (see Expr::right_multiply).
template <ExprLike E>
Expr operator*(const E& e, const Matrix& m) {
  return Expr(e).right_multiply(m);
}
Expr operator*(double s, const Expr& e);
inline Expr operator*(const Expr& e, double s) {
  return s * e;
}
/// Parameter times expression: the term's value follows the parameter.
Expr operator*(const Parameter& p, const Expr& e);
inline Expr operator*(const Expr& e, const Parameter& p) {
  return p * e;
}

/// sym(E) = E + E' (the paper's notation). @throws std::invalid_argument if E is not square.
Expr sym(const Expr& e);
/// Trace of a square expression, as a 1x1 expression.
Expr trace(const Expr& e);
/// Transpose (same as e.T()).
inline Expr transpose(const Expr& e) {
  return e.T();
}

}  // namespace filtersynth::synthesis
