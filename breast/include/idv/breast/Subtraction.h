// Subtraction images of a DCE study, as breast MRI is read: each post-contrast phase minus the
// pre-contrast one (scanner units, so fat and unenhanced tissue fall to about 0 and enhancement
// stands out), and the maximum intensity projection of one along a grid axis (the early
// subtraction's axial MIP is the overview a reader starts with).
#pragma once

#include <cstddef>

#include "idv/breast/DceSeries.h"

namespace idv::breast {

/// Phase `phase` (>= 1) minus phase 0, as float. Throws InputError for a phase out of range.
FloatVolume subtraction(const DceSeries& dce, std::size_t phase);

/// The maximum along grid axis `axis` (0, 1 or 2): a volume one voxel thick along it, on the
/// plane through the grid's first slice of that axis.
FloatVolume maximumIntensityProjection(const FloatVolume& v, int axis);

}  // namespace idv::breast
