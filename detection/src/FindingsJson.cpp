#include "idv/detection/FindingsJson.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"

namespace idv::detection {

nlohmann::json findingsToJson(const std::string& series_uid, const std::vector<Finding>& findings) {
  nlohmann::json list = nlohmann::json::array();
  for (const Finding& f : findings) {
    list.push_back({{"id", f.id},
                    {"center_lps", {f.center_lps[0], f.center_lps[1], f.center_lps[2]}},
                    {"diameter_mm", f.diameter_mm},
                    {"volume_mm3", f.volume_mm3},
                    {"probability", f.probability},
                    {"type", std::string(toString(f.type))},
                    {"side", std::string(toString(f.side))}});
  }
  return {{"series_uid", series_uid}, {"findings", list}};
}

std::vector<Finding> findingsFromJson(const nlohmann::json& j, const std::string& source) {
  std::vector<Finding> out;
  if (!j.is_object() || !j.contains("findings") || !j["findings"].is_array()) {
    throw InputError(source + ": a findings file needs a \"findings\" array");
  }
  for (const auto& e : j["findings"]) {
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
      const std::string side = e.value("side", "unknown");
      f.side = side == "left"    ? BodySide::Left
               : side == "right" ? BodySide::Right
                                 : BodySide::Unknown;
    } catch (const nlohmann::json::exception& ex) {
      throw InputError(source + ": finding " + std::to_string(out.size() + 1) + ": " + ex.what());
    }
    if (!std::isfinite(f.probability) || f.probability < 0.0 || f.probability > 1.0) {
      throw InputError(source + ": finding " + f.id + ": probability must lie in [0, 1]");
    }
    if (!std::isfinite(f.diameter_mm) || f.diameter_mm < 0.0 || !std::isfinite(f.center_lps[0]) ||
        !std::isfinite(f.center_lps[1]) || !std::isfinite(f.center_lps[2])) {
      throw InputError(source + ": finding " + f.id + ": centre and diameter must be finite");
    }
    f.label = static_cast<std::uint16_t>(out.size() + 1);
    out.push_back(f);
  }
  return out;
}

std::vector<Finding> readFindingsFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(file.string() + ": cannot open the findings file");
  }
  try {
    return findingsFromJson(nlohmann::json::parse(in), file.string());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

void writeFindingsFile(const std::filesystem::path& file, const std::string& series_uid,
                       const std::vector<Finding>& findings) {
  StagedPath staged(file);
  {
    std::ofstream out(staged.temp());
    out << findingsToJson(series_uid, findings).dump(2) << '\n';
    if (!out) {
      throw InputError(file.string() + ": cannot write the findings file");
    }
  }
  staged.commit();
}

}  // namespace idv::detection
