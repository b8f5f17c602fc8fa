// Detection unit tests' synthetic lung: a box of -850 HU aerated lung, every voxel labelled as
// lung 1, with a centre to place structures around (LPS mm).
#pragma once

#include <algorithm>
#include <cstdint>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"

namespace idv::detection::test {

struct SyntheticLung {
  CtVolume ct;
  LabelVolume lungs;
  Vec3 centre;
};

/// `size` voxels at `spacing_mm`, origin 0; the centre at continuous index `centre_index`.
inline SyntheticLung syntheticLung(const Size3& size, const Vec3& spacing_mm,
                                   const Vec3& centre_index) {
  const Geometry g(size, spacing_mm, {0.0, 0.0, 0.0});
  SyntheticLung s{CtVolume(g, -850), LabelVolume(g), g.indexToLps(centre_index)};
  std::fill_n(s.lungs.voxels().data(), s.lungs.voxels().voxelCount(), std::uint16_t{1});
  return s;
}

}  // namespace idv::detection::test
