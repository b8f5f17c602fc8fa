// A perspective or orthographic camera in patient LPS (mm) and the image it renders. Rays run
// from the eye through pixel centres; t along a ray is distance in mm from the eye (perspective)
// or from the image plane through the eye (orthographic).
#pragma once

#include <array>
#include <optional>

#include "idv/core/Geometry.h"

namespace idv::importance {

struct Ray {
  Vec3 origin;
  Vec3 direction;  ///< unit
};

struct Camera {
  Vec3 position{0.0, -500.0, 0.0};
  Vec3 focal_point{0.0, 0.0, 0.0};
  Vec3 view_up{0.0, 0.0, 1.0};
  double view_angle_deg = 30.0;  ///< vertical, perspective
  bool parallel = false;
  double parallel_scale_mm = 100.0;  ///< half the image height, orthographic
  int width = 512;
  int height = 512;

  /// Throws InputError for a degenerate camera (eye on the focal point, up along the view).
  void validate() const;
  [[nodiscard]] Ray ray(double px, double py) const;
  [[nodiscard]] Vec3 viewDirection() const { return normalized(focal_point - position); }
  /// Right and up unit vectors of the image plane.
  void basis(Vec3& right, Vec3& up) const;
  /// Pixel coordinates (x, y; pixel centres at integers, as ray() takes them) of an LPS point;
  /// nullopt for a point at or behind the eye (perspective). The inverse of ray().
  [[nodiscard]] std::optional<std::array<double, 2>> project(const Vec3& p) const;
  /// Size in mm of one pixel at distance t from the eye.
  [[nodiscard]] double pixelSizeAt(double t_mm) const;
  /// The same camera with its eye turned by `angle_rad` about the focal point, around view_up
  /// (an orbit's views: `idv render --orbit`, the benchmarks).
  [[nodiscard]] Camera orbited(double angle_rad) const;

  /// A camera looking at the centre of `g` from direction `from` (LPS, pointing from the
  /// centre towards the eye), framing the whole volume.
  static Camera framing(const Geometry& g, Vec3 from, Vec3 up, int width, int height,
                        bool parallel = false);
};

}  // namespace idv::importance
