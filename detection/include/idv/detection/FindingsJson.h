// The findings report as JSON: {"series_uid": ..., "findings": [{"id", "center_lps": [x, y, z]
// (mm), "diameter_mm", "volume_mm3", "probability", "type", "side", "long_axis", "short_axis",
// "mean_diameter_mm", "attachment", "solid_long_axis", "solid_volume_mm3"}], "warnings": [...]},
// most probable first; the warnings say why a report is empty or limited ("no lungs found",
// "slices too thick ..."). Written atomically (temporary file, then rename).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "idv/core/Finding.h"

namespace idv::detection {

nlohmann::json findingsToJson(const std::string& series_uid, const std::vector<Finding>& findings,
                              const std::vector<std::string>& warnings = {});

/// Throws InputError naming the file and the problem.
std::vector<Finding> findingsFromJson(const nlohmann::json& j, const std::string& source);
std::vector<Finding> readFindingsFile(const std::filesystem::path& file);

void writeFindingsFile(const std::filesystem::path& file, const std::string& series_uid,
                       const std::vector<Finding>& findings,
                       const std::vector<std::string>& warnings = {});

}  // namespace idv::detection
