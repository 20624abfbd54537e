#pragma once
// The result JSON's parts for issue 12 (docs/regions_h2.md): the LMI regions, the H2 channel, the
// observability report and their certificates, written by design_to_json and read back by
// `filtersynth certify`, which re-checks them from the result alone.

#include "filtersynth/theorem1/design.hpp"

#include <nlohmann/json.hpp>

namespace filtersynth::io {

/// [{kind, parameters, L, M, interior, epsilon, text}, ...].
nlohmann::json regions_to_json(const std::vector<synthesis::LmiRegion>& regions);
/// Inverse of regions_to_json (rebuilt from L, M and the interior point, then validated).
/// @throws std::invalid_argument naming the entry and what is wrong.
std::vector<synthesis::LmiRegion> regions_from_json(const nlohmann::json& j);

/// {output, noise_input, noise_intensity, measurement_intensity, bound, lyapunov, epsilon}.
nlohmann::json h2_to_json(const synthesis::H2Channel& h);
/// Inverse of h2_to_json. @throws std::invalid_argument naming the field.
synthesis::H2Channel h2_from_json(const nlohmann::json& j);

/// {modes: [{eigenvalue: [re, im], multiplicity, pbh_sigma, classification, states}], notes,
/// unobservable_eigenvalues}.
nlohmann::json observability_to_json(const synthesis::ObservabilityReport& r);

/// Adds "regions", "region_epsilon", "observable_part_only", "h2" (channel, bound tr Z),
/// "observability" and certificates.regions / certificates.h2 to a design's JSON.
void add_regions_h2_json(nlohmann::json& j, const synthesis::Design& d,
                         const synthesis::DesignOptions& o);

/// Reads what add_regions_h2_json wrote into `o` (regions, epsilon, observable_part_only, H2
/// channel) and the design's units (the PBH test runs in them), and returns the solve's H2 bound
/// tr Z (0 when absent). Absent keys leave `o` alone. @throws std::invalid_argument naming the key.
double read_regions_h2_json(const nlohmann::json& j, const synthesis::AugmentedSystem& sys,
                            synthesis::DesignOptions* o);

}  // namespace filtersynth::io
