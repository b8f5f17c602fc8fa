// What a surgeon measures a breast lesion against, found once per study on the pre-contrast
// phase (scanner units; positions in LPS mm). The body is what a threshold (Otsu's, or half the
// median above it when lower) separates from the air reachable from each axial slice's border;
// the skin is the body's outer surface against that air, at voxel faces. The chest wall, per axial
// slice, is the first voxel along the patient midline (posterior from the sternal skin, past the
// subcutaneous fat) brighter than 1.3 x the breasts' median signal: the pectoral muscle and sternum
// of a fat-suppressed T1 study. The nipple of each breast is its most anterior skin point.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/core/Volume.h"

namespace idv::breast {

struct BreastAnatomy {
  Geometry grid;
  Volume<std::uint8_t> body;  ///< 1 inside the body
  /// The skin's outer surface: midpoints of the faces between body and air voxels (LPS mm).
  std::vector<Vec3> skin;
  double midline_x = 0.0;  ///< LPS x of the body's centre: right breast below, left above
  /// LPS y of the chest wall's anterior surface per axial slice (NaN where none was found).
  std::vector<double> chest_wall_y;
  std::string chest_wall_note;  ///< why the chest wall was not found, when it was not
  std::optional<Vec3> nipple_right;
  std::optional<Vec3> nipple_left;
  bool nipple_right_marked = false;  ///< set by markNipple: a reader's mark, not the skin's tip
  bool nipple_left_marked = false;
};

/// The chest wall needs a grid whose rows run along LPS x and columns along y (within 25
/// degrees); otherwise it is left out with a note. Throws InputError for an empty volume.
BreastAnatomy findBreastAnatomy(const CtVolume& pre_contrast);

/// A reader's mark of the nipple where the most anterior skin point is not it (a flat or
/// inverted nipple, a breast turned in the coil): the skin point nearest to `point` (LPS mm)
/// becomes the nipple of the breast on that side of the midline. Returns the side. Throws
/// InputError, naming the distance, when no skin point of that breast lies within `max_snap_mm`.
BodySide markNipple(BreastAnatomy& anatomy, const Vec3& point, double max_snap_mm = 10.0);

}  // namespace idv::breast
