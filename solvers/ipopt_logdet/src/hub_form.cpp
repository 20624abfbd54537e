#include "hub_form.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace filtersynth::synthesis::internal {
namespace {
// Whether max_hubs rows can cover `entries` entries at all: a hub covers at most its degree.
bool coverable(std::vector<int> degree, size_t entries, int max_hubs) {
  const size_t top = std::min(degree.size(), size_t(std::max(0, max_hubs)));
  std::partial_sort(degree.begin(), degree.begin() + long(top), degree.end(), std::greater<>());
  size_t most = 0;
  for (size_t k = 0; k < top; ++k) most += size_t(degree[k]);
  return most >= entries;
}
}  // namespace

bool HubForm::build(const SymmetricEntry* first, const SymmetricEntry* last, int max_hubs) {
  hubs.clear();
  spokes.clear();
  const size_t n = size_t(last - first);
  int rows = 0;
  for (const SymmetricEntry* e = first; e != last; ++e) rows = std::max({rows, e->r + 1, e->c + 1});
  // Entries not yet covered at each row (a diagonal entry counts once).
  std::vector<int> degree(size_t(rows), 0);
  for (const SymmetricEntry* e = first; e != last; ++e) {
    ++degree[size_t(e->r)];
    if (e->c != e->r) ++degree[size_t(e->c)];
  }
  if (!coverable(degree, n, max_hubs)) return false;
  std::vector<char> covered(n, 0);
  for (size_t left = n; left > 0;) {
    if (int(hubs.size()) >= max_hubs) {
      hubs.clear();
      spokes.clear();
      return false;
    }
    Hub hub;
    hub.row = int(std::max_element(degree.begin(), degree.end()) - degree.begin());
    hub.begin = int(spokes.size());
    for (size_t i = 0; i < n; ++i) {
      const SymmetricEntry& e = first[i];
      const int h = hub.row;
      if (covered[i] || (e.r != h && e.c != h)) continue;
      if (e.r == e.c) {
        spokes.emplace_back(h, 0.5 * e.v);
      } else {
        spokes.emplace_back(e.r == h ? e.c : e.r, e.v);
        --degree[size_t(e.r == h ? e.c : e.r)];
      }
      --degree[size_t(h)];
      covered[i] = 1;
      --left;
    }
    hub.end = int(spokes.size());
    hubs.push_back(hub);
  }
  return true;
}

void HubForm::spoke_images(const Eigen::MatrixXd& Gt, Eigen::MatrixXd* U) const {
  U->setZero(Gt.rows(), Eigen::Index(hubs.size()));
  for (size_t k = 0; k < hubs.size(); ++k)
    for (int s = hubs[k].begin; s < hubs[k].end; ++s)
      U->col(Eigen::Index(k)) += spokes[size_t(s)].second * Gt.col(spokes[size_t(s)].first);
}

void HubForm::add_column(const Eigen::MatrixXd& Gt, const Eigen::MatrixXd& U, Eigen::Index c,
                         Eigen::Ref<Eigen::VectorXd> out) const {
  const Eigen::Index n = out.size();
  out.setZero();
  for (size_t k = 0; k < hubs.size(); ++k) {
    const int h = hubs[k].row;
    out += U(c, Eigen::Index(k)) * Gt.col(h).head(n) + Gt(c, h) * U.col(Eigen::Index(k)).head(n);
  }
}

void HubForm::congruence(const Eigen::MatrixXd& Gt, Eigen::MatrixXd* U,
                         Eigen::MatrixXd* out) const {
  const Eigen::Index N = Gt.rows();
  spoke_images(Gt, U);
  out->resize(N, N);
  for (Eigen::Index c = 0; c < N; ++c) add_column(Gt, *U, c, out->col(c));
}

void HubForm::congruence_packed(const Eigen::MatrixXd& Gt, Eigen::MatrixXd* U,
                                Eigen::Ref<Eigen::VectorXd> out) const {
  const Eigen::Index N = Gt.rows();
  spoke_images(Gt, U);
  const double root2 = std::sqrt(2.0);
  for (Eigen::Index c = 0, q = 0; c < N; q += c + 1, ++c) {
    auto seg = out.segment(q, c + 1);
    add_column(Gt, *U, c, seg);
    const double diagonal = seg[c];
    seg *= root2;
    seg[c] = diagonal;
  }
}

}  // namespace filtersynth::synthesis::internal
