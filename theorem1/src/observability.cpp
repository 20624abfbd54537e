#include "filtersynth/theorem1/observability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

using Complex = std::complex<double>;
using CMatrix = Eigen::MatrixXcd;

// Eigenvalues grouped by distance (Im >= 0 only; a conjugate pair is one mode).
std::vector<std::pair<Complex, int>> group_eigenvalues(const Eigen::VectorXcd& ev, double tol) {
  std::vector<std::pair<Complex, int>> groups;
  for (Complex l : ev) {
    if (l.imag() < -tol) continue;
    if (std::abs(l.imag()) <= tol) l = Complex(l.real(), 0.0);
    bool merged = false;
    for (auto& [c, k] : groups)
      if (std::abs(c - l) <= tol) {
        c = (c * double(k) + l) / double(k + 1), ++k, merged = true;
        break;
      }
    if (!merged) groups.emplace_back(l, 1);
  }
  std::sort(groups.begin(), groups.end(),
            [](const auto& a, const auto& b) { return a.first.real() > b.first.real(); });
  return groups;
}

std::vector<std::string> weighted_labels(const Eigen::VectorXcd& v,
                                         const std::vector<std::string>& labels) {
  std::vector<std::pair<double, int>> w;
  const double total = v.squaredNorm();
  for (Eigen::Index i = 0; i < v.size(); ++i) w.emplace_back(std::norm(v[i]) / total, int(i));
  std::sort(w.begin(), w.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  for (const auto& [wt, i] : w) {
    if (wt < 0.05) break;
    char buf[32];
    std::snprintf(buf, sizeof buf, " %.2f", wt);
    out.push_back(labels[size_t(i)] + buf);
  }
  return out;
}

// Orthonormal real basis of the span of the columns of V (complex), dropping dependent columns.
Matrix real_orthonormal_basis(const std::vector<Eigen::VectorXcd>& vs, Eigen::Index n) {
  if (vs.empty()) return Matrix(n, 0);
  Matrix R(n, Eigen::Index(2 * vs.size()));
  for (size_t k = 0; k < vs.size(); ++k) {
    // Rotate each vector so that its largest entry is real; a real eigenvector then has no
    // imaginary part left.
    Eigen::Index imax = 0;
    vs[k].cwiseAbs().maxCoeff(&imax);
    const Eigen::VectorXcd u = vs[k] * std::polar(1.0, -std::arg(vs[k][imax]));
    R.col(Eigen::Index(2 * k)) = u.real(), R.col(Eigen::Index(2 * k + 1)) = u.imag();
  }
  Eigen::JacobiSVD<Matrix> svd(R, Eigen::ComputeThinU);
  const auto& s = svd.singularValues();
  Eigen::Index r = 0;
  while (r < s.size() && s[r] > 1e-8 * s[0]) ++r;
  return svd.matrixU().leftCols(r);
}

}  // namespace

int ObservabilityReport::count(const std::string& classification) const {
  return int(std::count_if(modes.begin(), modes.end(),
                           [&](const auto& m) { return m.classification == classification; }));
}

ObservabilityReport observability_report(const Matrix& A, const Matrix& C,
                                         const std::vector<std::string>& labels_in,
                                         const ObservabilityThresholds& t) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || C.cols() != n || n == 0)
    throw std::invalid_argument("observability: A must be n x n (n >= 1) and C p x n, found A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", C " +
                                std::to_string(C.rows()) + "x" + std::to_string(C.cols()));
  if (!A.allFinite() || !C.allFinite())
    throw std::invalid_argument("observability: A or C contains NaN or Inf");
  if (!labels_in.empty() && Eigen::Index(labels_in.size()) != n)
    throw std::invalid_argument("observability: " + std::to_string(n) + " state labels expected, " +
                                std::to_string(labels_in.size()) + " given");
  std::vector<std::string> labels = labels_in;
  for (Eigen::Index i = Eigen::Index(labels.size()); i < n; ++i)
    labels.push_back("x" + std::to_string(i + 1));
  Matrix AC(n + C.rows(), n);
  AC << A, C;
  const double scale = std::max(Eigen::JacobiSVD<Matrix>(AC).singularValues()(0), 1e-300);
  const double group_tol = 1e-6 * std::max(A.norm(), 1e-300);
  ObservabilityReport rep;
  std::vector<Eigen::VectorXcd> null_vectors;
  for (const auto& [lambda, mult] :
       group_eigenvalues(Eigen::EigenSolver<Matrix>(A, false).eigenvalues(), group_tol)) {
    CMatrix M(n + C.rows(), n);
    M.topRows(n) = -A.cast<Complex>();
    M.topRows(n).diagonal().array() += lambda;
    M.bottomRows(C.rows()) = C.cast<Complex>();
    Eigen::JacobiSVD<CMatrix> svd(M, Eigen::ComputeFullV);
    const Eigen::VectorXd s = svd.singularValues() / scale;
    ModeObservability mo;
    mo.eigenvalue = lambda, mo.multiplicity = mult;
    mo.pbh_sigma = s[s.size() - 1];
    for (Eigen::Index k = s.size() - 1;
         k >= 0 && s[k] < t.unobservable && mo.unobservable_dimension < mult; --k) {
      ++mo.unobservable_dimension;
      null_vectors.push_back(svd.matrixV().col(k));
      for (int c = 0; c < (lambda.imag() != 0.0 ? 2 : 1); ++c)
        rep.unobservable_eigenvalues.push_back(c == 0 ? lambda : std::conj(lambda));
    }
    mo.classification = mo.unobservable_dimension > 0 ? "unobservable"
                        : mo.pbh_sigma < t.weak       ? "weakly observable"
                                                      : "observable";
    mo.states = weighted_labels(svd.matrixV().col(s.size() - 1), labels);
    rep.modes.push_back(mo);
  }
  rep.unobservable_basis = real_orthonormal_basis(null_vectors, n);
  if (rep.unobservable_basis.cols() > 0) {
    // The substitution of docs/regions_h2.md needs an A-invariant subspace that C annihilates.
    const Matrix& U = rep.unobservable_basis;
    const double inv = (A * U - U * (U.transpose() * A * U)).norm(), cu = (C * U).norm();
    if (inv > 1e-6 * scale || cu > 1e-6 * scale) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "unobservable directions found but not invariant (residuals %.1e, %.1e): none "
                    "substituted",
                    inv, cu);
      rep.notes.push_back(buf);
      rep.unobservable_basis = Matrix(n, 0);
    }
  }
  return rep;
}

Matrix decay_shift(const ObservabilityReport& r, int n, double sigma, bool observable_part_only,
                   std::string* note) {
  Matrix S = sigma * Matrix::Identity(n, n);
  if (!(sigma > 0) || !observable_part_only || r.unobservable_basis.cols() == 0) return S;
  double worst = -std::numeric_limits<double>::infinity();
  for (auto l : r.unobservable_eigenvalues) worst = std::max(worst, l.real());
  if (worst < -sigma) return S;
  const Matrix& U = r.unobservable_basis;
  if (note) {
    char buf[240];
    std::snprintf(
        buf, sizeof buf,
        "decay rate %.3e 1/s applied to the observable part only: %d unobservable mode(s), the "
        "slowest at %.3e 1/s, cannot be moved by any gain",
        sigma, int(U.cols()), worst);
    *note = buf;
  }
  return S - sigma * U * U.transpose();
}

std::vector<std::string> augmented_state_labels(const StateLabels& l, int nx, int nw, int nf) {
  std::vector<std::string> out;
  auto add = [&](const std::vector<std::string>& names, int count, const char* prefix) {
    for (int i = 0; i < count; ++i)
      out.push_back(size_t(i) < names.size() ? names[size_t(i)]
                                             : std::string(prefix) + std::to_string(i + 1));
  };
  add(l.state, nx, "x");
  add(l.disturbance, nw, "w");
  add(l.fault, nf, "wf");
  return out;
}

std::string to_text(const ObservabilityReport& r) {
  std::string out;
  for (const auto& m : r.modes) {
    char buf[160];
    if (m.eigenvalue.imag() != 0.0)
      std::snprintf(buf, sizeof buf, "  %.3e +- %.3ej 1/s", m.eigenvalue.real(),
                    m.eigenvalue.imag());
    else
      std::snprintf(buf, sizeof buf, "  %.3e 1/s", m.eigenvalue.real());
    out += buf;
    if (m.multiplicity > 1) out += " (x" + std::to_string(m.multiplicity) + ")";
    std::snprintf(buf, sizeof buf, ": %s, PBH sigma %.1e;", m.classification.c_str(), m.pbh_sigma);
    out += buf;
    for (const auto& s : m.states) out += " " + s;
    out += "\n";
  }
  for (const auto& n : r.notes) out += "  note: " + n + "\n";
  return out;
}

}  // namespace filtersynth::synthesis
