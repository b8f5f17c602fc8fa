// The measurements a breast surgeon plans with, per lesion (mm, mm^3, LPS): centre, volume,
// extent along LR / AP / CC, largest diameter inside the lesion (its farthest pair of surface
// points), and the shortest distances from the lesion's surface to the skin, the chest wall and
// the nipple of its breast (BreastAnatomy.h). Distances are surface to surface: from the
// lesion's surface voxel centres less half a voxel, to the skin's voxel faces, and to the chest
// wall's first voxel centre less half a voxel.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "idv/breast/BreastAnatomy.h"
#include "idv/core/Finding.h"

namespace idv::breast {

struct LesionMeasures {
  std::size_t voxels = 0;
  double volume_mm3 = 0.0;
  Vec3 center_lps{};
  Vec3 extent_mm{};  ///< along LPS x (LR), y (AP), z (CC)
  double largest_diameter_mm = 0.0;
  Vec3 diameter_from_lps{};  ///< the largest diameter's end points (voxel centres)
  Vec3 diameter_to_lps{};
  BodySide side = BodySide::Unknown;
  std::optional<double> distance_to_skin_mm;
  std::optional<double> distance_to_chest_wall_mm;
  std::optional<double> distance_to_nipple_mm;
  std::vector<std::string> notes;  ///< why a distance is missing
};

/// `voxels`: offsets on anatomy.grid. Throws InputError for an empty lesion.
LesionMeasures measureLesion(const BreastAnatomy& anatomy, const std::vector<std::int64_t>& voxels);

}  // namespace idv::breast
