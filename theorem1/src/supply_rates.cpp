#include "filtersynth/theorem1/supply_rates.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {

SupplyRate make_supply_rate(const std::string& setting, double theta, int nz, int nd,
                            const Matrix& S0_in) {
  SupplyRate s;
  s.setting = setting;
  if (setting == "hinf")
    theta = 1.0;
  else if (setting == "passive")
    theta = 0.0;
  else if (setting != "dissipative")
    throw std::invalid_argument(
        "supply rate: setting must be hinf, passive or dissipative (or a custom Q, S, R), found '" +
        setting + "'");
  if (!(theta >= 0.0 && theta <= 1.0))
    throw std::invalid_argument("supply rate: theta must be in [0, 1], found " +
                                std::to_string(theta));
  Matrix S0 = S0_in;
  if (S0.size() == 0) S0 = Matrix::Identity(nz, nd);
  if (S0.rows() != nz || S0.cols() != nd)
    throw std::invalid_argument("supply rate: S0 must be " + std::to_string(nz) + "x" +
                                std::to_string(nd) + " (dim z_d x dim dbar), found " +
                                std::to_string(S0.rows()) + "x" + std::to_string(S0.cols()));
  s.theta = theta;
  s.Q = -theta * Matrix::Identity(nz, nz);
  s.S = (1.0 - theta) * S0;
  s.R0 = Matrix::Zero(nd, nd);
  s.Rg = 2.0 * Matrix::Identity(nd, nd);
  return s;
}

}  // namespace filtersynth::synthesis
