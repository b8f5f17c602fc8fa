#include "idv/core/FindingsJson.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"

namespace idv {

nlohmann::json diameterToJson(const Diameter& d) {
  return {{"length_mm", d.length_mm},
          {"from_lps", {d.from_lps[0], d.from_lps[1], d.from_lps[2]}},
          {"to_lps", {d.to_lps[0], d.to_lps[1], d.to_lps[2]}}};
}

Diameter diameterFromJson(const nlohmann::json& j, const std::string& what) {
  Diameter d;
  d.length_mm = j.at("length_mm").get<double>();
  const auto a = j.at("from_lps").get<std::vector<double>>();
  const auto b = j.at("to_lps").get<std::vector<double>>();
  if (a.size() != 3 || b.size() != 3) {
    throw InputError(what + ": from_lps and to_lps need 3 numbers each");
  }
  d.from_lps = {a[0], a[1], a[2]};
  d.to_lps = {b[0], b[1], b[2]};
  for (const double v : {d.length_mm, a[0], a[1], a[2], b[0], b[1], b[2]}) {
    if (!std::isfinite(v)) {
      throw InputError(what + ": numbers must be finite");
    }
  }
  if (d.length_mm < 0.0) {
    throw InputError(what + ": length_mm must not be negative");
  }
  return d;
}

nlohmann::json findingToJson(const Finding& f) {
  nlohmann::json e = {{"id", f.id},
                      {"center_lps", {f.center_lps[0], f.center_lps[1], f.center_lps[2]}},
                      {"diameter_mm", f.diameter_mm},
                      {"volume_mm3", f.volume_mm3},
                      {"probability", f.probability},
                      {"type", std::string(toString(f.type))},
                      {"side", std::string(toString(f.side))}};
  if (f.long_axis.length_mm > 0.0) {
    e["long_axis"] = diameterToJson(f.long_axis);
    e["short_axis"] = diameterToJson(f.short_axis);
    e["mean_diameter_mm"] = 0.5 * (f.long_axis.length_mm + f.short_axis.length_mm);
    e["attachment"] = std::string(toString(f.attachment));
  }
  if (f.solid_long_axis.length_mm > 0.0) {
    e["solid_long_axis"] = diameterToJson(f.solid_long_axis);
    e["solid_short_axis"] = diameterToJson(f.solid_short_axis);
    e["solid_volume_mm3"] = f.solid_volume_mm3;
  }
  return e;
}

nlohmann::json findingsToJson(const std::string& series_uid, const std::vector<Finding>& findings,
                              const std::vector<std::string>& warnings) {
  nlohmann::json list = nlohmann::json::array();
  for (const Finding& f : findings) {
    list.push_back(findingToJson(f));
  }
  return {{"series_uid", series_uid}, {"findings", list}, {"warnings", warnings}};
}

Finding findingFromJson(const nlohmann::json& e, const std::string& source, std::size_t index) {
  Finding f;
  try {
    f.id = e.at("id").get<std::string>();
    const auto c = e.at("center_lps").get<std::vector<double>>();
    if (c.size() != 3) {
      throw InputError(source + ": finding " + f.id + ": center_lps needs 3 numbers");
    }
    f.center_lps = {c[0], c[1], c[2]};
    f.diameter_mm = e.at("diameter_mm").get<double>();
    f.volume_mm3 = e.value("volume_mm3", 0.0);
    f.probability = e.at("probability").get<double>();
    f.type = findingTypeFromString(e.value("type", "unknown")).value_or(FindingType::Unknown);
    for (const auto& [key, axis] : {std::pair<const char*, Diameter*>{"long_axis", &f.long_axis},
                                    {"short_axis", &f.short_axis},
                                    {"solid_long_axis", &f.solid_long_axis},
                                    {"solid_short_axis", &f.solid_short_axis}}) {
      if (e.contains(key)) {
        *axis = diameterFromJson(e[key], source + ": finding " + f.id + ": " + key);
      }
    }
    f.solid_volume_mm3 = e.value("solid_volume_mm3", 0.0);
    f.attachment = attachmentFromString(e.value("attachment", "unknown"));
    const std::string side = e.value("side", "unknown");
    f.side = side == "left"    ? BodySide::Left
             : side == "right" ? BodySide::Right
                               : BodySide::Unknown;
  } catch (const nlohmann::json::exception& ex) {
    throw InputError(source + ": finding " + std::to_string(index + 1) + ": " + ex.what());
  }
  if (!std::isfinite(f.probability) || f.probability < 0.0 || f.probability > 1.0) {
    throw InputError(source + ": finding " + f.id + ": probability must lie in [0, 1]");
  }
  if (!std::isfinite(f.diameter_mm) || f.diameter_mm < 0.0 || !std::isfinite(f.center_lps[0]) ||
      !std::isfinite(f.center_lps[1]) || !std::isfinite(f.center_lps[2])) {
    throw InputError(source + ": finding " + f.id + ": centre and diameter must be finite");
  }
  return f;
}

std::vector<Finding> findingsFromJson(const nlohmann::json& j, const std::string& source) {
  std::vector<Finding> out;
  if (!j.is_object() || !j.contains("findings") || !j["findings"].is_array()) {
    throw InputError(source + ": a findings file needs a \"findings\" array");
  }
  for (const auto& e : j["findings"]) {
    Finding f = findingFromJson(e, source, out.size());
    f.label = static_cast<std::uint16_t>(out.size() + 1);
    out.push_back(f);
  }
  return out;
}

FindingsFile readFindingsReport(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(file.string() + ": cannot open the findings file");
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    FindingsFile out;
    out.findings = findingsFromJson(j, file.string());
    out.series_uid = j.value("series_uid", "");
    if (j.contains("warnings") && j["warnings"].is_array()) {
      out.warnings = j["warnings"].get<std::vector<std::string>>();
    }
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

std::vector<Finding> readFindingsFile(const std::filesystem::path& file) {
  return readFindingsReport(file).findings;
}

void writeFindingsFile(const std::filesystem::path& file, const std::string& series_uid,
                       const std::vector<Finding>& findings,
                       const std::vector<std::string>& warnings) {
  StagedPath staged(file);
  {
    std::ofstream out(staged.temp());
    out << findingsToJson(series_uid, findings, warnings).dump(2) << '\n';
    if (!out) {
      throw InputError(file.string() + ": cannot write the findings file");
    }
  }
  staged.commit();
}

}  // namespace idv
