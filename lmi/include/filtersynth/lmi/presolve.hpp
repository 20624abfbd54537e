#pragma once
// Presolve of the canonical form, before a back-end sees it: what can be decided or removed
// exactly (docs/solver.md, "Presolve").
//
// 1. Recession directions at zero cost (a partial facial reduction with an exactly known face). A
//    variable x_i with zero cost whose coefficient F_ji is, in every block j it enters,
//    negative definite on its support rows S_j and zero elsewhere, is a recession direction:
//    F(x + t e_i) <= 0 stays true for t -> +inf, at constant objective. Its optimal set is then
//    unbounded and the dual has no interior (every dual optimum Y has <F_ji, Y> = c_i = 0, so
//    Y vanishes on S_j). Both are repaired exactly by dropping the rows S_j and x_i:
//    - the reduced problem has the same infimum: by Finsler's lemma,
//      F(x) < 0 for some x_i  <=>  F restricted to the other rows is < 0
//      (Schur complement on S_j, with -F_ji,SS > 0);
//    - a strictly feasible reduced point is lifted to a strictly feasible original point with
//      the same objective, by the x_i of that Schur complement (Presolved::to_original);
//    - a reduced dual (or Farkas ray) padded with zeros on S_j is one of the original problem
//      (Presolved::to_original_dual): <F_ji, Y> = 0 = c_i, and every other trace is unchanged.
//    This is the Theorem-1 level gamma when the objective does not weigh it (an H2 or cost
//    objective), and the trace bound Z of an unbounded H2 channel.
//    The same holds for any direction d with c'd = 0 whose sum_i d_i F_ji is negative definite on
//    its support rows, provided every variable that d moves enters only those rows (so that d
//    leaves no free direction behind). The problem's builder may name such directions
//    (SdpProblem::face_hints: Theorem 1's Lyapunov direction on states nothing excites); each is
//    verified from the data like a variable, and skipped if it fails. Hints are tried first.
// 2. Variables that then enter no block. With cost 0 such a variable is free and fixed at 0;
//    with a non-zero cost the problem is unbounded below along it (if it is feasible at all).
// The report says what was done, for SdpResult::presolve.

#include "filtersynth/lmi/sdp.hpp"
#include "filtersynth/lmi/solver.hpp"

#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// One facial-reduction step along a recession direction d (see the file comment).
struct FaceStep {
  int variable = -1;                   ///< Original index i when d = e_i; -1 for a builder's hint.
  std::string name;                    ///< The variable's or the hint's name (for the report).
  Eigen::VectorXd direction;           ///< d, one entry per original variable.
  std::vector<std::vector<int>> rows;  ///< Per original block: the rows S_j removed (ascending).
};

/// The reduced problem and the maps back to the original one.
struct Presolved {
  SdpProblem problem;     ///< Only the kept variables and rows (same c0).
  std::vector<int> kept;  ///< Original index of each kept variable, ascending.
  int original_size = 0;  ///< Number of variables of the original problem.
  /// Per original block, its kept rows (ascending); a block with none is dropped from `problem`.
  std::vector<std::vector<int>> kept_rows;
  std::vector<int> kept_blocks;  ///< Original index of each block of `problem`.
  std::vector<FaceStep> faces;   ///< Facial-reduction steps, in the order they were taken.
  SdpProblem original;           ///< The original problem, kept only when `faces` is non-empty.
  std::string report;            ///< What was removed, in sentences (empty: nothing).
  /// Non-empty when presolve alone proves the problem unbounded (names the variable).
  std::string unbounded;

  /// x of the original problem from x of the reduced one: removed variables are 0, then each
  /// facial step's x_i is lifted (last step first) to make its rows S_j strictly feasible, given
  /// that the rows kept at that step are (Finsler; x_i = t* + max(|t*|, floor) above the Schur
  /// complement's threshold t*). If the kept rows are not strictly feasible, x_i stays 0.
  Eigen::VectorXd to_original(const Eigen::VectorXd& reduced) const;
  /// The kept entries of an original x (a warm start); empty if x has the wrong size.
  Eigen::VectorXd to_reduced(const Eigen::VectorXd& original) const;
  /// Block matrices of the reduced problem (a dual point or a Farkas ray; N x 1 for diagonal
  /// blocks, or N x N with diagonal_as_column false) padded with zeros to the original blocks;
  /// empty if the sizes do not match.
  std::vector<Eigen::MatrixXd> to_original_dual(const std::vector<Eigen::MatrixXd>& reduced,
                                                bool diagonal_as_column = true) const;
};

/// Presolves a validated problem (SdpProblem::validate); `facial_reduction` false skips step 1.
Presolved presolve(const SdpProblem& p, bool facial_reduction = true);

/// The words that open Presolved::report when step 1 removed something.
inline constexpr const char* kFacialReductionReport = "facial reduction:";

/// A result that decides the problem: solved, solved-inaccurate, infeasible or unbounded, or a
/// strictly feasible point (every margin strictly satisfied) with whatever status.
bool settles_problem(const SdpResult& r);

/// For a reduced-problem result that does not settle the problem: the whole problem's result if
/// that one does (its `presolve` says the reduction was undone), else `reduced` with the whole
/// problem's status appended to its message. Times and iterations add up.
SdpResult prefer_settled(SdpResult reduced, SdpResult whole);

/// A back-end's result on pre.problem, stated for `original`: x lifted (Presolved::to_original),
/// objective and margins recomputed on the original blocks (a success whose lifted point fails
/// them becomes numerical-error, one within rounding solved-inaccurate), a Farkas ray padded and
/// re-checked, and pre.report prepended to `presolve`. For back-ends that do not presolve
/// themselves.
SdpResult lift_result(const Presolved& pre, const SdpProblem& original, SdpResult reduced);

}  // namespace filtersynth::synthesis
