// A box of voxel indices [lo, hi) on a volume's grid: the region detection works in.
#pragma once

#include <algorithm>

#include "idv/core/Geometry.h"

namespace idv::detection {

struct IndexBox {
  Index3 lo{};
  Index3 hi{};  ///< exclusive

  [[nodiscard]] bool empty() const { return hi.i <= lo.i || hi.j <= lo.j || hi.k <= lo.k; }
  [[nodiscard]] Size3 size() const {
    return empty() ? Size3{} : Size3{hi.i - lo.i, hi.j - lo.j, hi.k - lo.k};
  }
  [[nodiscard]] bool contains(const Index3& v) const {
    return v.i >= lo.i && v.j >= lo.j && v.k >= lo.k && v.i < hi.i && v.j < hi.j && v.k < hi.k;
  }
  /// Grows by `margin` voxels per axis, clipped to the grid.
  [[nodiscard]] IndexBox grown(const Index3& margin, const Size3& grid) const {
    return {{std::max<std::int64_t>(0, lo.i - margin.i), std::max<std::int64_t>(0, lo.j - margin.j),
             std::max<std::int64_t>(0, lo.k - margin.k)},
            {std::min(grid.x, hi.i + margin.i), std::min(grid.y, hi.j + margin.j),
             std::min(grid.z, hi.k + margin.k)}};
  }
  /// The grid of the box's voxels (same spacing and direction, origin at lo).
  [[nodiscard]] Geometry geometryIn(const Geometry& g) const {
    return {size(), g.spacing(), g.indexToLps(lo), g.direction()};
  }
};

}  // namespace idv::detection
