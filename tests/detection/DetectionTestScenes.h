// Detection tests' shared set-up: a noisy thorax phantom (noise and partial volume, as a scan
// has them) on a given grid, and detection options with the shipped nodule model.
#pragma once

#include <cstdint>
#include <string>

#include "idv/detection/NoduleDetector.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::detection::test {

/// The default thorax phantom of `seed`, size voxels at spacing_mm (mm), with noise and PVE.
inline phantoms::ThoraxPhantom noisyThorax(const Size3& size, const Vec3& spacing_mm,
                                           std::uint64_t seed) {
  phantoms::ThoraxSpec spec;
  spec.size = size;
  spec.spacing_mm = spacing_mm;
  spec.seed = seed;
  spec.effects = phantoms::EffectSpec::parse("noise,pve");
  return phantoms::makeThorax(spec);
}

/// The detector's defaults with the shipped model (resources/detection) and no probability
/// volume.
inline DetectionOptions shippedModelOptions() {
  DetectionOptions o;
  o.model =
      NoduleModel::readFile(std::string(IDV_SOURCE_DIR) + "/resources/detection/nodule-model.json");
  o.probability_volume = false;
  return o;
}

}  // namespace idv::detection::test
