// The NLopt search against a dense grid on the same box (issue #3: within 1 % of the grid's best
// value, with fewer solves). Label slow: about a hundred small solves.

#include "filtersynth/synthesis/ipopt_logdet_solver.hpp"
#include "filtersynth/synthesis/search.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace filtersynth::synthesis;

namespace {

Plant small_plant() {
  Plant p;
  p.A = Matrix{{-0.5, 1.0}, {-1.0, -0.2}};
  p.G = Matrix{{0.1}, {0.0}};
  p.B = Matrix{{0.0}, {1.0}};
  p.C = Matrix{{1.0, 0.0}, {0.0, 1.0}};
  p.H = Matrix{{0.0}, {0.1}};
  p.D = Matrix{{1.0}, {0.0}};
  p.W = Matrix{{-0.1}};
  p.E = Matrix{{0.1}};
  p.B1 = Matrix{{0.2}, {0.1}};
  p.D1 = Matrix{{0.05}, {0.05}};
  p.Bf = Matrix{{1.0}, {0.0}};
  p.Df = Matrix{{0.0}, {1.0}};
  p.U1 = Matrix{{0.5, 0.0}};
  p.U2 = Matrix{{0.0, 0.5}};
  p.Cd = Matrix{{1.0, 1.0, 0.0, 0.0}};
  p.C2 = Matrix{{0.1, 0.1, 0.1, 0.1}};
  p.X0 = Vector::Constant(4, 0.1);
  return p;
}

}  // namespace

TEST(Search, ReachesTheDenseGridBestWithFewerSolves) {
  const AugmentedSystem sys = augment(small_plant());
  DesignOptions base;
  base.objective = Objective::kWeighted;
  base.alpha = 1.0, base.lambda1 = base.lambda2 = 1.0;
  // A short per-solve limit keeps the test fast; points that hit it count as unusable for the
  // grid and the search alike.
  IpoptLogDetSolver::Options opts;
  opts.time_limit = 2.0;
  IpoptLogDetSolver solver(opts);
  SearchOptions so;
  so.alpha_min = 0.01, so.alpha_max = 10.0, so.lambda_min = 0.01, so.lambda_max = 10.0;
  so.max_evaluations = 40;
  // Reference: an 8 x 8 grid, log-spaced, on the same box.
  const int n = 8;
  double grid_best = INFINITY;
  int grid_solves = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      DesignOptions o = base;
      o.alpha = std::pow(10.0, -2.0 + 3.0 * i / (n - 1));
      o.lambda1 = o.lambda2 = std::pow(10.0, -2.0 + 3.0 * k / (n - 1));
      const Design d = synthesize(sys, o, solver);
      ++grid_solves;
      if (d.is_usable()) grid_best = std::min(grid_best, d.objective);
    }
  ASSERT_TRUE(std::isfinite(grid_best));
  const SearchResult r = search_design(sys, base, so, solver);
  ASSERT_TRUE(r.found) << r.stop_reason;
  EXPECT_LE(r.best.objective, grid_best * 1.01) << "search " << r.best.objective << " vs grid " << grid_best;
  EXPECT_LT(int(r.log.size()), grid_solves);
  EXPECT_FALSE(r.stop_reason.empty());
}

TEST(Search, BadOptionsAreRejected) {
  SearchOptions so;
  so.algorithm = "newton";
  EXPECT_THROW(so.validate(), std::invalid_argument);
  so = SearchOptions{};
  so.alpha_min = 0;
  EXPECT_THROW(so.validate(), std::invalid_argument);
}
