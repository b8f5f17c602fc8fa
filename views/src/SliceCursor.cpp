#include "idv/views/SliceCursor.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace idv::views {
namespace {

/// Screen axes in LPS: right (+u), down (+v), towards the viewer.
void axes(SliceOrientation o, Vec3& right, Vec3& down, Vec3& normal) {
  switch (o) {
    case SliceOrientation::Axial:  // seen from the feet: patient's left (+x) on screen right
      right = {1, 0, 0};
      down = {0, 1, 0};  // anterior (-y) up
      normal = {0, 0, -1};
      break;
    case SliceOrientation::Coronal:  // seen from the front
      right = {1, 0, 0};
      down = {0, 0, -1};  // superior up
      normal = {0, -1, 0};
      break;
    case SliceOrientation::Sagittal:  // seen from the patient's left
      right = {0, 1, 0};              // posterior on the right, anterior on the left
      down = {0, 0, -1};
      normal = {1, 0, 0};
      break;
  }
}

int axisOf(SliceOrientation o) {
  return o == SliceOrientation::Axial ? 2 : o == SliceOrientation::Coronal ? 1 : 0;
}

}  // namespace

SliceCursor::SliceCursor(const Geometry& grid) : grid_(grid) {
  lo_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         std::numeric_limits<double>::infinity()};
  hi_ = {-lo_[0], -lo_[1], -lo_[2]};
  const Size3 n = grid.size();
  for (int c = 0; c < 8; ++c) {
    const Vec3 ijk{(c & 1) ? static_cast<double>(n.x - 1) : 0.0,
                   (c & 2) ? static_cast<double>(n.y - 1) : 0.0,
                   (c & 4) ? static_cast<double>(n.z - 1) : 0.0};
    const Vec3 p = grid.indexToLps(ijk);
    for (int a = 0; a < 3; ++a) {
      lo_[a] = std::min(lo_[a], p[a]);
      hi_[a] = std::max(hi_[a], p[a]);
    }
  }
  position_ = 0.5 * (lo_ + hi_);
}

void SliceCursor::setPosition(const Vec3& lps) {
  for (int a = 0; a < 3; ++a) {
    position_[a] = std::isfinite(lps[a]) ? std::clamp(lps[a], lo_[a], hi_[a]) : position_[a];
  }
}

Index3 SliceCursor::voxel() const {
  const Vec3 c = grid_.lpsToIndex(position_);
  const Size3 n = grid_.size();
  return {std::clamp<std::int64_t>(std::lround(c[0]), 0, n.x - 1),
          std::clamp<std::int64_t>(std::lround(c[1]), 0, n.y - 1),
          std::clamp<std::int64_t>(std::lround(c[2]), 0, n.z - 1)};
}

SliceFrame SliceCursor::frame(SliceOrientation o, double pixel_mm) const {
  SliceFrame f;
  f.orientation = o;
  Vec3 r{};
  Vec3 d{};
  axes(o, r, d, f.normal);
  f.right = pixel_mm * r;
  f.down = pixel_mm * d;
  // Extent of the volume's box along the screen axes.
  const auto extent = [&](const Vec3& axis) {
    double a = 0.0;
    double b = 0.0;
    for (int c = 0; c < 3; ++c) {
      a += axis[c] * (axis[c] >= 0.0 ? lo_[c] : hi_[c]);
      b += axis[c] * (axis[c] >= 0.0 ? hi_[c] : lo_[c]);
    }
    return std::array<double, 2>{a, b};
  };
  const auto eu = extent(r);
  const auto ev = extent(d);
  f.width = std::max(1, static_cast<int>(std::ceil((eu[1] - eu[0]) / pixel_mm)) + 1);
  f.height = std::max(1, static_cast<int>(std::ceil((ev[1] - ev[0]) / pixel_mm)) + 1);
  // The plane through the cursor; pixel (0, 0) at the box's top-left corner.
  const double depth = dot(position_, f.normal);
  f.origin = eu[0] * r + ev[0] * d + depth * f.normal;
  return f;
}

Vec3 SliceCursor::pixelToLps(const SliceFrame& f, double u, double v) {
  return f.origin + u * f.right + v * f.down;
}

std::array<double, 2> SliceCursor::lpsToPixel(const SliceFrame& f, const Vec3& p) {
  const Vec3 d = p - f.origin;
  return {dot(d, f.right) / dot(f.right, f.right), dot(d, f.down) / dot(f.down, f.down)};
}

void SliceCursor::click(const SliceFrame& f, double u, double v) {
  Vec3 p = pixelToLps(f, u, v);
  // Stay in the clicked view's plane: keep the cursor's coordinate along its normal.
  const int a = axisOf(f.orientation);
  p[a] = position_[a];
  setPosition(p);
}

double SliceCursor::sliceStepMm(SliceOrientation o) const {
  // The volume's spacing along the patient axis: the index axis most aligned with it.
  const int a = axisOf(o);
  double best = 0.0;
  double step = grid_.spacing()[0];
  for (int c = 0; c < 3; ++c) {
    const double w = std::abs(grid_.direction()[3 * a + c]);
    if (w > best) {
      best = w;
      step = grid_.spacing()[c];
    }
  }
  return step;
}

void SliceCursor::scroll(SliceOrientation o, int steps) {
  Vec3 p = position_;
  p[axisOf(o)] += static_cast<double>(steps) * sliceStepMm(o);
  setPosition(p);
}

double SliceCursor::slicePositionMm(SliceOrientation o) const {
  return position_[axisOf(o)];
}

OrientationLabels SliceCursor::labels(SliceOrientation o) {
  switch (o) {
    case SliceOrientation::Axial:
      return {"R", "L", "A", "P"};
    case SliceOrientation::Coronal:
      return {"R", "L", "S", "I"};
    case SliceOrientation::Sagittal:
      return {"A", "P", "S", "I"};
  }
  return {};
}

}  // namespace idv::views
