// The DCE panel's curve at the cursor, Qt-free: the enhancement curve of a voxel's
// neighbourhood (mean signal per phase, relative enhancement (S - S0) / S0, its BI-RADS type from
// breast/Kinetics.h). Lesions, their curves and measurements come from breast/DceAnalysis.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "idv/core/Volume.h"
#include "idv/plugin/Dataset.h"

namespace idv::plugin {

struct EnhancementCurve {
  std::vector<double> times_s;
  std::vector<double> signal;    ///< mean over the region, per phase (scanner units)
  std::vector<double> relative;  ///< (S - S0) / S0; all 0 when S0 <= 0 (no baseline)
  std::string type;              ///< persistent | plateau | washout | "" (fewer than 3 phases
                                 ///< or no baseline signal)
  std::size_t voxels = 0;
};

/// Mean over the (2r+1)^3 voxels around `voxel` (clipped to the grid).
EnhancementCurve curveAtVoxel(const Dataset& dce, const Index3& voxel, int radius = 1);
}  // namespace idv::plugin
