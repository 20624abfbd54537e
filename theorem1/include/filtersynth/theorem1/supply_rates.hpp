#pragma once
// Supply rates (Q, S, R) of Definition 4 with R = R0 + gamma Rg, and the presets H-infinity,
// passive and the dissipative family between them (docs/theorem1.md, "Supply rates").

#include "filtersynth/lmi/expression.hpp"

#include <string>

namespace filtersynth::synthesis {

/// A (Q, S, R) supply rate with R = R0 + gamma Rg (Definition 4 subtracts gamma I).
struct SupplyRate {
  std::string setting = "hinf";  ///< "hinf", "passive", "dissipative" or "custom".
  double theta = 1.0;            ///< Family parameter (see make_supply_rate).
  Matrix Q, S, R0, Rg;
};

/// Presets for nz performance outputs and nd disturbances (notes, section 3):
///  - "hinf": Q = -I, S = 0, R = 2 gamma I (Remark 2), so ||z_d||^2 < gamma ||dbar||^2;
///  - "dissipative" with theta in [0, 1]: Q = -theta I, S = (1 - theta) S0, R = 2 gamma I, which is
///    "hinf" at theta = 1 and "passive" at theta = 0;
///  - "passive": theta = 0 (the literal Q = 0, S = I, R = 0 of Remark 2 makes the (5,5) block
///    +gamma I, never negative, and needs nz = nd; this is passivity with level gamma).
/// S0 defaults to the nz x nd matrix with ones on its diagonal.
/// @throws std::invalid_argument on an unknown setting, theta outside [0, 1] or a wrongly sized S0.
SupplyRate make_supply_rate(const std::string& setting, double theta, int nz, int nd,
                            const Matrix& S0 = Matrix());

}  // namespace filtersynth::synthesis
