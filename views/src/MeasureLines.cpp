#include "idv/views/MeasureLines.h"

#include <cmath>

namespace idv::views {

double distanceFromPlane(const SliceFrame& f, const Vec3& lps) {
  return dot(lps - f.origin, f.normal);
}

bool inPlane(const SliceFrame& f, const MeasureLine& line, double tolerance_mm) {
  return std::abs(distanceFromPlane(f, line.from_lps)) <= tolerance_mm &&
         std::abs(distanceFromPlane(f, line.to_lps)) <= tolerance_mm;
}

std::optional<EndpointHit> pickEndpoint(const SliceFrame& f, const std::vector<MeasureLine>& lines,
                                        double u, double v, double tolerance_px,
                                        double plane_tolerance_mm) {
  std::optional<EndpointHit> best;
  double bestDistance = tolerance_px;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!inPlane(f, lines[i], plane_tolerance_mm)) {
      continue;
    }
    for (const bool toEnd : {false, true}) {
      const auto p = SliceCursor::lpsToPixel(f, toEnd ? lines[i].to_lps : lines[i].from_lps);
      const double d = std::hypot(p[0] - u, p[1] - v);
      if (d <= bestDistance) {
        bestDistance = d;
        best = EndpointHit{i, toEnd};
      }
    }
  }
  return best;
}

void moveEndpoint(const SliceFrame& f, MeasureLine& line, bool to_end, double u, double v) {
  Vec3& end = to_end ? line.to_lps : line.from_lps;
  const double offset = distanceFromPlane(f, end);
  end = SliceCursor::pixelToLps(f, u, v) + offset * f.normal;
}

}  // namespace idv::views
