#include "filtersynth/io/regions_h2_json.hpp"

#include "filtersynth/io/result_json.hpp"

#include <stdexcept>

namespace filtersynth::io {

using nlohmann::json;
using synthesis::Matrix;

namespace {

json complex_json(std::complex<double> z) {
  return json::array({z.real(), z.imag()});
}

}  // namespace

json regions_to_json(const std::vector<synthesis::LmiRegion>& regions) {
  json a = json::array();
  for (const auto& r : regions)
    a.push_back({{"kind", r.kind},
                 {"parameters", r.parameters},
                 {"L", to_json(r.L)},
                 {"M", to_json(r.M)},
                 {"interior", r.interior},
                 {"epsilon", r.epsilon},
                 {"text", r.describe()}});
  return a;
}

std::vector<synthesis::LmiRegion> regions_from_json(const json& j) {
  if (!j.is_array()) throw std::invalid_argument("regions: a list expected");
  std::vector<synthesis::LmiRegion> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string where = "regions[" + std::to_string(i) + "]";
    try {
      synthesis::LmiRegion r = synthesis::custom_region(
          get_matrix(j[i], "L"), get_matrix(j[i], "M"), get_number(j[i], "interior"));
      if (j[i].contains("kind") && j[i]["kind"].is_string())
        r.kind = j[i]["kind"].get<std::string>();
      if (j[i].contains("parameters") && j[i]["parameters"].is_array())
        for (const auto& v : j[i]["parameters"])
          if (v.is_number()) r.parameters.push_back(v.get<double>());
      if (r.kind != "custom" &&
          r.parameters.size() != (r.kind == "disk" || r.kind == "strip" ? 2u : 1u))
        r.kind = "custom";
      if (j[i].contains("epsilon")) r.epsilon = get_number(j[i], "epsilon");
      out.push_back(r);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
  return out;
}

json h2_to_json(const synthesis::H2Channel& h) {
  return {{"output", to_json(h.output)},
          {"noise_input", to_json(h.noise_input)},
          {"noise_intensity", to_json(h.noise_intensity)},
          {"measurement_intensity", to_json(h.measurement_intensity)},
          {"bound", h.bound},
          {"lyapunov", h.common_lyapunov ? "common" : "separate"},
          {"epsilon", h.epsilon}};
}

synthesis::H2Channel h2_from_json(const json& j) {
  try {
    synthesis::H2Channel h;
    h.output = get_matrix(j, "output");
    h.noise_input = get_matrix(j, "noise_input");
    h.noise_intensity = get_matrix(j, "noise_intensity");
    h.measurement_intensity = get_matrix(j, "measurement_intensity");
    h.bound = get_number(j, "bound");
    h.epsilon = get_number(j, "epsilon");
    h.common_lyapunov = j.contains("lyapunov") && j["lyapunov"] == "common";
    return h;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("h2.channel: ") + e.what());
  }
}

json observability_to_json(const synthesis::ObservabilityReport& r) {
  json modes = json::array(), unobs = json::array();
  for (const auto& m : r.modes)
    modes.push_back({{"eigenvalue", complex_json(m.eigenvalue)},
                     {"multiplicity", m.multiplicity},
                     {"pbh_sigma", m.pbh_sigma},
                     {"classification", m.classification},
                     {"states", m.states}});
  for (auto l : r.unobservable_eigenvalues) unobs.push_back(complex_json(l));
  return {{"modes", modes},
          {"unobservable_eigenvalues", unobs},
          {"notes", r.notes},
          {"units", "solver units (units.state, units.output); PBH sigma relative to ||[A; C]||"}};
}

void add_regions_h2_json(json& j, const synthesis::Design& d, const synthesis::DesignOptions& o) {
  j["regions"] = regions_to_json(o.regions);
  j["region_epsilon"] = o.region_epsilon;
  j["observable_part_only"] = o.observable_part_only;
  j["observability"] = observability_to_json(d.observability);
  if (o.h2.enabled()) j["h2"] = {{"channel", h2_to_json(o.h2)}, {"bound_trace_Z", d.h2_bound}};
  if (!j.contains("certificates")) return;
  const auto& rc = d.certificates.regions;
  json outside = json::array();
  for (const auto& v : rc.outside)
    outside.push_back({{"pole", complex_json(v.pole)},
                       {"region", v.region},
                       {"value", v.value},
                       {"unobservable", v.unobservable}});
  j["certificates"]["regions"] = {
      {"regions", rc.regions},
      {"poles", rc.poles},
      {"worst_value", rc.regions ? json(rc.worst_value) : json(nullptr)},
      {"outside", outside},
      {"passed", rc.passed}};
  const auto& h = d.certificates.h2;
  if (h.enabled)
    j["certificates"]["h2"] = {{"squared", h.squared},
                               {"claimed_trace_Z", h.claimed},
                               {"imposed_bound", h.imposed},
                               {"passed", h.passed}};
}

double read_regions_h2_json(const json& j, const synthesis::AugmentedSystem& sys,
                            synthesis::DesignOptions* o) {
  if (j.contains("units")) {
    const json& u = j.at("units");
    const Matrix st =
        get_matrix(json{{"state", json::array({u.value("state", json::array())})}}, "state");
    const Matrix ou =
        get_matrix(json{{"output", json::array({u.value("output", json::array())})}}, "output");
    o->units.state = st.row(0).transpose(), o->units.output = ou.row(0).transpose();
    try {
      o->units.validate(sys);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("units: ") + e.what());
    }
  }
  if (j.contains("regions")) o->regions = regions_from_json(j.at("regions"));
  if (j.contains("region_epsilon")) o->region_epsilon = get_number(j, "region_epsilon");
  if (j.contains("observable_part_only") && j["observable_part_only"].is_boolean())
    o->observable_part_only = j["observable_part_only"].get<bool>();
  if (!j.contains("h2")) return 0.0;
  const json& h = j.at("h2");
  if (!h.is_object() || !h.contains("channel"))
    throw std::invalid_argument("h2: an object with 'channel' expected");
  o->h2 = h2_from_json(h.at("channel"));
  return h.contains("bound_trace_Z") ? get_number(h, "bound_trace_Z") : 0.0;
}

}  // namespace filtersynth::io
