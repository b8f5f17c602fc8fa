// Diameters of a segmented region as radiologists measure them (Fleischner 2017, Lung-RADS
// v2022): in the acquisition plane (axial for an axial CT), the long axis is the longest chord
// of the region on the slice where that chord is longest, and the short axis the longest chord
// perpendicular to it on the same slice. Lengths run edge to edge: the distance of the voxel
// centres plus one voxel's width along the line. Lengths in mm, endpoints in LPS mm, so a
// viewer can draw them and a report can write them.
#pragma once

#include <cstdint>
#include <vector>

#include "idv/core/Geometry.h"

namespace idv {

/// A measured line: endpoints (LPS mm) and length (mm). Empty when length_mm == 0.
struct Diameter {
  Vec3 from_lps{0.0, 0.0, 0.0};
  Vec3 to_lps{0.0, 0.0, 0.0};
  double length_mm = 0.0;
};

struct PlanarAxes {
  Diameter long_axis;
  Diameter short_axis;
  std::int64_t slice = -1;  ///< k of the slice measured; -1 for an empty region
  /// (long + short) / 2, the "average diameter" of Lung-RADS.
  [[nodiscard]] double meanDiameterMm() const {
    return 0.5 * (long_axis.length_mm + short_axis.length_mm);
  }
};

/// A voxel's extent (mm) along the unit LPS direction u: the spacing for a grid axis, the
/// ellipsoidal mean sqrt(sum (u_a s_a)^2) in between (a box's full projection would count a
/// diagonal's corners, which a digitised surface does not reach).
double voxelWidthAlong(const Geometry& g, const Vec3& u);

/// Long and short axis of the region `voxels` (indices on `g`) in the k-slices of `g`. A region
/// of one voxel measures one voxel's width; an empty region gives empty axes and slice -1.
PlanarAxes planarAxes(const Geometry& g, const std::vector<Index3>& voxels);

}  // namespace idv
