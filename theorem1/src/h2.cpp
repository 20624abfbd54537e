#include "filtersynth/theorem1/h2.hpp"

#include "filtersynth/analysis/slicot.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("h2: " + what);
}

std::string size_of(const Matrix& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

// Symmetric square root of a positive semidefinite matrix. @throws if not PSD.
Matrix psd_sqrt(const Matrix& W, const char* name) {
  if (W.size() == 0) return W;
  if ((W - W.transpose()).norm() > 1e-12 * (1.0 + W.norm()))
    fail(std::string(name) + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (W + W.transpose()));
  if (es.eigenvalues().minCoeff() < -1e-12 * (1.0 + W.norm()))
    fail(std::string(name) + " must be positive semidefinite, smallest eigenvalue " +
         std::to_string(es.eigenvalues().minCoeff()));
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

}  // namespace

H2Channel resolve_h2(const H2Channel& c, const AugmentedSystem& sys) {
  H2Channel r = c;
  const Eigen::Index N = sys.Abar.rows(), p = sys.Cbar.rows();
  if (!c.enabled()) return r;
  if (r.noise_input.size() == 0) r.noise_input = sys.Ebar;
  if (r.noise_input.rows() != N)
    fail("noise_input must have " + std::to_string(N) + " rows, found " + size_of(r.noise_input));
  const Eigen::Index k = r.noise_input.cols();
  if (r.noise_intensity.size() == 0) r.noise_intensity = Matrix::Identity(k, k);
  if (r.noise_intensity.rows() != k || r.noise_intensity.cols() != k)
    fail("noise_intensity must be " + std::to_string(k) + "x" + std::to_string(k) + ", found " +
         size_of(r.noise_intensity));
  if (r.measurement_intensity.size() == 0) r.measurement_intensity = Matrix::Zero(p, p);
  if (r.measurement_intensity.rows() != p || r.measurement_intensity.cols() != p)
    fail("measurement_intensity must be " + std::to_string(p) + "x" + std::to_string(p) +
         ", found " + size_of(r.measurement_intensity));
  const Eigen::Index n8 = sys.nx + sys.nw;
  if (r.output.cols() == n8 && n8 != N) {
    Matrix Cz = Matrix::Zero(r.output.rows(), N);
    Cz.leftCols(n8) = r.output;
    r.output = Cz;
  }
  if (r.output.cols() != N)
    fail("output must have " + std::to_string(N) + " (or " + std::to_string(n8) +
         ") columns, found " + size_of(r.output));
  for (const Matrix* m : {&r.noise_input, &r.noise_intensity, &r.measurement_intensity, &r.output})
    if (!m->allFinite()) fail("NaN or Inf in the channel's matrices");
  psd_sqrt(r.noise_intensity, "noise_intensity"),
      psd_sqrt(r.measurement_intensity, "measurement_intensity");
  if (!(r.bound >= 0) || !std::isfinite(r.bound))
    fail("bound must be finite and >= 0, found " + std::to_string(r.bound));
  if (!(r.epsilon >= 0) || !std::isfinite(r.epsilon))
    fail("epsilon must be finite and >= 0, found " + std::to_string(r.epsilon));
  return r;
}

H2Channel scale_h2(const H2Channel& r, const Units& units, double kappa) {
  H2Channel s = r;
  if (!r.enabled()) return s;
  const Vector T = units.state, Sy = units.output.cwiseInverse();
  s.noise_input = T.cwiseInverse().asDiagonal() * r.noise_input;
  s.output = r.output * T.asDiagonal() / std::sqrt(kappa);
  s.measurement_intensity = Sy.asDiagonal() * r.measurement_intensity * Sy.asDiagonal();
  s.bound = r.bound / kappa;
  return s;
}

Matrix h2_noise_matrix(const H2Channel& r, const Matrix& Lbar) {
  const Eigen::Index k = r.noise_input.cols(), p = r.measurement_intensity.rows();
  Matrix Bw(r.noise_input.rows(), k + p);
  Bw << r.noise_input * psd_sqrt(r.noise_intensity, "noise_intensity"),
      -Lbar * psd_sqrt(r.measurement_intensity, "measurement_intensity");
  return Bw;
}

H2Variables add_h2_lmis(Theorem1Program& t, const Matrix& Abar, const Matrix& Cbar,
                        const H2Channel& s, double eps) {
  if (!(eps > 0) || !std::isfinite(eps))
    fail("the dilation epsilon must be finite and > 0, found " + std::to_string(eps));
  const int n = t.P1.rows(), p = t.R1.cols();
  if (Abar.rows() != n || Cbar.rows() != p || s.output.cols() != n || s.noise_input.rows() != n ||
      s.measurement_intensity.rows() != p)
    fail("channel sizes do not match the Theorem 1 program (" + std::to_string(n) + " states, " +
         std::to_string(p) + " outputs)");
  const Eigen::Index k = s.noise_input.cols(), nh = s.output.rows();
  Program& pr = t.program;
  const Expr P2 = t.P2, R1 = t.R1;
  std::optional<Variable> Xv;
  if (!s.common_lyapunov) Xv = pr.symmetric("h2.Xh", n);
  const Expr Xh = s.common_lyapunov ? Expr(t.P1) : Expr(*Xv);
  const Expr PA = P2 * Abar - R1 * Cbar;
  BlockMatrix H1(3);
  H1.set(0, 0, sym(PA), "sym(P2 A_c)");
  H1.set(0, 1, Xh - P2 + eps * PA.T(), "Xh - P2 + eps (P2 A_c)'");
  H1.set(0, 2, Expr(Matrix(s.output.transpose())), "Cz'");
  H1.set(1, 1, -eps * sym(P2), "-eps sym(P2)");
  H1.set(2, 2, Expr(Matrix(-Matrix::Identity(nh, nh))), "-I");
  pr.add("h2.lyapunov", H1 < 0);
  if (Xv) pr.add("h2.Xh>0", Xh > 0);
  // P2 Bw = [P2 Bn Wn^1/2, -R1 V^1/2] written with zero-padded constants (one expression).
  Matrix Bn = Matrix::Zero(n, k + p), Vp = Matrix::Zero(p, k + p);
  Bn.leftCols(k) = s.noise_input * psd_sqrt(s.noise_intensity, "noise_intensity");
  Vp.rightCols(p) = psd_sqrt(s.measurement_intensity, "measurement_intensity");
  const Variable Z = pr.symmetric("h2.Z", int(k + p));
  BlockMatrix H2(2);
  H2.set(0, 0, Z, "Z");
  H2.set(1, 0, P2 * Bn - R1 * Vp, "P2 Bw");
  H2.set(1, 1, sym(P2) - Xh, "P2 + P2' - Xh");
  pr.add("h2.covariance", H2 > 0);
  H2Variables v{Xh, Z, trace(Expr(Z)), Xv};
  if (s.bound > 0) pr.add("h2.bound", v.trace_Z < Expr(Matrix::Constant(1, 1, s.bound)));
  return v;
}

double closed_loop_h2_squared(const AugmentedSystem& sys, const Matrix& Lbar, const H2Channel& r) {
  // SLICOT SB03MD (controllability Gramian); h2_norm_squared (lti_analysis.hpp) cross-checks it.
  return slicot::h2_norm_squared(sys.Abar - Lbar * sys.Cbar, h2_noise_matrix(r, Lbar), r.output);
}

}  // namespace filtersynth::synthesis
