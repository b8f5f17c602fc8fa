// A breast DCE-MRI study as the analysis reads it: the phases on one grid (scanner units, phase
// 0 before contrast) and their acquisition times (s after phase 0). The volumes are shared, not
// copied: the workstation's dataset and the analysis hold the same ones.
#pragma once

#include <memory>
#include <vector>

#include "idv/core/Volume.h"
#include "idv/core/Volume4D.h"

namespace idv::breast {

struct DceSeries {
  std::vector<std::shared_ptr<const CtVolume>> phases;
  std::vector<double> times_s;

  [[nodiscard]] const Geometry& geometry() const { return phases.front()->geometry(); }
  /// Throws InputError for no phase, a phase on another grid, or times that are not one per
  /// phase and increasing.
  void validate() const;
  /// The phases of an MR time series (uint16 scanner units) as int16, values above 32767
  /// clamped (the phantom's and most scanners' values stay far below).
  static DceSeries fromMr(const Volume4D<std::uint16_t>& mr);
};

}  // namespace idv::breast
