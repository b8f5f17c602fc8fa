// A prone breast layout whose distances are known exactly, for the surgical measurements: on a
// 1 x 1 x 2 mm grid, torso for y >= 10 mm (skin 2 mm, fat 4 mm, then muscle from y = 15.5 mm),
// two hemispherical breasts of radius 25 mm centred at (+-30, 10, 0) with a 2 mm skin (spheres
// cut at the chest), and a spherical tumour (label 1) of radius 5 mm at (30, -5, 0): 5 mm from
// the skin and from the left breast's apex at (30, -15, 0), 15.5 mm from the chest wall.
#pragma once

#include <memory>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"

namespace idv::test {

struct ProneBreast {
  std::shared_ptr<CtVolume> image;  ///< fat-suppressed T1 values: skin 350, fat 160, muscle 260
  std::shared_ptr<LabelVolume> mask;
};

ProneBreast proneBreast();

}  // namespace idv::test
