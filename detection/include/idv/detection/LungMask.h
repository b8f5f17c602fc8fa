// Lung segmentation of a chest CT (HU): the region nodule detection searches. Air below a
// threshold, 3D connected components without the outside air (components touching the in-plane
// border), the trachea and main bronchi removed, per-slice filling of holes up to a size limit
// (vessels, nodules; a size limit so the mediastinum never enters), and a closing with a
// rolling ball along the pleura so juxta-pleural nodules stay inside. Runs on a working grid of
// block means (about 1.4 mm in-plane, slices thinner than 2.5 mm averaged in blocks to about
// that, so its cost follows the chest's length in mm) and is upsampled to the CT's grid at the
// end. Measured on LIDC-IDRI-0002 (1.25 mm slices): 1.4 -> 0.7 s against blocks of 1.25 mm, its
// ground-glass nodule measured alike (29.3 x 16.4 mm, 6964 against 6823 mm^3).
#pragma once

#include <string>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/core/Progress.h"
#include "idv/core/Volume.h"
#include "idv/detection/IndexBox.h"

namespace idv::detection {

struct LungMaskOptions {
  double air_threshold_hu = -400.0;     ///< lung parenchyma and air lie below
  double airway_threshold_hu = -950.0;  ///< airway lumen (air) lies below, parenchyma above
  double airway_core_mm = 2.0;          ///< erosion that separates the lumen from noise
  double max_hole_mm2 = 2000.0;         ///< per-slice holes up to this area are filled
  double closing_radius_mm = 10.0;      ///< rolling ball along the pleura
  double min_lung_ml = 20.0;            ///< smaller air components are not lungs
  double working_spacing_mm = 1.4;      ///< in-plane spacing of the working grid
  double working_slice_mm = 2.5;        ///< thinner slices are averaged in blocks to about this
};

struct LungMask {
  LabelVolume labels;  ///< the CT's grid: 1 = right lung, 2 = left lung, 0 = outside
  IndexBox bbox;       ///< voxels of both lungs (empty when no lung was found)
  double right_ml = 0.0;
  double left_ml = 0.0;
  bool trachea_removed = false;
  std::vector<std::string> warnings;
};

/// Never throws for lack of lungs: an empty mask comes with a warning.
LungMask segmentLungs(const CtVolume& ct, const LungMaskOptions& options = {},
                      ProgressDelegate* progress = nullptr);

}  // namespace idv::detection
