// Earth model: WGS-84 normal gravity against its published values at the equator and the pole
// (9.7803253359 and 9.8321849378 m/s^2, NIMA TR8350.2 Table 3.4).
#include "filtersynth/models/earth.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace filtersynth::models {
namespace {

TEST(Earth, NormalGravityMatchesWgs84Table) {
  EXPECT_NEAR(normal_gravity(0.0), 9.7803253359, 1e-9);
  EXPECT_NEAR(normal_gravity(M_PI / 2), 9.8321849378, 1e-8);
  EXPECT_GT(normal_gravity(0.7), normal_gravity(0.6));
}

TEST(Earth, EarthRateComponents) {
  const double lat = 39.9 * M_PI / 180.0;
  const EarthRateNed w = earth_rate_ned(lat);
  EXPECT_NEAR(std::hypot(w.north, w.down), kEarthRate, 1e-18);
  EXPECT_NEAR(w.north, kEarthRate * std::cos(lat), 1e-18);
  EXPECT_LT(w.down, 0.0);  // the Earth rate points up (negative down) in the northern hemisphere
}

}  // namespace
}  // namespace filtersynth::models
