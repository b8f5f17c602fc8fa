// The findings report as JSON: {"series_uid": ..., "findings": [{"id", "center_lps": [x, y, z]
// (mm), "diameter_mm", "volume_mm3", "probability", "type", "side", "long_axis", "short_axis",
// "mean_diameter_mm", "attachment", "solid_long_axis", "solid_short_axis", "solid_volume_mm3"}],
// "warnings": [...]},
// most probable first; the warnings say why a report is empty or limited ("no lungs found",
// "slices too thick ..."). Written atomically (temporary file, then rename).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "idv/core/Finding.h"

namespace idv {

/// An axis: {"length_mm", "from_lps": [x, y, z], "to_lps": [x, y, z]} (mm).
nlohmann::json diameterToJson(const Diameter& d);
/// Throws InputError starting with `what` when the axis is malformed.
Diameter diameterFromJson(const nlohmann::json& j, const std::string& what);

/// One finding's object (also the reading file's added nodules).
nlohmann::json findingToJson(const Finding& f);
/// Throws InputError naming `source` and the finding (`index` counts from 0).
Finding findingFromJson(const nlohmann::json& j, const std::string& source, std::size_t index);

nlohmann::json findingsToJson(const std::string& series_uid, const std::vector<Finding>& findings,
                              const std::vector<std::string>& warnings = {});

/// Throws InputError naming the file and the problem.
std::vector<Finding> findingsFromJson(const nlohmann::json& j, const std::string& source);
std::vector<Finding> readFindingsFile(const std::filesystem::path& file);

struct FindingsFile {
  std::string series_uid;
  std::vector<Finding> findings;
  std::vector<std::string> warnings;
};
/// The whole file. Throws InputError naming the file and the problem.
FindingsFile readFindingsReport(const std::filesystem::path& file);

void writeFindingsFile(const std::filesystem::path& file, const std::string& series_uid,
                       const std::vector<Finding>& findings,
                       const std::vector<std::string>& warnings = {});

}  // namespace idv
