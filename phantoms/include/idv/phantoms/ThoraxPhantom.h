// Synthetic chest CT in HU with ground truth: body outline (fat, muscle), spine, sternum and
// ribs, lungs (parenchyma -850 HU) with a domed diaphragm and a cardiac notch, a branching
// tapered vessel tree and airways in each lung, and nodules of 3-30 mm: solid spherical and
// lobulated, part-solid and ground-glass, juxta-vascular and juxta-pleural. Deterministic for a
// seed; acquisition effects run only when the spec asks for them (see Effects.h).
#pragma once

#include <cstdint>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/phantoms/Effects.h"
#include "idv/phantoms/Truth.h"

namespace idv::phantoms {

/// One nodule to place; the generator picks its position (from the seed) by its context.
struct NoduleRequest {
  FindingType type = FindingType::Solid;
  double diameter_mm = 8.0;
  std::string shape = "sphere";      ///< sphere | lobulated
  std::string context = "isolated";  ///< isolated | juxta-vascular | juxta-pleural
};

struct ThoraxSpec {
  Size3 size{512, 512, 160};
  Vec3 spacing_mm{0.7, 0.7, 2.0};
  std::uint64_t seed = 1;
  EffectSpec effects;
  std::vector<NoduleRequest> nodules = defaultNodules();

  /// 14 nodules from 3 to 30 mm covering every type and context.
  static std::vector<NoduleRequest> defaultNodules();
  /// 13 sub-solid nodules, the set the sub-solid detection is fitted and tested on: ground-glass
  /// 6-30 mm and part-solid 8-25 mm, isolated, against a vessel and against the pleura.
  static std::vector<NoduleRequest> subsolidNodules();
};

struct ThoraxPhantom {
  CtVolume hu;          ///< HU, clamped to [-1024, 3071]
  LabelVolume nodules;  ///< one label per nodule (1..N)
  LabelVolume lungs;    ///< 1 = right lung, 2 = left lung (parenchyma and what it holds)
  PhantomTruth truth;
};

/// Throws InputError when a nodule cannot be placed (grid too small for the anatomy).
ThoraxPhantom makeThorax(const ThoraxSpec& spec);

}  // namespace idv::phantoms
