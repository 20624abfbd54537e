#include "filtersynth/theorem1/regions.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("region: " + what);
}

void require_finite(const char* name, double v) {
  if (!std::isfinite(v)) fail(std::string(name) + " must be finite, found " + std::to_string(v));
}

LmiRegion make(std::string kind, std::vector<double> params, Matrix L, Matrix M, double interior) {
  LmiRegion r;
  r.kind = std::move(kind), r.parameters = std::move(params), r.L = std::move(L),
  r.M = std::move(M), r.interior = interior;
  r.validate();
  return r;
}

// kron(K, E) for a constant m x m K and an n x n expression E: sum_ij K_ij (e_i (x) I) E (e_j (x)
// I)'.
Expr kron(const Matrix& K, const Expr& E) {
  const Eigen::Index m = K.rows(), n = E.rows();
  Expr out = Expr::zero(int(m * n), int(m * n));
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < K.cols(); ++j) {
      if (K(i, j) == 0.0) continue;
      Matrix Ei = Matrix::Zero(m * n, n), Ej = Matrix::Zero(n, m * n);
      Ei.middleRows(i * n, n).setIdentity();
      Ej.middleCols(j * n, n).setIdentity();
      out += K(i, j) * ((Ei * E) * Ej);
    }
  return out;
}

Matrix kron(const Matrix& K, const Matrix& E) {
  Matrix out(K.rows() * E.rows(), K.cols() * E.cols());
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    for (Eigen::Index j = 0; j < K.cols(); ++j)
      out.block(i * E.rows(), j * E.cols(), E.rows(), E.cols()) = K(i, j) * E;
  return out;
}

}  // namespace

std::string LmiRegion::describe() const {
  std::ostringstream s;
  s.precision(6);
  if (kind == "half_plane")
    s << "half_plane Re z < " << -parameters[0];
  else if (kind == "disk")
    s << "disk |z - (" << parameters[0] << ")| < " << parameters[1];
  else if (kind == "sector")
    s << "sector |Im z| < tan(" << parameters[0] << " rad) (-Re z)";
  else if (kind == "strip")
    s << "strip " << -parameters[1] << " < Re z < " << -parameters[0];
  else
    s << "custom LMI region (" << L.rows() << "x" << L.rows() << ")";
  return s.str();
}

void LmiRegion::validate() const {
  const Eigen::Index m = L.rows();
  if (m < 1 || L.cols() != m || M.rows() != m || M.cols() != m)
    fail(kind + ": L and M must be m x m (m >= 1), found L " + std::to_string(L.rows()) + "x" +
         std::to_string(L.cols()) + ", M " + std::to_string(M.rows()) + "x" +
         std::to_string(M.cols()));
  if (!L.allFinite() || !M.allFinite() || !std::isfinite(interior))
    fail(kind + ": NaN or Inf in L, M or the interior point");
  if ((L - L.transpose()).norm() > 1e-12 * (1.0 + L.norm())) fail(kind + ": L must be symmetric");
  if (!(region_value(*this, interior) < 0))
    fail(kind + ": the interior point " + std::to_string(interior) + " is not inside the region");
}

LmiRegion half_plane_region(double h) {
  require_finite("half_plane h", h);
  return make("half_plane", {h}, Matrix::Constant(1, 1, 2.0 * h), Matrix::Ones(1, 1),
              -h - std::max(std::abs(h), 1e-3));
}

LmiRegion disk_region(double c, double r) {
  require_finite("disk centre", c), require_finite("disk radius", r);
  if (!(r > 0)) fail("disk radius must be > 0, found " + std::to_string(r));
  Matrix L(2, 2), M = Matrix::Zero(2, 2);
  L << -r, -c, -c, -r;
  M(0, 1) = 1.0;
  return make("disk", {c, r}, L, M, c);
}

LmiRegion sector_region(double theta) {
  require_finite("sector angle", theta);
  if (!(theta > 0 && theta < M_PI / 2))
    fail("sector angle must be in (0, pi/2) rad, found " + std::to_string(theta));
  Matrix M(2, 2);
  M << std::sin(theta), std::cos(theta), -std::cos(theta), std::sin(theta);
  return make("sector", {theta}, Matrix::Zero(2, 2), M, -1e-3);
}

LmiRegion strip_region(double h1, double h2) {
  require_finite("strip h1", h1), require_finite("strip h2", h2);
  if (!(h1 < h2))
    fail("strip needs h1 < h2 (-h2 < Re z < -h1), found h1 = " + std::to_string(h1) +
         ", h2 = " + std::to_string(h2));
  Matrix L = Matrix::Zero(2, 2), M = Matrix::Zero(2, 2);
  L(0, 0) = 2.0 * h1, L(1, 1) = -2.0 * h2, M(0, 0) = 1.0, M(1, 1) = -1.0;
  return make("strip", {h1, h2}, L, M, -0.5 * (h1 + h2));
}

LmiRegion custom_region(const Matrix& L, const Matrix& M, double interior) {
  return make("custom", {}, L, M, interior);
}

LmiRegion parse_region(const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  std::vector<double> v;
  if (colon != std::string::npos) {
    std::stringstream ss(spec.substr(colon + 1));
    std::string item;
    while (std::getline(ss, item, ',')) {
      size_t used = 0;
      double x = 0;
      try {
        x = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != item.size()) fail("'" + spec + "': '" + item + "' is not a number");
      v.push_back(x);
    }
  }
  auto need = [&](size_t k, const char* form) {
    if (v.size() != k) fail("'" + spec + "': expected " + form);
  };
  if (kind == "half_plane") return need(1, "half_plane:H"), half_plane_region(v[0]);
  if (kind == "disk") return need(2, "disk:CENTRE,RADIUS"), disk_region(v[0], v[1]);
  if (kind == "sector") return need(1, "sector:THETA_DEG"), sector_region(v[0] * M_PI / 180.0);
  if (kind == "strip") return need(2, "strip:H1,H2"), strip_region(v[0], v[1]);
  fail("'" + spec + "': unknown type '" + kind + "' (half_plane, disk, sector, strip)");
}

double region_value(const LmiRegion& r, std::complex<double> z) {
  const Eigen::MatrixXcd f = r.L.cast<std::complex<double>>() +
                             r.M.cast<std::complex<double>>() * z +
                             r.M.transpose().cast<std::complex<double>>() * std::conj(z);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(0.5 * (f + f.adjoint()),
                                                         Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

Matrix substitute_modes(const Matrix& Abar, const Matrix& Tu, double point) {
  if (Tu.cols() == 0) return Abar;
  const Matrix Auu = Tu.transpose() * Abar * Tu;
  return Abar + Tu * (point * Matrix::Identity(Tu.cols(), Tu.cols()) - Auu) * Tu.transpose();
}

std::vector<Variable> add_region_lmis(Theorem1Program& t, const std::vector<Matrix>& abar,
                                      const Matrix& Cbar, const std::vector<LmiRegion>& regions,
                                      double eps, int first) {
  if (!(eps > 0) || !std::isfinite(eps))
    fail("the dilation epsilon must be finite and > 0, found " + std::to_string(eps));
  if (abar.size() != regions.size()) fail("one Abar per region expected");
  const int n = t.P1.rows();
  std::vector<Variable> xs;
  for (size_t k = 0; k < regions.size(); ++k) {
    const LmiRegion& r = regions[k];
    r.validate();
    if (abar[k].rows() != n || abar[k].cols() != n || Cbar.cols() != n ||
        Cbar.rows() != t.R1.cols())
      fail("Abar must be " + std::to_string(n) + "x" + std::to_string(n) + " and Cbar " +
           std::to_string(t.R1.cols()) + "x" + std::to_string(n));
    const std::string name = "region" + std::to_string(first + int(k) + 1);
    const Variable X = t.program.symmetric(name + ".X", n);
    const Expr P2 = t.P2, R1 = t.R1, Xe = X;
    const Expr PA = P2 * abar[k] - R1 * Cbar;
    const Matrix I = Matrix::Identity(r.L.rows(), r.L.rows());
    BlockMatrix B(2);
    B.set(0, 0, kron(r.L, Xe) + kron(r.M, PA) + kron(Matrix(r.M.transpose()), PA.T()),
          "L(x)X + sym(M(x)P2 A_c)");
    B.set(0, 1, kron(r.M, Xe - P2) + eps * kron(I, PA.T()), "M(x)(X - P2) + eps I(x)(P2 A_c)'");
    B.set(1, 1, -eps * kron(I, sym(P2)), "-eps I(x)sym(P2)");
    t.program.add(name, B < 0);
    t.program.add(name + ":X>0", Xe > 0);
    xs.push_back(X);
  }
  return xs;
}

Matrix evaluate_region_lmi(const LmiRegion& r, const Matrix& abar, const Matrix& Cbar,
                           const Matrix& X, const Matrix& P2, const Matrix& R1, double eps) {
  const Matrix PA = P2 * abar - R1 * Cbar, I = Matrix::Identity(r.L.rows(), r.L.rows());
  const Eigen::Index k = r.L.rows() * X.rows();
  Matrix out(2 * k, 2 * k);
  out.topLeftCorner(k, k) =
      kron(r.L, X) + kron(r.M, PA) + kron(Matrix(r.M.transpose()), Matrix(PA.transpose()));
  out.topRightCorner(k, k) = kron(r.M, Matrix(X - P2)) + eps * kron(I, Matrix(PA.transpose()));
  out.bottomLeftCorner(k, k) = out.topRightCorner(k, k).transpose();
  out.bottomRightCorner(k, k) = -eps * kron(I, Matrix(P2 + P2.transpose()));
  return out;
}

RegionCheck check_regions(const Eigen::VectorXcd& poles, const std::vector<LmiRegion>& regions,
                          const std::vector<std::complex<double>>& fixed) {
  RegionCheck c;
  c.regions = int(regions.size()), c.poles = int(poles.size());
  if (regions.empty()) return c;
  // Each fixed eigenvalue exempts its nearest pole, within 1e-6 (1 + |lambda|): a cluster of
  // (near-)repeated eigenvalues, like the INS's triple -1/3600, is only computed to about
  // sqrt(eps), so exact equality would miss it.
  std::vector<bool> exempt(size_t(poles.size()), false);
  for (auto f : fixed) {
    Eigen::Index best = -1;
    for (Eigen::Index i = 0; i < poles.size(); ++i)
      if (!exempt[size_t(i)] && (best < 0 || std::abs(poles[i] - f) < std::abs(poles[best] - f)))
        best = i;
    if (best >= 0 && std::abs(poles[best] - f) <= 1e-6 * (1.0 + std::abs(f)))
      exempt[size_t(best)] = true;
  }
  for (const auto& r : regions) {
    Matrix LM(r.L.rows(), 2 * r.L.cols());
    LM << r.L, r.M;
    const double nrm = std::max(LM.norm(), 1e-300);
    for (Eigen::Index i = 0; i < poles.size(); ++i) {
      const std::complex<double> p = poles[i];
      const double v = region_value(r, p);
      const bool is_fixed = exempt[size_t(i)];
      if (!is_fixed) c.worst_value = std::max(c.worst_value, v / nrm);
      if (v >= 0) {
        c.outside.push_back({p, r.describe(), v, is_fixed});
        if (!is_fixed) c.passed = false;
      }
    }
  }
  return c;
}

}  // namespace filtersynth::synthesis
