// A suspicious region found by detection or given as ground truth: centre in LPS mm,
// diameter in mm, volume in mm^3, probability in [0, 1], and the label it carries in a
// LabelVolume (0 when it has none). Detected nodules also carry the measurements radiologists
// report (Fleischner, Lung-RADS): long and short axis on the axial slice of largest extent, with
// endpoints in LPS mm, the solid component's long axis, and what the nodule is attached to.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "idv/core/RegionAxes.h"
#include "idv/core/Vec3.h"

namespace idv {

enum class FindingType { Solid, PartSolid, GroundGlass, Tumour, Unknown };
enum class BodySide { Left, Right, Unknown };
/// Isolated in lung; touching a vessel that leaves it (juxta-vascular); touching the pleura or
/// fissure, i.e. the lung mask's border (juxta-pleural).
enum class Attachment { Isolated, JuxtaVascular, JuxtaPleural, Unknown };

std::string_view toString(FindingType t);
std::string_view toString(BodySide s);
std::string_view toString(Attachment a);
/// Parses the strings toString() writes; Unknown for anything else.
Attachment attachmentFromString(std::string_view s);
/// Parses the strings toString() writes; nullopt for anything else.
std::optional<FindingType> findingTypeFromString(std::string_view s);

struct Finding {
  std::string id;
  Vec3 center_lps{0.0, 0.0, 0.0};  ///< mm
  /// Equivalent-sphere diameter of the segmentation, (6 V / pi)^(1/3): a size for sorting and
  /// for importance, not the diameter a radiologist reports (that is long_axis / short_axis).
  double diameter_mm = 0.0;
  double volume_mm3 = 0.0;    ///< of the segmentation
  Diameter long_axis;         ///< axial slice of largest extent; empty when not measured
  Diameter short_axis;        ///< longest chord perpendicular to the long axis, same slice
  Diameter solid_long_axis;   ///< part-solid only: the solid component's (> -300 HU) long axis
  Diameter solid_short_axis;  ///< part-solid only: its short axis (same slice)
  double solid_volume_mm3 = 0.0;
  Attachment attachment = Attachment::Unknown;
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
