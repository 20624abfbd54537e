#include "filtersynth/theorem1/design_options.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("design options: " + what);
}

}  // namespace

Objective parse_objective(const std::string& s) {
  if (s == "gamma") return Objective::kGamma;
  if (s == "cost") return Objective::kCost;
  if (s == "weighted") return Objective::kWeighted;
  if (s == "h2") return Objective::kH2;
  throw std::invalid_argument("objective must be gamma, cost, weighted or h2, found '" + s + "'");
}

std::string to_string(Objective o) {
  switch (o) {
    case Objective::kGamma:
      return "gamma";
    case Objective::kCost:
      return "cost";
    case Objective::kWeighted:
      return "weighted";
    case Objective::kH2:
      return "h2";
  }
  return "?";
}

void DesignOptions::validate() const {
  require(std::isfinite(alpha) && alpha > 0,
          "alpha must be finite and > 0, found " + std::to_string(alpha));
  require(std::isfinite(lambda1) && lambda1 > 0,
          "lambda1 must be finite and > 0, found " + std::to_string(lambda1));
  require(std::isfinite(lambda2) && lambda2 > 0,
          "lambda2 must be finite and > 0, found " + std::to_string(lambda2));
  require(std::isfinite(decay_rate) && decay_rate >= 0,
          "decay_rate must be finite and >= 0, found " + std::to_string(decay_rate));
  require(std::isfinite(weight_gamma) && weight_gamma >= 0 && std::isfinite(weight_cost) &&
              weight_cost >= 0,
          "weights must be finite and >= 0");
  require(std::isfinite(weight_h2) && weight_h2 >= 0, "weight_h2 must be finite and >= 0");
  require(std::isfinite(region_epsilon) && region_epsilon >= 0,
          "region_epsilon must be finite and >= 0, found " + std::to_string(region_epsilon));
  for (const auto& r : regions) {
    r.validate();
    require(std::isfinite(r.epsilon) && r.epsilon >= 0,
            "a region's epsilon must be finite and >= 0");
  }
  require(settle_fraction > 0 && settle_fraction < 1, "settle_fraction must be in (0, 1)");
  require(settle_horizon > 0 && std::isfinite(settle_horizon),
          "settle_horizon must be finite and > 0");
  require(condition_slack >= 0 && condition_slack < 1,
          "condition_slack must be in [0, 1), found " + std::to_string(condition_slack));
}

}  // namespace filtersynth::synthesis
