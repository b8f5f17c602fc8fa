// Binary erosion and dilation of a mask by ITK's ball structuring element (radius in voxels
// per axis, 0 on an axis: flat), computed directly: the same voxels as ITK's
// BinaryErodeImageFilter / BinaryDilateImageFilter with a BinaryBallStructuringElement
// (outside the image counts as foreground for erosion, background for dilation), at a
// fraction of their time (measured on a 256x256x261 lung working grid: 1.7 s and 1.0 s with
// ITK). Masks: 0 background, non-zero foreground; results are 0 / 1.
#pragma once

#include <cstdint>

#include "idv/core/Volume.h"

namespace idv::detection {

/// Voxels whose whole ball (radius voxels per axis) lies in the mask.
Volume<std::uint8_t> erodeBall(const Volume<std::uint8_t>& mask, const Index3& radius);

/// Voxels with a mask voxel inside their ball; only the mask's bounding box grown by the radius
/// is visited, so a small object in a large grid is cheap.
Volume<std::uint8_t> dilateBall(const Volume<std::uint8_t>& mask, const Index3& radius);

}  // namespace idv::detection
