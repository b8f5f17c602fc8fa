#include "idv/phantoms/Truth.h"

#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"

namespace idv::phantoms {

using nlohmann::json;

json PhantomTruth::toJson() const {
  json j;
  j["kind"] = kind;
  j["seed"] = seed;
  j["effects"] = effects.toJson();
  j["effects_order"] = effects.enabled();
  if (!phase_times_s.empty()) {
    j["phase_times_s"] = phase_times_s;
  }
  if (!phase_shifts_mm.empty()) {
    j["phase_shifts_mm"] = phase_shifts_mm;
  }
  if (!nipples_lps.empty()) {
    j["nipples_lps"] = nipples_lps;
  }
  json lesionsJson = json::array();
  for (const LesionTruth& l : lesions) {
    json e;
    e["label"] = l.label;
    e["id"] = l.name;
    e["type"] = std::string(toString(l.type));
    e["shape"] = l.shape;
    if (kind == "thorax") {
      e["context"] = l.context;
    }
    e["side"] = std::string(toString(l.side));
    e["center_lps"] = l.center_lps;
    e["diameter_mm"] = l.diameter_mm;
    e["volume_mm3"] = l.volume_mm3;
    e["analytic_volume_mm3"] = l.analytic_volume_mm3;
    if (kind == "thorax") {
      e["lung_volume_mm3"] = l.lung_volume_mm3;
      e["hu"] = l.value;
      if (l.type == FindingType::PartSolid) {
        e["core_hu"] = l.core_value;
        e["core_diameter_mm"] = l.core_diameter_mm;
      }
    } else {
      e["baseline"] = l.value;
      e["kinetics"] = l.kinetics;
      e["enhancement"] = l.enhancement;
      e["wash_slope_per_300s"] = l.wash_slope;
      e["uptake_tau_s"] = l.uptake_tau_s;
      e["distance_to_skin_mm"] = l.distance_to_skin_mm;
      e["distance_to_chest_wall_mm"] = l.distance_to_chest_wall_mm;
      e["distance_to_nipple_mm"] = l.distance_to_nipple_mm;
    }
    lesionsJson.push_back(e);
  }
  j[kind == "thorax" ? "nodules" : "tumours"] = lesionsJson;
  return j;
}

PhantomTruth PhantomTruth::fromJson(const json& j) {
  PhantomTruth t;
  try {
    t.kind = j.at("kind").get<std::string>();
    t.seed = j.at("seed").get<std::uint64_t>();
    const json& fx = j.at("effects");
    t.effects.noise = fx.contains("noise");
    t.effects.pve = fx.contains("pve");
    t.effects.slice_thickness = fx.contains("slice-thickness");
    t.effects.motion = fx.contains("motion");
    t.effects.bias_field = fx.contains("bias");
    if (j.contains("phase_times_s")) {
      t.phase_times_s = j["phase_times_s"].get<std::vector<double>>();
    }
    if (j.contains("phase_shifts_mm")) {
      t.phase_shifts_mm = j["phase_shifts_mm"].get<std::vector<Vec3>>();
    }
    if (j.contains("nipples_lps")) {
      t.nipples_lps = j["nipples_lps"].get<std::vector<Vec3>>();
    }
    for (const json& e : j.at(t.kind == "thorax" ? "nodules" : "tumours")) {
      LesionTruth l;
      l.label = e.at("label").get<std::uint16_t>();
      l.name = e.at("id").get<std::string>();
      l.type =
          findingTypeFromString(e.at("type").get<std::string>()).value_or(FindingType::Unknown);
      l.shape = e.at("shape").get<std::string>();
      l.context = e.value("context", std::string("isolated"));
      const std::string side = e.at("side").get<std::string>();
      l.side = side == "left"    ? BodySide::Left
               : side == "right" ? BodySide::Right
                                 : BodySide::Unknown;
      l.center_lps = e.at("center_lps").get<Vec3>();
      l.diameter_mm = e.at("diameter_mm").get<double>();
      l.volume_mm3 = e.at("volume_mm3").get<double>();
      l.analytic_volume_mm3 = e.at("analytic_volume_mm3").get<double>();
      l.lung_volume_mm3 = e.value("lung_volume_mm3", 0.0);
      l.value = e.value("hu", e.value("baseline", 0.0));
      l.core_value = e.value("core_hu", 0.0);
      l.core_diameter_mm = e.value("core_diameter_mm", 0.0);
      l.kinetics = e.value("kinetics", std::string());
      l.enhancement = e.value("enhancement", 0.0);
      l.wash_slope = e.value("wash_slope_per_300s", 0.0);
      l.uptake_tau_s = e.value("uptake_tau_s", 0.0);
      l.distance_to_skin_mm = e.value("distance_to_skin_mm", 0.0);
      l.distance_to_chest_wall_mm = e.value("distance_to_chest_wall_mm", 0.0);
      l.distance_to_nipple_mm = e.value("distance_to_nipple_mm", 0.0);
      t.lesions.push_back(l);
    }
  } catch (const json::exception& e) {
    throw InputError(std::string("truth.json: ") + e.what());
  }
  return t;
}

}  // namespace idv::phantoms
