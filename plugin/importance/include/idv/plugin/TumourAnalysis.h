// Breast DCE-MRI analysis for the workstation, Qt-free: the enhancement curve of a voxel's
// neighbourhood or of a mask (mean signal per phase, relative enhancement (S - S0) / S0, type
// persistent / plateau / washout after the usual late-slope rule), and the measurements a
// surgeon plans with: tumour volume (mm^3), largest diameter (mm), and the shortest distances
// (mm) from the tumour's surface to the skin and to the chest wall.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/LabelVolume.h"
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
/// Mean over the voxels of `mask` carrying `label` (0: any non-zero label).
EnhancementCurve curveOverMask(const Dataset& dce, const LabelVolume& mask,
                               std::uint16_t label = 0);

struct TumourMeasures {
  std::size_t voxels = 0;
  double volume_mm3 = 0.0;
  double largest_diameter_mm = 0.0;  ///< surface to surface
  Vec3 centroid_lps{};
  std::optional<double> skin_distance_mm;  ///< tumour surface to the body surface
  std::optional<double> chest_wall_distance_mm;
  std::string chest_wall_note;  ///< why the chest wall was not found, when it was not
};

/// `anatomy`: a phase showing the body (the pre-contrast phase). The body is what a threshold
/// (Otsu's, or half the median above it when lower) separates from the air reachable from each
/// axial slice's border; the skin distance is to the nearest such air voxel. The chest wall, in
/// each axial slice, is the first voxel along the patient midline (posterior from the sternal skin,
/// past the subcutaneous fat) brighter than 1.3 x the breasts' median signal -- the pectoral
/// muscle and sternum of a fat-suppressed T1 study. Needs a grid whose rows run along LPS x and
/// columns along y (within 25 degrees); otherwise the chest wall is left out with a note.
/// Throws InputError for a mask on another grid or without the label.
TumourMeasures measureTumour(const CtVolume& anatomy, const LabelVolume& mask,
                             std::uint16_t label = 0);

}  // namespace idv::plugin
