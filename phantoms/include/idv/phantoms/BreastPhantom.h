// Synthetic breast DCE-MRI with ground truth: a prone patient (HFP) with two breasts of fat,
// skin and fibroglandular tissue in front of the pectoral muscle and chest wall, and one or more
// enhancing tumours, each with its own kinetic curve (persistent / plateau / washout). N phases
// (default 6) with acquisition times in seconds; MR values in scanner units (uint16). The
// tumour mask is ground truth for the first phase. Effects run only when asked (Effects.h).
#pragma once

#include <cstdint>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume4D.h"
#include "idv/phantoms/Effects.h"
#include "idv/phantoms/Kinetics.h"
#include "idv/phantoms/Truth.h"

namespace idv::phantoms {

struct TumourRequest {
  double diameter_mm = 16.0;
  KineticType kinetics = KineticType::Washout;
  double enhancement = 1.5;         ///< peak relative enhancement
  std::string shape = "lobulated";  ///< sphere | lobulated
  int side = +1;                    ///< +1 left breast, -1 right breast
};

struct BreastDceSpec {
  Size3 size{256, 256, 64};
  Vec3 spacing_mm{1.4, 1.4, 2.5};
  std::uint64_t seed = 1;
  EffectSpec effects;
  int phases = 6;
  double phase_interval_s = 75.0;
  std::vector<TumourRequest> tumours = {
      {18.0, KineticType::Washout, 1.6, "lobulated", +1},
      {9.0, KineticType::Persistent, 1.0, "sphere", -1},
  };
};

struct BreastPhantom {
  Volume4D<std::uint16_t> dce;  ///< phase 0 pre-contrast
  LabelVolume tumours;          ///< one label per tumour (1..N), on the first phase's grid
  PhantomTruth truth;
};

/// Throws InputError for an unusable spec (no phases, tumour does not fit).
BreastPhantom makeBreastDce(const BreastDceSpec& spec);

}  // namespace idv::phantoms
