#pragma once
// LMI programs written the way a control paper writes them: matrix variables, named parameters,
// block matrices given by one triangle, named constraints E < 0 / E <= 0 / E > 0 / E >= 0 and
// a linear objective. Program::canonicalize() turns the program into an SdpProblem.

#include "filtersynth/lmi/expression.hpp"
#include "filtersynth/lmi/sdp.hpp"

#include <optional>
#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// A square block matrix given by its upper (or lower) triangle; the other triangle is filled by
/// symmetry and missing blocks are zero, with sizes inferred from their block row and column.
class BlockMatrix {
 public:
  /// An n x n arrangement of blocks. @throws std::invalid_argument if n < 1.
  explicit BlockMatrix(int n);

  /// Sets block (i, j), 0-based. Giving (i, j) with i > j means its transpose fills (j, i).
  /// @param label optional name used in messages ("Xi_15").
  /// @throws std::invalid_argument on an index out of range or a block given twice.
  BlockMatrix& set(int i, int j, const Expr& e, std::string label = {});

  int num_blocks() const { return n_; }

  /// One given block, stored in the upper triangle.
  struct Entry {
    int i, j;
    Expr expr;
    std::string label;
  };
  const std::vector<Entry>& entries() const { return entries_; }

  /// Sizes of the block rows, inferred from the given blocks.
  /// @throws std::invalid_argument naming the block and both sizes on a conflict, or the
  ///         block row whose size cannot be inferred. `name` prefixes every message.
  std::vector<int> block_sizes(const std::string& name) const;

 private:
  int n_;
  std::vector<Entry> entries_;
};

/// The sense of a matrix inequality.
enum class Sense {
  kNegativeDefinite,      ///< E < 0
  kNegativeSemidefinite,  ///< E <= 0
  kPositiveDefinite,      ///< E > 0
  kPositiveSemidefinite,  ///< E >= 0
};

/// True for < and >.
inline bool is_strict(Sense s) {
  return s == Sense::kNegativeDefinite || s == Sense::kPositiveDefinite;
}

/// A pending inequality "matrix (sense) 0", produced by the comparison operators below.
struct Relation {
  BlockMatrix matrix;
  Sense sense;
};

Relation operator<(const BlockMatrix& m, int zero);
Relation operator<=(const BlockMatrix& m, int zero);
Relation operator>(const BlockMatrix& m, int zero);
Relation operator>=(const BlockMatrix& m, int zero);
/// E (sense) 0; the right-hand side must be the literal 0 (write E - c*I < 0 otherwise).
Relation operator<(const Expr& e, int zero);
Relation operator<=(const Expr& e, int zero);
Relation operator>(const Expr& e, int zero);
Relation operator>=(const Expr& e, int zero);
/// A (sense) B, that is A - B (sense) 0.
Relation operator<(const Expr& a, const Expr& b);
Relation operator>(const Expr& a, const Expr& b);

/// A named linear matrix inequality of a program.
struct Lmi {
  std::string name;
  BlockMatrix matrix;
  Sense sense;
  /// Strict LMIs only: enforce E <= -margin I (E >= margin I). Absolute, in the user's units.
  double margin = 0.0;
  std::vector<int> block_sizes;
  int size = 0;
};

/// Mapping from a program's variables to the scalars of its canonical SdpProblem.
struct VariableLayout {
  std::vector<Variable> variables;
  std::vector<int> offsets;  ///< offsets[k]: first scalar of variables[k].
  int num_scalars = 0;
  /// Value of variable v from the scalar vector x. @throws std::invalid_argument for a foreign
  /// variable.
  Matrix value(const Variable& v, const Vector& x) const;
  /// All variable values, keyed by id, for Expr::evaluate.
  Valuation valuation(const Vector& x) const;
};

/// An LMI program. Variables, parameters and constraints are created through it; names must
/// be unique within their kind.
class Program {
 public:
  Program() = default;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  // Variables remember their program's address (to reject foreign variables), so a program
  // stays where it was built.
  Program(Program&&) = delete;
  Program& operator=(Program&&) = delete;

  /// Symmetric n x n variable. @throws std::invalid_argument on n < 1 or a duplicate name.
  Variable symmetric(const std::string& name, int n);
  /// Full rows x cols variable.
  Variable full(const std::string& name, int rows, int cols);
  /// Diagonal n x n variable.
  Variable diagonal(const std::string& name, int n);
  /// Scalar variable.
  Variable scalar(const std::string& name);
  /// Named parameter with an initial value (finite).
  Parameter parameter(const std::string& name, double value);

  /// Adds the named LMI `rel`. The margin applies to strict relations only (>= 0, finite).
  /// @throws std::invalid_argument on a duplicate name, a size conflict (naming the block),
  ///         an empty matrix, or a bad margin.
  const Lmi& add(const std::string& name, const Relation& rel, double margin = 0.0);

  /// Linear objective to minimise (1x1 expression). @throws std::invalid_argument otherwise.
  void minimize(const Expr& objective);
  /// A recession direction the builder knows (SdpProblem::FaceHint): the listed variables move by
  /// the given matrices, the others stay. canonicalize() passes it on; presolve verifies it.
  /// @throws std::invalid_argument on a foreign variable or a matrix of the wrong size.
  void add_face_hint(const std::string& name,
                     const std::vector<std::pair<Variable, Matrix>>& direction);
  /// Linear objective to maximise (stored as minimisation of its negative).
  void maximize(const Expr& objective);

  const std::vector<Variable>& variables() const { return variables_; }
  const std::vector<Parameter>& parameters() const { return parameters_; }
  const std::vector<Lmi>& lmis() const { return lmis_; }
  const Expr& objective() const { return objective_; }
  bool is_maximization() const { return maximize_; }
  /// The parameter with this name, if any.
  std::optional<Parameter> find_parameter(const std::string& name) const;

  VariableLayout layout() const;

  /// The canonical form at the parameters' current values: each LMI becomes one block,
  /// sense and margin folded in (E < -margin I becomes E + margin I <= 0; E > 0 becomes -E <= 0).
  /// @throws std::invalid_argument if a diagonal block is not symmetric (naming the LMI, the
  ///         block and the asymmetry), if there are no LMIs, or if a value is not finite.
  SdpProblem canonicalize() const;

  /// Dense value of LMI k at x, in the user's sense (E itself, not the canonical form),
  /// computed by evaluating the expressions directly — independent of canonicalize().
  Matrix evaluate_lmi(int k, const Vector& x) const;

 private:
  Variable add_variable(const std::string& name, VariableKind kind, int rows, int cols);
  std::vector<Variable> variables_;
  std::vector<Parameter> parameters_;
  std::vector<Lmi> lmis_;
  Expr objective_ = Expr::zero(1, 1);
  std::vector<std::pair<std::string, std::vector<std::pair<Variable, Matrix>>>> face_hints_;
  bool maximize_ = false;
};

}  // namespace filtersynth::synthesis
