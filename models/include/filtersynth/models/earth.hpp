#pragma once
// WGS-84 Earth model quantities used by the stationary-base INS (navigation frame NED).

namespace filtersynth::models {

/// WGS-84 Earth rotation rate, rad/s.
inline constexpr double kEarthRate = 7.292115e-5;
/// WGS-84 semi-major axis, m.
inline constexpr double kSemiMajorAxis = 6378137.0;
/// WGS-84 first eccentricity squared.
inline constexpr double kEccentricitySquared = 6.69437999014e-3;

/// Normal gravity on the ellipsoid surface at geodetic latitude `lat` (rad), m/s^2
/// (Somigliana's closed form with the WGS-84 constants).
double normal_gravity(double lat);

/// Earth rate in the local NED frame at latitude `lat` (rad): north and down components, rad/s.
/// Omega_N = Omega cos(lat), Omega_D = -Omega sin(lat) (the paper's w_ie^n = [Omega_N 0 -Omega_D]'
/// uses Omega_D = Omega sin(lat) with the sign written out).
struct EarthRateNed {
  double north;
  double down;
};
EarthRateNed earth_rate_ned(double lat);

}  // namespace filtersynth::models
