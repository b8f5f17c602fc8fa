// The CT scene of a set of findings that idv demo and the report's 3D key image show: the
// findings as focus (importance from their probability, FindingImportance.h) in their context
// bands, nodule-red over ct-lung (presets from `resources`/tf), shaded, conical MImP with halos
// and labels, seen from anterior 10 degrees up. Positions in LPS mm, values in HU.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "idv/importance/FindingImportance.h"
#include "idv/importance/Scene.h"

namespace idv::importance {

struct FindingSceneOptions {
  double min_probability = 0.25;    ///< findings below are context
  double sample_distance_mm = 0.7;  ///< mm
  double halo_width_px = 5.0;
  int size = 512;  ///< image width and height (pixels)
};

/// `regions` (optional): the findings' voxels (label = Finding::label). No finding at or above
/// min_probability: plain DVR of the chest. Throws InputError for a missing preset.
Scene findingScene(std::shared_ptr<const CtVolume> ct, const std::vector<Finding>& findings,
                   const LabelVolume* regions, const std::filesystem::path& resources,
                   const FindingSceneOptions& options = {});

}  // namespace idv::importance
