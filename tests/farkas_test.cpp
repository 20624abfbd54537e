// Certificates of infeasibility: the log-det back-end's Farkas certificate Y on infeasible
// examples, re-checked here from the SDP data with Eigen (independently of lmi/farkas.cpp), and
// against the closed form of the smallest one.
#include "filtersynth/lmi/farkas.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/sdp_examples.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

namespace filtersynth::synthesis {
namespace {

// tr(Y F_i) for every variable and tr(Y F_0), from dense coefficient matrices.
void recompute(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& Y, Eigen::VectorXd* r,
               double* b) {
  const int m = p.num_variables();
  *r = Eigen::VectorXd::Zero(m);
  *b = 0.0;
  for (size_t j = 0; j < p.blocks.size(); ++j) {
    const Eigen::MatrixXd Yd =
        p.blocks[j].diagonal ? Eigen::MatrixXd(Y[j].col(0).asDiagonal()) : Y[j];
    for (int i = 0; i < m; ++i) (*r)[i] += (Yd * p.blocks[j].coefficient(i)).trace();
    *b += (Yd * p.blocks[j].coefficient(m)).trace();
  }
}

double min_eigenvalue(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& Y) {
  double lo = 1e300;
  for (size_t j = 0; j < Y.size(); ++j)
    lo = std::min(lo, p.blocks[j].diagonal
                          ? Y[j].col(0).minCoeff()
                          : Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Y[j]).eigenvalues()[0]);
  return lo;
}

// x >= 1 and x <= 0: canonical blocks 1 - x <= 0 and x <= 0. The only Farkas certificate with
// tr Y = 1 is y = (1/2, 1/2): r = -y1 + y2 = 0 and tr(Y F0) = y1 = 1/2 (closed form).
TEST(Farkas, ContradictoryBoundsGiveTheClosedFormCertificate) {
  const auto ex = filtersynth::testing::contradictory_bounds();
  const SdpProblem p = ex.program->canonicalize();
  const SdpResult r = IpoptLogDetSolver().solve(p);
  ASSERT_EQ(r.status, SolutionStatus::kInfeasible) << r.message;
  ASSERT_EQ(r.farkas.size(), 2u);
  EXPECT_TRUE(r.farkas_check.passed) << r.farkas_check.summary;
  EXPECT_NEAR(r.farkas[0](0, 0), 0.5, 1e-6);
  EXPECT_NEAR(r.farkas[1](0, 0), 0.5, 1e-6);
  EXPECT_NEAR(r.farkas_check.value, 0.5, 1e-6);
  EXPECT_NE(r.message.find("Farkas certificate"), std::string::npos) << r.message;
}

// A with eigenvalue +1 admits no P > 0 with A'P + PA < 0 (closed form); the certificate must be
// PSD with A*(Y) = 0 to rounding and tr(Y F0) >= 0, recomputed here.
TEST(Farkas, UnstableLyapunovCertificateChecksOutIndependently) {
  const auto ex = filtersynth::testing::unstable_lyapunov();
  const SdpProblem p = ex.program->canonicalize();
  const SdpResult r = IpoptLogDetSolver().solve(p);
  ASSERT_EQ(r.status, SolutionStatus::kInfeasible) << r.message;
  ASSERT_EQ(r.farkas.size(), p.blocks.size());
  EXPECT_TRUE(r.farkas_check.passed) << r.farkas_check.summary;
  Eigen::VectorXd res;
  double b = 0.0;
  recompute(p, r.farkas, &res, &b);
  EXPECT_GE(min_eigenvalue(p, r.farkas), -1e-12);
  // Homogeneous LMIs (F0 = 0): b = 0 and the residual must vanish to rounding.
  EXPECT_GE(b, -1e-14);
  EXPECT_LT(res.norm(), 1e-12);
  EXPECT_NEAR(b, r.farkas_check.value, 1e-12 * std::max(1.0, b));
}

// A feasible problem's dual is no certificate: check_farkas says so.
TEST(Farkas, AFeasibleProblemHasNoCertificate) {
  const auto ex = filtersynth::testing::contradictory_bounds();
  SdpProblem p = ex.program->canonicalize();
  // Y = (1/2, 1/2) certifies x >= 1, x <= 0; on x >= -1, x <= 0 the same Y gives tr(Y F0) < 0.
  p.blocks[0].data.coeffRef(0, 1) = -1.0;
  std::vector<Eigen::MatrixXd> Y = {Eigen::MatrixXd::Constant(1, 1, 0.5),
                                    Eigen::MatrixXd::Constant(1, 1, 0.5)};
  EXPECT_FALSE(check_farkas(p, &Y).passed);
}

}  // namespace
}  // namespace filtersynth::synthesis
