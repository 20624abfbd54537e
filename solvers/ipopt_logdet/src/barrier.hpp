#pragma once
// phi(x) = -sum_j log det(-F_j(x)) with exact gradient and Hessian (internal; see docs/solver.md).
//
//   d phi / dx_i        = sum_j tr(Z_j F_ji),              Z_j = (-F_j(x))^{-1}
//   d2 phi / dx_i dx_k  = sum_j tr(Z_j F_ji Z_j F_jk)
//
// Hessian entries use, per variable and block, the cheaper of two formulas (the choice Fujisawa,
// Kojima and Nakata made for SDPA):
//   dense : W = Z F_i Z from the columns F_i touches (cost N^2 k + N k^2), then <W, F_k>;
//           through F_i's hub form where a few rows cover its pattern (2 |H| N^2, hub_form.hpp);
//   sparse: sum over entry pairs, 2 (Z_bc Z_ad + Z_bd Z_ac) for entries (a,b) of F_i, (c,d) of F_k.
// The choice between the two still uses the touched-rows cost (rewritten for the hub form, it
// moved thm1_n24 from 21 to 22 iterations and no faster; docs/solver.md, "Limits", stop 27).

#include "filtersynth/lmi/sdp.hpp"
#include "hub_form.hpp"

#include <Eigen/Dense>

#include <memory>
#include <vector>

namespace filtersynth::synthesis::internal {

class CholmodBlock;  // CHOLMOD-backed factorisation, defined in barrier.cpp.

/// How the barrier factorises blocks.
struct BarrierOptions {
  int sparse_threshold = 200;    ///< Blocks with at least this many rows...
  double sparse_density = 0.05;  ///< ...and a union pattern at most this dense use CHOLMOD.
  /// Radius R of the ball ||x|| <= R whose barrier -log(R^2 - ||x||^2) is added, so that every
  /// centering problem has a minimiser (docs/solver.md, "Bounded iterates"). 0: no ball.
  double radius = 0.0;
};

class LogDetBarrier {
 public:
  LogDetBarrier(const SdpProblem& p, const BarrierOptions& options);
  ~LogDetBarrier();
  LogDetBarrier(const LogDetBarrier&) = delete;
  LogDetBarrier& operator=(const LogDetBarrier&) = delete;

  int num_variables() const { return m_; }
  /// Sum of the block sizes (+1 for the ball): the barrier parameter theta (gap at a centre is
  /// theta/t).
  int theta() const { return theta_; }
  double radius() const { return radius_; }
  /// Changes the ball radius (> 0 when the barrier was built with a ball).
  void set_radius(double r) {
    radius_ = r;
    last_ok_ = false;
  }
  /// Number of blocks factorised by CHOLMOD.
  int num_sparse_blocks() const;
  /// How many of block j's variables have their Hessian entries formed by the W = Z F_i Z
  /// formula (the others use the entry-pair formula; SDPA's F1/F3 choice, see the file comment).
  int dense_formula_count(int j) const;
  /// How many of block j's variables have a hub form (hub_form.hpp), which gram_column and the
  /// W = Z F_i Z formula then use.
  int hub_form_count(int j) const;
  /// Number of variables that enter block j.
  int block_variable_count(int j) const { return int(blocks_[size_t(j)].vars.size()); }

  /// phi(x); false if some F_j(x) is not negative definite (x outside the domain).
  bool value(const Eigen::VectorXd& x, double* phi);
  /// Gradient and (if hess != nullptr) the full symmetric Hessian at x; false outside the domain.
  bool derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* grad, Eigen::MatrixXd* hess);

  /// Dual point from a Newton step dx at x (after derivatives(x)):
  ///   Y_j = (Z_j + Z_j dF_j Z_j) / t,  dF_j = sum_i dx_i F_ji,  r = c + sum_j A_j^*(Y_j).
  /// Returns false if some Y_j is not positive definite. On success *gap is such that
  /// c'x - *gap is a lower bound on min c'x over {F_j(x) <= 0, ||x|| <= R}:
  ///   gap = sum_j tr(Y_j S_j) + x'r + R ||r||,   tr(Y_j S_j) = (N_j + tr(Z_j dF_j)) / t,
  /// (S_j = -F_j(x)), which avoids the cancellation in c'x - sum_j tr(Y_j F_j0); *residual = ||r||.
  /// *floor estimates the rounding level of the gap: theta eps (sum_j <|Y_j|, |F_j0|> +
  /// inverse_rounding(j, Y_j) + 2 |x|'w) + sqrt(theta) eps R ||w||, w_i = sum_j <|Y_j|, |F_ji|>
  /// (absolute_pairings; docs/solver.md, "Dual bound"). If `dual` is given it receives the
  /// Y_j (diagonal blocks as N x 1 columns, as for apply()).
  bool dual_gap(const Eigen::VectorXd& c, const Eigen::VectorXd& dx, double t, double* gap,
                double* residual, double* floor, std::vector<Eigen::MatrixXd>* dual = nullptr);

  // ---- The linear map A(x) = sum_i x_i F_i and its adjoint, for the primal-dual endgame
  // (internal/primal_dual.hpp). Block values are dense N x N matrices, or N x 1 columns holding
  // the diagonal of a diagonal (LP) block.
  int num_blocks() const { return int(blocks_.size()); }
  int block_size(int j) const { return blocks_[size_t(j)].N; }
  bool block_is_diagonal(int j) const { return blocks_[size_t(j)].diagonal; }
  /// S_j = -F_j(x) = -F_j0 - sum_i x_i F_ji.
  Eigen::MatrixXd slack(int j, const Eigen::VectorXd& x) const;
  /// sum_i d_i F_ji (without F_j0).
  Eigen::MatrixXd apply(int j, const Eigen::VectorXd& d) const;
  /// out_i += tr(F_ji Y) for every variable i of block j.
  void add_adjoint(int j, const Eigen::MatrixXd& Y, Eigen::VectorXd* out) const;
  /// ||F_j0||_F + sum_i |x_i| ||F_ji||_F: the size of the terms that cancel in F_j(x).
  double block_scale(int j, const Eigen::VectorXd& x) const;
  /// <|Y|, |F_j0|>, returned, and <|Y|, |F_ji|> added to (*w)[i] (entrywise absolute values, w of
  /// size m): eps times these bound the rounding of tr(Y S_j) and of A_j^*(Y). Y as for apply()
  /// (diagonal blocks: N x 1).
  double absolute_pairings(int j, const Eigen::MatrixXd& Y, Eigen::VectorXd* w) const;
  /// A dual point's certificate terms summed with error-free transformations (Knuth's TwoSum and
  /// an fma TwoProduct: the Dot2 of Ogita, Rump & Oishi, SIAM J. Sci. Comput. 26, 2005):
  /// r = c - shift + sum_j A_j^*(Y_j) and t = sum_j tr(F_j0 Y_j). Each sum of n terms is then
  /// within eps |value| + 2 gamma_n^2 sum |terms| of the exact one (gamma_n = n eps / (1 - n eps)),
  /// where plain summation is within gamma_n sum |terms|: the bound t - R ||r|| of a dual point
  /// is limited by ||r|| itself, not by R eps ||w|| (w as for absolute_pairings). `shift` (the
  /// ball's dual) may be empty. Y as for apply() (diagonal blocks: N x 1); only Y's upper
  /// triangle is read.
  struct AccurateDual {
    Eigen::VectorXd r;
    double f0_pairing = 0.0;  ///< t = sum_j tr(F_j0 Y_j)
    double r_error = 0.0;     ///< bound on ||r - r_exact||_2, the rounding of ||r|| included
    double f0_error = 0.0;    ///< bound on |t - t_exact|
  };
  AccurateDual accurate_dual(const Eigen::VectorXd& c, const Eigen::VectorXd& shift,
                             const std::vector<Eigen::MatrixXd>& Y) const;
  /// sum_kl |Y_kl| sqrt(S_kk S_ll) at the last evaluated x (dense kinds): N eps times this bounds
  /// the rounding of tr(Y S) = (N + tr(Z dF)) / t that comes from the computed inverse Z.
  double inverse_rounding(int j, const Eigen::MatrixXd& Y) const;
  /// ||F_ji||_F for i = 0..m-1 (0 where variable i is not in block j), then ||F_j0||_F.
  Eigen::VectorXd coefficient_norms(int j) const;
  /// M_ik = sum_j tr(F_ji W_j F_jk W_j) for symmetric W_j (diagonal blocks: their diagonal w, an
  /// N x 1 column), full symmetric m x m. With W_j = S_j^{-1} this is the barrier Hessian; with the
  /// Nesterov-Todd scaling it is the primal-dual Schur complement.
  void scaled_hessian(const std::vector<Eigen::MatrixXd>& W, Eigen::MatrixXd* M) const;
  /// The Frobenius Gram matrix [sum_j tr(F_ji F_jk)] (scaled_hessian with every W_j = I), formed
  /// as a sparse product of the coefficients' packed entries: on thm1_n32 the dense formulas took
  /// 0.3 s (5 % of the solve) for a matrix that is mostly structural zeros.
  Eigen::MatrixXd frobenius_gram() const;
  /// The same M for W_j = G_j G_j', formed as the Gram matrix of the scaled coefficients
  /// vec(G_j' F_ji G_j) (diagonal blocks: G_j is the column g, w = g^2). Rounding then perturbs M
  /// by eps relative to the column norms of that Gram factor, so the computed M stays positive
  /// semidefinite where the entry-wise formulas, summing terms of W's full range, lose it
  /// (docs/solver.md, "Primal-dual main iteration").
  void scaled_gram(const std::vector<Eigen::MatrixXd>& G, Eigen::MatrixXd* M) const;
  /// An order of the Gram factor's rows and columns in which its QR factorisation takes two stages
  /// (Householder::split_row, split_col): the block with the most rows first, when it has at least
  /// m of them, and the variables that no other block touches as the leading columns. The other
  /// blocks' rows are then zero on those columns, and the second stage works on the trailing
  /// columns only. Theorem 1's P1 > 0 block touches P1's entries alone, 528 of thm1_n32's 1809
  /// variables: the two stages cost about 3/4 of one dense QR of the 3303 x 1809 factor
  /// (docs/solver.md, "Limits", stop 25).
  struct GramLayout {
    std::vector<int> block_order;  ///< blocks in row order
    std::vector<int> column;       ///< column of variable i in the factor
    Eigen::Index split_row = 0;    ///< rows of the first stage (0: one stage)
    Eigen::Index split_col = 0;    ///< first column the later rows touch
  };
  /// The layout for this problem's blocks (one stage where two would not apply).
  GramLayout gram_layout() const;
  /// The Gram factor itself, every block's rows stacked in layout.block_order (packed
  /// vec(G_j' F_ji G_j) with off-diagonal entries times sqrt 2; diagonal blocks g^2 f), variable i
  /// in column layout.column[i]: scaled_gram's M = A'A up to that permutation.
  void scaled_gram_factor(const std::vector<Eigen::MatrixXd>& G, const GramLayout& layout,
                          Eigen::MatrixXd* A) const;

  /// lambda_max of sum_i d_i F_ji over blocks, in units of its rounding level
  /// 64 eps sum_i |d_i| ||F_ji||_F: at most 1 means d is a recession direction to working accuracy.
  double ray_max_eigenvalue(const Eigen::VectorXd& d) const;

 private:
  using Entry = SymmetricEntry;
  struct Block {
    int N = 0;
    bool diagonal = false;
    std::unique_ptr<CholmodBlock> sparse;
    Eigen::MatrixXd F0;  // dense symmetric (dense/sparse kinds)
    Eigen::VectorXd f0;  // diagonal kind
    // Variables touching the block, their entries (CSR over local variables).
    std::vector<int> vars;
    std::vector<int> start;
    std::vector<double> norms;  // ||F_l||_F per local variable
    std::vector<Entry> entries;
    // Hessian plan: local variables in decreasing nnz; per position, dense formula or not.
    std::vector<int> order;
    std::vector<char> dense_formula;
    std::vector<std::vector<int>> touched;  // sorted indices a row/column of F_i touches
    // Per local variable, F_l through a few rows that cover its pattern (gram_column); empty where
    // more than half the touched rows would be needed, and the matrix product is cheaper.
    std::vector<HubForm> hub_forms;
    // Dense blocks whose every variable uses the W = Z F Z formula: the inner products with the
    // other F_k become one matrix product Wp' Fp (Fp: packed upper triangles, off-diagonal
    // entries doubled, one column per local variable).
    bool gemm = false;
    Eigen::MatrixXd Fp;
    mutable Eigen::MatrixXd Wp;  // workspace of add_hessian_gemm, kept to avoid re-mapping pages
    mutable Eigen::MatrixXd gram_factor;  // workspace of scaled_gram, for the same reason
    mutable Eigen::MatrixXd gram_matrix;  // its A'A, likewise
    // State at the last evaluated x.
    Eigen::MatrixXd S;  // -F(x) (dense kinds)
    Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> llt;
    Eigen::VectorXd s;  // -f(x) (diagonal kind)
    Eigen::MatrixXd Z;  // (-F(x))^{-1}
  };
  // Rows of block b in the Gram factor: N (diagonal) or N (N + 1) / 2 (packed).
  static Eigen::Index gram_rows(const Block& b);
  // One block's scaling factor G for gram_column, with G' (whose columns are G's rows: the hub
  // form reads them) and the workspaces of its columns.
  struct GramWork {
    GramWork(const Block& b, const Eigen::MatrixXd& G);
    const Eigen::MatrixXd& G;
    Eigen::MatrixXd Gt;    // G' (dense blocks)
    std::vector<int> pos;  // N entries of -1 between calls
    Eigen::MatrixXd U;     // HubForm::congruence_packed's u_h
  };
  // Column l of the Gram factor of block b (scaled_gram).
  void gram_column(const Block& b, int l, GramWork& w, Eigen::Ref<Eigen::VectorXd> col) const;

  bool factor(Block& b, const Eigen::VectorXd& x, double* logdet);
  void inverse(Block& b);
  void add_hessian(const Block& b, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                   Eigen::MatrixXd& H) const;
  void add_hessian_gemm(const Block& b, const Eigen::MatrixXd& Z, Eigen::MatrixXd& H) const;
  double magnitude(const Block& b, const Eigen::VectorXd& x) const;
  // out_i += <Y, F_i> (Absolute: <|Y|, |F_i|>) for block b's variables; add_adjoint and
  // absolute_pairings.
  template <bool Absolute>
  void add_pairings(const Block& b, const Eigen::MatrixXd& Y, Eigen::VectorXd* out) const;

  int m_ = 0;
  int theta_ = 0;
  double radius_ = 0.0;
  std::vector<Block> blocks_;
  Eigen::VectorXd last_x_;
  bool last_ok_ = false;
  bool have_inverse_ = false;
};

}  // namespace filtersynth::synthesis::internal
