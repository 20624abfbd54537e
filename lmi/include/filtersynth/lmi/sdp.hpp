#pragma once
// The canonical form every back-end solves:
//
//   minimise  c'x + c0   subject to   F_j(x) = F_j0 + sum_i x_i F_ji  <= 0,  j = 1..J,
//
// with symmetric F_ji. The barrier back-end keeps every F_j(x) strictly negative definite, so
// non-strict constraints are solved as strict ones (a problem without an interior point is
// reported infeasible). Strict LMIs with a margin delta arrive here already shifted by +delta I.
//
// SDPA's convention (minimise c'x s.t. sum_i x_i G_i - G_0 >= 0) maps onto this one with
// F_j0 = G_0 and F_ji = -G_i; see sdpa.hpp.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <string>
#include <utility>
#include <vector>

namespace filtersynth::synthesis {

/// One LMI block F(x) = F0 + sum_i x_i F_i <= 0 of the canonical form.
struct SdpBlock {
  /// Name used in results and errors (an LMI name, or "block 3" for SDPA files).
  std::string name;
  /// Dimension N of the (square) block.
  int size = 0;
  /// True for an LP block (SDPA's negative block size): only diagonal entries may be non-zero.
  bool diagonal = false;
  /// Column i holds the upper triangle of F_i packed by packed_index(); column
  /// num_variables holds F0. Shape: size*(size+1)/2 x (num_variables + 1).
  Eigen::SparseMatrix<double> data;

  /// Packed position of entry (r, c), r <= c, of the upper triangle.
  static Eigen::Index packed_index(int r, int c) { return r + Eigen::Index(c) * (c + 1) / 2; }
  /// Inverse of packed_index: the (row, col) pair, row <= col, stored at packed position p.
  static std::pair<int, int> unpack_index(Eigen::Index p);
  /// Dense symmetric F0 + sum_i x_i F_i.
  Eigen::MatrixXd value(const Eigen::VectorXd& x) const;
  /// Dense symmetric sum_i d_i F_i without F0 (the linear part: a direction's change of value(),
  /// formed without the cancellation of value(d) - value(0)).
  Eigen::MatrixXd linear_value(const Eigen::VectorXd& d) const;
  /// Entrywise |F0| + sum_i |x_i| |F_i|: what the rounding of value(x)'s entries is bounded by.
  Eigen::MatrixXd absolute_value_bound(const Eigen::VectorXd& x) const;
  /// Dense symmetric coefficient matrix of variable i (i == num_variables gives F0).
  Eigen::MatrixXd coefficient(int i) const;
};

/// minimise c'x + c0 subject to F_j(x) <= 0 for every block (see the file comment).
struct SdpProblem {
  /// Cost vector c (its size is the number of scalar variables).
  Eigen::VectorXd c;
  /// Constant c0 added to the objective.
  double c0 = 0.0;
  std::vector<SdpBlock> blocks;
  /// Optional names of the scalar variables ("P1(2,1)"); empty or one per variable.
  std::vector<std::string> variable_names;
  /// A direction d (one entry per variable) that the problem's builder knows to be a recession
  /// direction at constant objective, e.g. Theorem 1's P1, P2 -> + t E X E' on states nothing
  /// excites. Presolve verifies it from the data before using it (lmi/presolve.hpp); a hint
  /// that fails is ignored, so a wrong hint cannot change an answer.
  struct FaceHint {
    std::string name;           ///< For the report ("unexcited states (Theorem 1)").
    Eigen::VectorXd direction;  ///< Size num_variables().
  };
  std::vector<FaceHint> face_hints;

  int num_variables() const { return int(c.size()); }
  /// The name of scalar variable i in messages: variable_names[i], or "x[i]" without names (i
  /// counts from 0, as the index into a result's x). Precondition: 0 <= i < num_variables().
  std::string variable_name(int i) const;
  /// Whether variable i has a nonzero coefficient in some block (a variable that enters none is
  /// fixed by its cost alone: 0 if the cost is 0, unbounded otherwise).
  bool enters_some_block(int i) const;
  /// Checks sizes, finiteness and the diagonal-block rule.
  /// @throws std::invalid_argument naming the block, what was expected and what was found.
  void validate() const;
};

/// The phase-I (largest-margin) problem of p: minimise s subject to F_j(x) - s I <= 0, with s
/// appended after x (cost 1, every other cost 0; blocks keep their names). Its optimum -s* is
/// the largest margin any x achieves: < 0 means strictly feasible.
SdpProblem margin_problem(const SdpProblem& p);

}  // namespace filtersynth::synthesis
