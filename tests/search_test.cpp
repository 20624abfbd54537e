// The NLopt search against a dense grid on the same box (issue #3: within 1 % of the grid's best
// value, with fewer solves). Label slow: about a hundred small solves.

#include "filtersynth/search/search.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/small_plant.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

using namespace filtersynth::synthesis;

using filtersynth::testing::small_plant;

TEST(Search, ReachesTheDenseGridBestWithFewerSolves) {
  const AugmentedSystem sys = augment(small_plant());
  DesignOptions base;
  base.objective = Objective::kWeighted;
  base.alpha = 1.0, base.lambda1 = base.lambda2 = 0.1;
  IpoptLogDetSolver::Options opts;
  opts.time_limit = 20.0;
  IpoptLogDetSolver solver(opts);
  // One dimension (alpha, lambda fixed) keeps the test to a few dozen small solves.
  SearchOptions so;
  so.alpha_min = 0.01, so.alpha_max = 10.0;
  so.search_lambdas = false;
  so.max_evaluations = 15;
  // Reference: a 16-point log-spaced grid on the same interval.
  const int n = 16;
  double grid_best = INFINITY;
  for (int i = 0; i < n; ++i) {
    DesignOptions o = base;
    o.alpha = std::pow(10.0, -2.0 + 3.0 * i / (n - 1));
    const Design d = synthesize(sys, o, solver);
    if (d.is_usable()) grid_best = std::min(grid_best, d.objective);
  }
  ASSERT_TRUE(std::isfinite(grid_best) && grid_best > 0);
  const SearchResult r = search_design(sys, base, so, solver);
  ASSERT_TRUE(r.found) << r.stop_reason;
  EXPECT_LE(r.best.objective, grid_best * 1.01)
      << "search " << r.best.objective << " vs grid " << grid_best;
  EXPECT_LT(int(r.log.size()), n);
  // 15 evaluations of a smooth one-dimensional objective: NLopt stops on its evaluation budget
  // or on its x/f tolerances, and the reason says which (search.cpp, result_name).
  EXPECT_THAT(r.stop_reason,
              ::testing::AnyOf(::testing::HasSubstr("maxeval"), ::testing::HasSubstr("tol")))
      << r.stop_reason;
  EXPECT_LE(int(r.log.size()), so.max_evaluations);
}

TEST(Search, BadOptionsAreRejected) {
  SearchOptions so;
  so.algorithm = "newton";
  EXPECT_THROW(so.validate(), std::invalid_argument);
  so = SearchOptions{};
  so.alpha_min = 0;
  EXPECT_THROW(so.validate(), std::invalid_argument);
}
