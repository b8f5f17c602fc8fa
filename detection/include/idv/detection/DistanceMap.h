// Signed Euclidean distance of a binary mask's voxels to the mask's border, in mm on the
// mask's own grid and spacing (ITK's Maurer filter): negative inside, positive outside, 0 on
// the object's border voxels (those with a background voxel among their 26 neighbours). Used by the
// lung mask's rolling-ball closing and by a candidate's inscribed radius.
#pragma once

#include <cstdint>

#include "idv/core/Volume.h"

namespace idv::detection {

/// mask: 0 background, non-zero object. The mask is not modified.
FloatVolume signedDistanceMm(const Volume<std::uint8_t>& mask);

}  // namespace idv::detection
