#include "idv/detection/ScanSuitability.h"

#include <cstdio>

namespace idv::detection {

namespace {

std::string mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

ScanSuitability assessScan(const Geometry& g) {
  ScanSuitability s;
  const auto slices = g.size().z;
  const double step = g.spacing()[2];
  const double extent = static_cast<double>(slices) * step;
  if (slices < kMinSlices || extent < kMinExtentMm) {
    s.usable = false;
    s.warnings.push_back(std::to_string(slices) + " slice(s), " + mm(extent) +
                         " mm along the slice normal: too few for nodule detection (it needs " +
                         std::to_string(kMinSlices) + " slices and " + mm(kMinExtentMm) +
                         " mm of chest); no findings");
    return s;
  }
  if (step > kThickSliceMm) {
    s.smallest_nodule_mm = 2.0 * step;
    s.warnings.push_back("slices of " + mm(step) + " mm are too thick for nodules under " +
                         mm(s.smallest_nodule_mm) + " mm; smaller findings are not reported");
  }
  return s;
}

}  // namespace idv::detection
