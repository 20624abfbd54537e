#pragma once
// LMI regions (Chilali & Gahinet, IEEE TAC 41(3), 1996) on the error dynamics Abar - Lbar Cbar of
// eq. (23), dilated with Theorem 1's slack P2 so that the gain stays Lbar = P2^{-1} R1 and every
// constraint is affine in (X, P2, R1) (docs/regions_h2.md, section 2, LMI (RD)).

#include "filtersynth/theorem1/lmi29.hpp"

#include <complex>
#include <limits>
#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// An LMI region D = {z : f_D(z) = L + M z + M' conj(z) < 0} with L = L' and M real m x m.
struct LmiRegion {
  std::string kind;                ///< "half_plane", "disk", "sector", "strip" or "custom".
  std::vector<double> parameters;  ///< The constructor's arguments (h; c, r; theta; h1, h2).
  Matrix L, M;                     ///< The characteristic function's matrices.
  double interior = -1.0;          ///< A real point strictly inside D (1/s).
  double epsilon = 0.0;  ///< Dilation scalar of (RD); 0: DesignOptions::region_epsilon or alpha.
  /// "disk |z - (-2)| < 1.5" and the like.
  std::string describe() const;
  /// @throws std::invalid_argument on non-square, non-symmetric L, mismatched sizes, NaN/Inf, or
  ///         an interior point that is not inside.
  void validate() const;
};

/// Re z < -h: the decay rate h (1/s). @throws std::invalid_argument if h is not finite.
LmiRegion half_plane_region(double h);
/// |z - c| < r, centre c on the real axis, r > 0 (bounds the bandwidth by |c| + r).
LmiRegion disk_region(double center, double radius);
/// |Im z| < tan(theta) (-Re z), 0 < theta < pi/2 (rad): damping ratio >= cos(theta).
LmiRegion sector_region(double theta);
/// -h2 < Re z < -h1 with h1 < h2 (1/s).
LmiRegion strip_region(double h1, double h2);
/// Any region given by L (symmetric) and M, with a real interior point.
LmiRegion custom_region(const Matrix& L, const Matrix& M, double interior);

/// Parses "half_plane:H", "disk:C,R", "sector:THETA_DEG", "strip:H1,H2" (the command line's
/// --region). @throws std::invalid_argument naming the spec and what is expected.
LmiRegion parse_region(const std::string& spec);

/// Largest eigenvalue of f_D(z) (Hermitian): negative iff z is inside D.
double region_value(const LmiRegion& region, std::complex<double> z);

/// Abar with its unobservable modes moved to `point` (docs/regions_h2.md, section 4):
/// Abar + Tu (point I - Tu' Abar Tu) Tu' for an orthonormal, Abar-invariant Tu with Cbar Tu = 0.
Matrix substitute_modes(const Matrix& Abar, const Matrix& Tu, double point);

/// Adds LMI (RD) and X > 0 for each region to `t` ("region<k>" and "region<k>:X>0", k counted
/// from first + 1):
///   [L (x) X + M (x) PA + M' (x) PA',  M (x) (X - P2) + eps I (x) PA';  *,  -eps I (x) sym(P2)] <
///   0
/// with PA = P2 abar[k] - R1 Cbar (abar[k]: the region's Abar, possibly with substituted modes,
/// in the program's units). Returns the regions' Lyapunov matrices X.
/// @throws std::invalid_argument on sizes or eps <= 0.
std::vector<Variable> add_region_lmis(Theorem1Program& t, const std::vector<Matrix>& abar,
                                      const Matrix& Cbar, const std::vector<LmiRegion>& regions,
                                      double eps, int first = 0);

/// (RD) evaluated densely at (X, P2, R1) for one region (independent of the builder; tests).
Matrix evaluate_region_lmi(const LmiRegion& region, const Matrix& abar, const Matrix& Cbar,
                           const Matrix& X, const Matrix& P2, const Matrix& R1, double eps);

/// One closed-loop pole outside a region.
struct RegionViolation {
  std::complex<double> pole;
  std::string region;
  double value = 0.0;  ///< region_value (> 0 outside).
  bool unobservable =
      false;  ///< The pole is an unobservable eigenvalue of Abar (fixed by the plant).
};

/// Certificate: every closed-loop pole against every region.
struct RegionCheck {
  int regions = 0, poles = 0;
  /// max over poles that are not unobservable modes and over regions of region_value, normalised
  /// by the norm of [L M] (< 0: all inside). -inf without regions.
  double worst_value = -std::numeric_limits<double>::infinity();
  std::vector<RegionViolation> outside;  ///< Every pole outside some region.
  bool passed = true;                    ///< No pole outside, except unobservable modes.
};

/// Checks `poles` against `regions`; each entry of `fixed` (the unobservable eigenvalues) exempts
/// its nearest pole within 1e-6 (1 + |lambda|), which may lie outside and is reported as such.
RegionCheck check_regions(const Eigen::VectorXcd& poles, const std::vector<LmiRegion>& regions,
                          const std::vector<std::complex<double>>& fixed);

}  // namespace filtersynth::synthesis
