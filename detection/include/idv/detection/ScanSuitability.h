// Whether a CT can be searched for lung nodules, and from which size on, judged from its grid
// before any work: a nodule must cross at least two slices to be told from a vessel cut across,
// so slices t mm apart find nodules of 2 t mm and larger (slices over 5 mm apart get a warning
// naming that size, and smaller findings are not reported); fewer than 5 slices or under 30 mm
// along the slice normal (a single slice, a scout) is no chest CT for detection at all.
#pragma once

#include <string>
#include <vector>

#include "idv/core/Geometry.h"

namespace idv::detection {

struct ScanSuitability {
  bool usable = true;
  double smallest_nodule_mm = 0.0;  ///< findings below this long axis are not reported (0: all)
  std::vector<std::string> warnings;
};

constexpr double kThickSliceMm = 5.0;
constexpr int kMinSlices = 5;
constexpr double kMinExtentMm = 30.0;

ScanSuitability assessScan(const Geometry& g);

}  // namespace idv::detection
