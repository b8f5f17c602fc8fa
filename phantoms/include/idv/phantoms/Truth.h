// Ground truth of a phantom: every nodule or tumour with its centre (LPS mm), diameter (mm),
// volume (mm^3, counted from the voxels), type and intensity parameters, plus the effects
// that were simulated. Serialised as truth.json next to the DICOM files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "idv/core/Finding.h"
#include "idv/phantoms/Effects.h"

namespace idv::phantoms {

struct LesionTruth {
  std::uint16_t label = 0;  ///< label id in the phantom's truth LabelVolume
  std::string name;         ///< e.g. "N03"
  FindingType type = FindingType::Solid;
  std::string shape = "sphere";      ///< sphere | lobulated
  std::string context = "isolated";  ///< isolated | juxta-vascular | juxta-pleural (thorax)
  BodySide side = BodySide::Unknown;
  Vec3 center_lps{};
  double diameter_mm = 0.0;          ///< nominal diameter of the main sphere
  double volume_mm3 = 0.0;           ///< voxel count x voxel volume
  double analytic_volume_mm3 = 0.0;  ///< 4/3 pi r^3 for spheres; union estimate otherwise
  /// Thorax: the part of volume_mm3 inside the lungs, what a reader outlines (a juxta-pleural
  /// nodule's sphere reaches into the chest wall, at the wall's HU).
  double lung_volume_mm3 = 0.0;
  double value = 0.0;             ///< HU (CT) or baseline MR units
  double core_value = 0.0;        ///< part-solid: HU of the solid core
  double core_diameter_mm = 0.0;  ///< part-solid: diameter of the solid core
  // Breast DCE: kinetic curve.
  std::string kinetics;      ///< persistent | plateau | washout
  double enhancement = 0.0;  ///< peak relative enhancement A
  double wash_slope = 0.0;   ///< late slope per 300 s
  double uptake_tau_s = 0.0;
  // Breast DCE: surface-to-surface distances (mm) from the tumour's shapes to the model's skin
  // (the breast's outer surface), chest wall (the pectoral surface its base lies on) and the
  // nipple's tip, computed on the analytic model, not on voxels.
  double distance_to_skin_mm = 0.0;
  double distance_to_chest_wall_mm = 0.0;
  double distance_to_nipple_mm = 0.0;
};

struct PhantomTruth {
  std::string kind;  ///< thorax | breast-dce
  std::uint64_t seed = 0;
  EffectSpec effects;
  std::vector<LesionTruth> lesions;
  std::vector<double> phase_times_s;  ///< breast DCE only
  /// Breast DCE with motion: each phase's content relative to phase 0 (mm, LPS; {0,0,0} for
  /// phase 0 and without motion).
  std::vector<Vec3> phase_shifts_mm;
  std::vector<Vec3> nipples_lps;  ///< breast DCE: right, then left nipple tip

  [[nodiscard]] nlohmann::json toJson() const;
  static PhantomTruth fromJson(const nlohmann::json& j);
};

}  // namespace idv::phantoms
