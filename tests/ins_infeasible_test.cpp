// The all-five-channel INS LMI (issue 11), in an executable of its own: about 2.5 s in Release
// (13 s before stop 21) and far longer under the sanitizers, so it carries the "slow" label that
// the sanitizer pass skips (scripts/test.sh).
#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/theorem1/design.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

using namespace filtersynth::synthesis;

// The all-five-channel INS LMI (issue 11): paper.yaml with a fault on every sensor-error channel
// (Bf = B, Df = D; its 1x1 Ff then scales all five fault rates), no H2 channel, objective cost.
// The fault integrators duplicate the sensor errors' dynamics, so five integrators at 0 are
// unobservable (closed form: Cbar (e_w - e_wf) = D - D = 0 and Abar (e_w - e_wf) = W e_w) and (29),
// which needs a Hurwitz error system, is infeasible. The back-end's Farkas certificate Y is
// re-checked here from the SDP data with dense Eigen, independently of lmi/farkas.cpp: with
// b = tr(Y F_0) > 0 and r_i = tr(Y F_i), tr(Y F(x)) = b + r'x > 0 wherever ||x|| < b / ||r||, so no
// x in that ball has F(x) < 0 (Y >= 0 holds by construction: check_farkas clips it). Measured: b /
// ||r|| = 3.2e8 (4.1e5 before stop 21; r is above rounding for some variables, so the certificate
// is of that ball, not of every x).
TEST(ProblemFile, PaperYamlWithAllFiveFaultChannelsIsCertifiedInfeasible) {
  ProblemFile pf = read_problem_file(FILTERSYNTH_SOURCE_DIR "/examples/ins_alignment/paper.yaml");
  pf.plant.Bf = pf.plant.B, pf.plant.Df = pf.plant.D;
  pf.options.h2 = H2Channel();
  pf.options.state_labels.clear();   // the file names 9 states; there are 13 now
  pf.options.supply = SupplyRate();  // hinf again, sized for the 10 inputs of dbar
  pf.options.objective = Objective::kCost;
  Eigen::VectorXd units(13);
  units << pf.options.units.state.head(8), Eigen::VectorXd::Constant(5, pf.options.units.state(8));
  pf.options.units.state = units;
  const AugmentedSystem s = augment(pf.plant);
  ASSERT_EQ(s.Abar.rows(), 13);
  const SdpProblem sdp = build_design_program(s, pf.options).theorem->program.canonicalize();
  const SdpResult r = IpoptLogDetSolver().solve(sdp);
  ASSERT_EQ(r.status, SolutionStatus::kInfeasible) << r.message;
  ASSERT_EQ(r.farkas.size(), sdp.blocks.size());
  EXPECT_TRUE(r.farkas_check.passed) << r.farkas_check.summary;
  const int m = sdp.num_variables();
  Eigen::VectorXd pairing = Eigen::VectorXd::Zero(m + 1);  // tr(Y F_i), i = 0..m-1, then F_0
  double f0_terms = 0.0;  // eps times this: the rounding level of b
  for (size_t j = 0; j < sdp.blocks.size(); ++j) {
    const auto& blk = sdp.blocks[j];
    const Matrix Y = blk.diagonal ? Matrix(r.farkas[j].col(0).asDiagonal()) : r.farkas[j];
    for (int i = 0; i <= m; ++i) pairing[i] += Y.cwiseProduct(blk.coefficient(i)).sum();
    f0_terms += Y.norm() * blk.coefficient(m).norm();
  }
  const double b = pairing[m], radius = b / pairing.head(m).norm();
  EXPECT_GT(b, 1e3 * std::numeric_limits<double>::epsilon() * f0_terms) << "b > 0 beyond rounding";
  EXPECT_NEAR(radius, r.farkas_check.proven_radius, 1e-6 * radius);
  EXPECT_GT(radius, 1e5);
  std::printf("b %.3e, ||r|| %.3e, proven radius %.3e\n", b, pairing.head(m).norm(), radius);
}
