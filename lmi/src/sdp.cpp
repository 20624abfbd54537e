#include "filtersynth/lmi/sdp.hpp"

#include <cmath>
#include <stdexcept>

namespace filtersynth::synthesis {

std::pair<int, int> SdpBlock::unpack_index(Eigen::Index p) {
  // Column c is the largest with c(c+1)/2 <= p; the float estimate is corrected exactly.
  int c = int((std::sqrt(8.0 * double(p) + 1.0) - 1.0) / 2.0);
  while (Eigen::Index(c) * (c + 1) / 2 > p) --c;
  while (Eigen::Index(c + 1) * (c + 2) / 2 <= p) ++c;
  return {int(p - Eigen::Index(c) * (c + 1) / 2), c};
}

Eigen::MatrixXd SdpBlock::coefficient(int i) const {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(size, size);
  for (Eigen::SparseMatrix<double>::InnerIterator it(data, i); it; ++it) {
    const auto [r, c] = unpack_index(it.row());
    M(r, c) = it.value();
    M(c, r) = it.value();
  }
  return M;
}

namespace {

// F0 term(1, .) + sum_i term(x_i, .) entry by entry, in the order of i, straight from the packed
// columns: the same sums as adding dense coefficient matrices, without forming one per variable
// (for a Theorem-1 block of size 74 with 1809 variables, 80 MB of zeros per call).
template <class Term>
Eigen::MatrixXd accumulate(const SdpBlock& b, const Eigen::VectorXd& x, Term term,
                           bool with_constant = true) {
  const int m = int(b.data.cols()) - 1;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(b.size, b.size);
  const auto add_column = [&](int i, double xi) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, i); it; ++it) {
      const auto [r, c] = SdpBlock::unpack_index(it.row());
      const double v = term(xi, it.value());
      F(r, c) += v;
      if (r != c) F(c, r) += v;
    }
  };
  if (with_constant) add_column(m, 1.0);
  for (int i = 0; i < m; ++i)
    if (x[i] != 0.0) add_column(i, x[i]);
  return F;
}

}  // namespace

Eigen::MatrixXd SdpBlock::value(const Eigen::VectorXd& x) const {
  return accumulate(*this, x, [](double xi, double v) { return xi * v; });
}

Eigen::MatrixXd SdpBlock::linear_value(const Eigen::VectorXd& d) const {
  return accumulate(
      *this, d, [](double di, double v) { return di * v; }, false);
}

Eigen::MatrixXd SdpBlock::absolute_value_bound(const Eigen::VectorXd& x) const {
  return accumulate(*this, x, [](double xi, double v) { return std::abs(xi) * std::abs(v); });
}

std::string SdpProblem::variable_name(int i) const {
  return variable_names.empty() ? "x[" + std::to_string(i) + "]" : variable_names[size_t(i)];
}

bool SdpProblem::enters_some_block(int i) const {
  for (const SdpBlock& b : blocks)
    for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, i); it; ++it)
      if (it.value() != 0.0) return true;
  return false;
}

void SdpProblem::validate() const {
  const int m = num_variables();
  if (!c.allFinite()) throw std::invalid_argument("cost vector c: contains NaN or Inf");
  if (!std::isfinite(c0)) throw std::invalid_argument("objective constant c0: NaN or Inf");
  if (blocks.empty())
    throw std::invalid_argument("problem: at least one LMI block expected, none given");
  if (!variable_names.empty() && int(variable_names.size()) != m) {
    throw std::invalid_argument("variable_names: " + std::to_string(m) + " names expected, " +
                                std::to_string(variable_names.size()) + " given");
  }
  for (const auto& b : blocks) {
    const std::string who = "block '" + b.name + "'";
    if (b.size <= 0)
      throw std::invalid_argument(who + ": positive size expected, " + std::to_string(b.size) +
                                  " given");
    const Eigen::Index packed = Eigen::Index(b.size) * (b.size + 1) / 2;
    if (b.data.rows() != packed || b.data.cols() != m + 1) {
      throw std::invalid_argument(
          who + ": data " + std::to_string(packed) + "x" + std::to_string(m + 1) + " expected, " +
          std::to_string(b.data.rows()) + "x" + std::to_string(b.data.cols()) + " given");
    }
    for (int k = 0; k < b.data.outerSize(); ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, k); it; ++it) {
        if (!std::isfinite(it.value())) {
          throw std::invalid_argument(
              who + ": " + (k == m ? std::string("constant F0") : "F_" + std::to_string(k + 1)) +
              " contains NaN or Inf");
        }
        if (b.diagonal) {
          const auto [r, cc] = SdpBlock::unpack_index(it.row());
          if (r != cc) {
            throw std::invalid_argument(who + ": diagonal (LP) block has an off-diagonal entry");
          }
        }
      }
    }
  }
}

SdpProblem margin_problem(const SdpProblem& p) {
  const int m = p.num_variables();
  SdpProblem q;
  q.c = Eigen::VectorXd::Zero(m + 1);
  q.c[m] = 1.0;
  for (const auto& b : p.blocks) {
    SdpBlock nb;
    nb.name = b.name;
    nb.size = b.size;
    nb.diagonal = b.diagonal;
    std::vector<Eigen::Triplet<double>> t;
    for (int col = 0; col <= m; ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(b.data, col); it; ++it)
        t.emplace_back(int(it.row()), col == m ? m + 1 : col, it.value());
    for (int r = 0; r < b.size; ++r) t.emplace_back(int(SdpBlock::packed_index(r, r)), m, -1.0);
    nb.data.resize(b.data.rows(), m + 2);
    nb.data.setFromTriplets(t.begin(), t.end());
    q.blocks.push_back(std::move(nb));
  }
  return q;
}

}  // namespace filtersynth::synthesis
