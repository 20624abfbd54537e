#pragma once
// The congruence G' F G of a sparse symmetric coefficient matrix F, through a vertex cover of its
// pattern. A Theorem-1 coefficient is an "arrow": P_ij enters the main block as E_ij A + A' E_ij
// (and alpha E_ij, E_ij B, ...), so its entries fill whole rows i and j but two rows cover them
// all. Writing F = sum_h (e_h w_h' + w_h e_h') over such cover rows ("hubs") h gives
//
//     G' F G = sum_h (g_h u_h' + u_h g_h'),   g_h = G' e_h,   u_h = G' w_h,
//
// 2 |H| N^2 + 2 N nnz(F) flops, where the product of G's touched rows G(t,:)' (F G)(t,:) costs
// 2 k N^2 for the k touched rows (thm1_n32: k 18 on average, |H| at most 2; docs/solver.md,
// "Limits", stop 27).

#include <Eigen/Dense>

#include <utility>
#include <vector>

namespace filtersynth::synthesis::internal {

/// One stored entry of a symmetric matrix: v (e_r e_c' + e_c e_r') for r != c, v e_r e_r' for
/// r == c (r <= c).
struct SymmetricEntry {
  int r, c;
  double v;
};

/// F = sum_h (e_h w_h' + w_h e_h') over the hub rows h (a diagonal entry v at (h, h) is the spoke
/// (h, v / 2)).
struct HubForm {
  struct Hub {
    int row = 0;
    int begin = 0, end = 0;  ///< w_h's entries: spokes[begin, end)
  };
  std::vector<Hub> hubs;
  std::vector<std::pair<int, double>> spokes;  ///< (row index, value)

  /// The form of the matrix with entries [first, last), hubs chosen greedily (the row incident to
  /// most of the entries not yet covered, the lowest row on ties). false, and the form left
  /// empty, when more than max_hubs are needed (decided at once when the max_hubs busiest rows
  /// together touch fewer entries than there are: a dense coefficient costs no greedy rounds).
  bool build(const SymmetricEntry* first, const SymmetricEntry* last, int max_hubs);

  /// *out = G' F G (N x N) from Gt = G'; for a symmetric G (the barrier's Z F Z), Gt = G. U:
  /// workspace (N x |H|).
  void congruence(const Eigen::MatrixXd& Gt, Eigen::MatrixXd* U, Eigen::MatrixXd* out) const;
  /// out = packed upper triangle of G' F G, column by column (r <= c), off-diagonal entries times
  /// sqrt 2, from Gt = G' (N x N: its columns are G's rows). U: workspace (N x |H|).
  void congruence_packed(const Eigen::MatrixXd& Gt, Eigen::MatrixXd* U,
                         Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  // Column k of *U: u_h = G' w_h for the k-th hub.
  void spoke_images(const Eigen::MatrixXd& Gt, Eigen::MatrixXd* U) const;
  // out = the first out.size() entries of column c of G' F G, sum_h (g_h u_h(c) + u_h g_h(c)):
  // all N for congruence, the upper triangle's c + 1 for congruence_packed.
  void add_column(const Eigen::MatrixXd& Gt, const Eigen::MatrixXd& U, Eigen::Index c,
                  Eigen::Ref<Eigen::VectorXd> out) const;
};

}  // namespace filtersynth::synthesis::internal
