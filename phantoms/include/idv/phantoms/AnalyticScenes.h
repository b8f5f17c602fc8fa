// Small analytic volumes the thesis uses to show importance compositing, with labels:
// - nested spheres around a cube (Fig. 4.14): outer shell (label 1, value 100), inner shell
//   (label 2, value 200), cube (label 3, value 300), centred at the LPS origin;
// - a body around an inner organ (Fig. 4.2): body (label 1, 100), organ (label 2, 250).
// Values are unitless intensities on a grid of `size`^3 voxels spanning 128 mm, with
// partial-volume edges (a 1.5-voxel PSF); the labels are the crisp shapes.
#pragma once

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"

namespace idv::phantoms {

struct AnalyticScene {
  CtVolume values;
  LabelVolume labels;
};

AnalyticScene makeNestedSpheres(int size = 128);
AnalyticScene makeBodyOrgan(int size = 128);

}  // namespace idv::phantoms
