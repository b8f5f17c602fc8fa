#include "idv/importance/Camera.h"

#include <cmath>
#include <numbers>

#include "idv/core/Errors.h"

namespace idv::importance {

void Camera::validate() const {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw InputError("camera: image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is not 1..16384");
  }
  const Vec3 d = focal_point - position;
  if (!(norm(d) > 1e-9) || !std::isfinite(norm(d))) {
    throw InputError("camera: position and focal point must differ and be finite");
  }
  if (norm(cross(normalized(d), normalized(view_up))) < 1e-6) {
    throw InputError("camera: view-up is parallel to the viewing direction");
  }
  if (!parallel && !(view_angle_deg > 0.0 && view_angle_deg < 179.0)) {
    throw InputError("camera: view angle must be in (0, 179) degrees");
  }
  if (parallel && !(parallel_scale_mm > 0.0)) {
    throw InputError("camera: parallel scale must be positive");
  }
}

void Camera::basis(Vec3& right, Vec3& up) const {
  const Vec3 d = viewDirection();
  right = normalized(cross(d, view_up));
  up = cross(right, d);
}

Ray Camera::ray(double px, double py) const {
  Vec3 right;
  Vec3 up;
  basis(right, up);
  const Vec3 d = viewDirection();
  // Pixel (0, 0) is the top-left; y grows downwards.
  const double x = (px + 0.5) / width * 2.0 - 1.0;
  const double y = 1.0 - (py + 0.5) / height * 2.0;
  const double aspect = static_cast<double>(width) / height;
  if (parallel) {
    const Vec3 o =
        position + (x * parallel_scale_mm * aspect) * right + (y * parallel_scale_mm) * up;
    return {o, d};
  }
  const double h = std::tan(0.5 * view_angle_deg * std::numbers::pi / 180.0);
  return {position, normalized(d + (x * h * aspect) * right + (y * h) * up)};
}

std::optional<std::array<double, 2>> Camera::project(const Vec3& p) const {
  Vec3 right;
  Vec3 up;
  basis(right, up);
  const Vec3 v = p - position;
  const double aspect = static_cast<double>(width) / height;
  double x = 0.0;
  double y = 0.0;
  if (parallel) {
    x = dot(v, right) / (parallel_scale_mm * aspect);
    y = dot(v, up) / parallel_scale_mm;
  } else {
    const double z = dot(v, viewDirection());
    if (z <= 1e-9) {
      return std::nullopt;
    }
    const double h = std::tan(0.5 * view_angle_deg * std::numbers::pi / 180.0);
    x = dot(v, right) / (z * h * aspect);
    y = dot(v, up) / (z * h);
  }
  return std::array<double, 2>{0.5 * (x + 1.0) * width - 0.5, 0.5 * (1.0 - y) * height - 0.5};
}

double Camera::pixelSizeAt(double t_mm) const {
  if (parallel) {
    return 2.0 * parallel_scale_mm / height;
  }
  return 2.0 * t_mm * std::tan(0.5 * view_angle_deg * std::numbers::pi / 180.0) / height;
}

Camera Camera::framing(const Geometry& g, Vec3 from, Vec3 up, int width, int height,
                       bool parallel) {
  const Vec3 lo = g.indexToLps(Vec3{-0.5, -0.5, -0.5});
  const Vec3 hi = g.indexToLps(Vec3{g.size().x - 0.5, g.size().y - 0.5, g.size().z - 0.5});
  const Vec3 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * norm(hi - lo);
  Camera c;
  c.width = width;
  c.height = height;
  c.parallel = parallel;
  c.focal_point = centre;
  c.view_up = up;
  c.view_angle_deg = 30.0;
  c.parallel_scale_mm = radius * 1.02;
  const double distance =
      radius / std::sin(0.5 * c.view_angle_deg * std::numbers::pi / 180.0) * 1.02;
  c.position = centre + distance * normalized(from);
  return c;
}

Camera Camera::orbited(double angle_rad) const {
  Camera c = *this;
  const Vec3 up = normalized(view_up);
  const Vec3 v = position - focal_point;
  const Vec3 rotated = std::cos(angle_rad) * v + std::sin(angle_rad) * cross(up, v) +
                       (dot(up, v) * (1.0 - std::cos(angle_rad))) * up;
  c.position = focal_point + rotated;
  return c;
}

}  // namespace idv::importance
