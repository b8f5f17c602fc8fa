// The colour-coded kinetic map of a DCE study: every voxel whose initial enhancement reaches a
// threshold (50%, the lower bound of "medium" uptake: below it the curve's shape is noise) is
// classified with its own curve as persistent (1, blue), plateau (2, yellow) or washout (3, red),
// the colours breast MRI CAD uses; other voxels are 0. Voxels whose pre-contrast signal is below
// a fifth of the study's 99th percentile (air, lung: their noise alone makes any curve shape)
// are never classified.
#pragma once

#include "idv/breast/DceSeries.h"
#include "idv/breast/Kinetics.h"
#include "idv/core/LabelVolume.h"

namespace idv::breast {

struct KineticMapOptions {
  double min_initial_enhancement = 0.5;
  double min_baseline_fraction = 0.2;  ///< of phase 0's 99th percentile
  KineticRules rules;
};

/// Label = 1 + CurveType. Needs at least 3 phases (throws InputError otherwise).
LabelVolume kineticMap(const DceSeries& dce, const KineticMapOptions& options = {});

}  // namespace idv::breast
