// A suspicious region found by detection or given as ground truth: centre in LPS mm,
// diameter in mm, volume in mm^3, probability in [0, 1], and the label it carries in a
// LabelVolume (0 when it has none).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "idv/core/Vec3.h"

namespace idv {

enum class FindingType { Solid, PartSolid, GroundGlass, Tumour, Unknown };
enum class BodySide { Left, Right, Unknown };

std::string_view toString(FindingType t);
std::string_view toString(BodySide s);
/// Parses the strings toString() writes; nullopt for anything else.
std::optional<FindingType> findingTypeFromString(std::string_view s);

struct Finding {
  std::string id;
  Vec3 center_lps{0.0, 0.0, 0.0};  ///< mm
  double diameter_mm = 0.0;
  double volume_mm3 = 0.0;
  double probability = 0.0;  ///< [0, 1]
  FindingType type = FindingType::Unknown;
  BodySide side = BodySide::Unknown;
  std::uint16_t label = 0;
};

/// Patient side of an LPS point: +x is the patient's left.
inline BodySide sideOf(const Vec3& lps) {
  return lps[0] >= 0.0 ? BodySide::Left : BodySide::Right;
}

}  // namespace idv
