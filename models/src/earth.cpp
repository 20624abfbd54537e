#include "filtersynth/models/earth.hpp"

#include <cmath>

namespace filtersynth::models {

double normal_gravity(double lat) {
  // Somigliana: g = g_e (1 + k sin^2) / sqrt(1 - e^2 sin^2), k = (b g_p)/(a g_e) - 1.
  constexpr double ge = 9.7803253359;  // equatorial normal gravity, m/s^2
  constexpr double k = 0.00193185265241;
  const double s2 = std::sin(lat) * std::sin(lat);
  return ge * (1.0 + k * s2) / std::sqrt(1.0 - kEccentricitySquared * s2);
}

EarthRateNed earth_rate_ned(double lat) {
  return {kEarthRate * std::cos(lat), -kEarthRate * std::sin(lat)};
}

}  // namespace filtersynth::models
