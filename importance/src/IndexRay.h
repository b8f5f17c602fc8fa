// Private to importance/: a viewing ray in the volume's continuous index space, clipped to the
// voxel box, and the per-frame generator that makes one per pixel without redoing the
// camera's basis and the LPS-to-index transform for every pixel. The ray parameter t stays in
// mm along the LPS ray, so sample distances and opacity correction keep their physical units.
#pragma once

#include <cmath>
#include <limits>

#include "idv/core/Geometry.h"
#include "idv/importance/Camera.h"

namespace idv::importance::detail {

/// p(t) = o + t d in index units, t in mm along the unit LPS ray; [t0, t1] inside the box
/// [-0.5, n - 0.5]^3; id = 1 / d per axis (0 where the ray is parallel to that axis).
struct IndexRay {
  float ox, oy, oz, dx, dy, dz;
  float t0, t1;
  bool hit;
  float idx, idy, idz;
};

/// Clips the index-space ray (origin o, direction d per mm) to the voxel box of size n.
inline IndexRay clipIndexRay(const Vec3& o, const Vec3& d, const Size3& size) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  IndexRay ir{static_cast<float>(o[0]),
              static_cast<float>(o[1]),
              static_cast<float>(o[2]),
              static_cast<float>(d[0]),
              static_cast<float>(d[1]),
              static_cast<float>(d[2]),
              0.0f,
              inf,
              true,
              0.0f,
              0.0f,
              0.0f};
  const double n[3] = {static_cast<double>(size.x), static_cast<double>(size.y),
                       static_cast<double>(size.z)};
  float* inv[3] = {&ir.idx, &ir.idy, &ir.idz};
  double t0 = -1e30;
  double t1 = 1e30;
  for (std::size_t a = 0; a < 3; ++a) {
    const double lo = -0.5;
    const double hi = n[a] - 0.5;
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo || o[a] > hi) {
        ir.hit = false;
        return ir;
      }
      continue;
    }
    const double id = 1.0 / d[a];
    *inv[a] = static_cast<float>(id);
    double ta = (lo - o[a]) * id;
    double tb = (hi - o[a]) * id;
    if (ta > tb) {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  t0 = std::max(t0, 0.0);
  ir.hit = t1 > t0;
  ir.t0 = static_cast<float>(t0);
  ir.t1 = static_cast<float>(t1);
  return ir;
}

/// The ray of Camera::ray(x, y) in index space, clipped to the volume.
inline IndexRay toIndexRay(const Geometry& g, const Ray& r) {
  const Vec3 o = g.lpsToIndex(r.origin);
  return clipIndexRay(o, g.lpsToIndex(r.origin + r.direction) - o, g.size());
}

/// Per-frame ray generator: the same rays as Camera::ray + toIndexRay, with the camera basis,
/// the field-of-view factor and the index-space images of the basis vectors computed once.
class PixelRays {
 public:
  PixelRays(const Camera& camera, const Geometry& g) : size_(g.size()), parallel_(camera.parallel) {
    Vec3 right;
    Vec3 up;
    camera.basis(right, up);
    const Vec3 view = camera.viewDirection();
    const double aspect = static_cast<double>(camera.width) / camera.height;
    const double h = parallel_
                         ? camera.parallel_scale_mm
                         : std::tan(0.5 * camera.view_angle_deg * 3.14159265358979323846 / 180.0);
    const Vec3 zero = g.lpsToIndex(g.origin());
    auto linear = [&](const Vec3& v) { return g.lpsToIndex(g.origin() + v) - zero; };
    right_ = (h * aspect) * right;
    up_ = h * up;
    view_ = view;
    origin_ = g.lpsToIndex(camera.position);
    rightIndex_ = linear(right_);
    upIndex_ = linear(up_);
    viewIndex_ = linear(view_);
    sx_ = 2.0 / camera.width;
    sy_ = 2.0 / camera.height;
  }

  /// The ray through continuous pixel (px, py), (0, 0) the top-left pixel's corner - 0.5.
  [[nodiscard]] IndexRay at(double px, double py) const {
    const double x = (px + 0.5) * sx_ - 1.0;
    const double y = 1.0 - (py + 0.5) * sy_;
    if (parallel_) {
      return clipIndexRay(origin_ + x * rightIndex_ + y * upIndex_, viewIndex_, size_);
    }
    const double len = norm(view_ + x * right_ + y * up_);
    return clipIndexRay(origin_, (1.0 / len) * (viewIndex_ + x * rightIndex_ + y * upIndex_),
                        size_);
  }

 private:
  Size3 size_;
  bool parallel_;
  Vec3 right_{}, up_{}, view_{}, origin_{};
  Vec3 rightIndex_{}, upIndex_{}, viewIndex_{};
  double sx_ = 1.0, sy_ = 1.0;
};

}  // namespace idv::importance::detail
