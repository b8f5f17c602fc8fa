// Private to importance/: what each block of a regular lattice of voxel windows holds -- per
// volume the range of its values and which object-map values occur -- for the brick and cell
// grids (prepare). Computed separably (along rows, then folded over the rows and slices of each
// window) so that a voxel is read about twice in all rather than once per block that borders it.
// Positions are voxel indices.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "VolumeView.h"
#include "idv/core/Volume.h"

namespace idv::importance::detail {

/// Window w along an axis of n voxels covers [step w + offset, step w + offset + length - 1],
/// clipped to [0, n - 1].
struct WindowLattice {
  int step = 8;
  int offset = 0;
  int length = 8;
  std::int64_t wx = 0, wy = 0, wz = 0;  ///< windows along each axis
};

struct BlockStats {
  WindowLattice lattice;
  std::size_t volumes = 0;
  std::vector<float> lo;  ///< [block * volumes + v]: the smallest value (NaN voxels left out)
  std::vector<float> hi;  ///< [block * volumes + v]: the largest; lo > hi when none is finite
  std::vector<std::uint64_t> values;  ///< per block, bit m set when object-map value m occurs

  [[nodiscard]] std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>(i + lattice.wx * (j + lattice.wy * k));
  }
};

/// The most object-map values blockStats can record (values 0 .. 63).
inline constexpr std::size_t kBlockStatsMaxValue = 63;

/// Statistics of every window of `lattice` over `objects` (values <= kBlockStatsMaxValue) and
/// the volumes `views` (all on the object map's grid).
BlockStats blockStats(const std::vector<VolumeView>& views, const Volume<std::uint8_t>& objects,
                      const WindowLattice& lattice);

}  // namespace idv::importance::detail
