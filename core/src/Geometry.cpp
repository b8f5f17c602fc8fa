#include "idv/core/Geometry.h"

#include <cmath>
#include <sstream>

#include "idv/core/Errors.h"

namespace idv {

namespace {

bool finite3(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

double det3(const Mat3& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
         m[2] * (m[3] * m[7] - m[4] * m[6]);
}

Mat3 inverse3(const Mat3& m) {
  const double d = det3(m);
  const double s = 1.0 / d;
  return {s * (m[4] * m[8] - m[5] * m[7]), s * (m[2] * m[7] - m[1] * m[8]),
          s * (m[1] * m[5] - m[2] * m[4]), s * (m[5] * m[6] - m[3] * m[8]),
          s * (m[0] * m[8] - m[2] * m[6]), s * (m[2] * m[3] - m[0] * m[5]),
          s * (m[3] * m[7] - m[4] * m[6]), s * (m[1] * m[6] - m[0] * m[7]),
          s * (m[0] * m[4] - m[1] * m[3])};
}

}  // namespace

Geometry::Geometry(Size3 size, Vec3 spacing_mm, Vec3 origin_lps, Mat3 direction)
    : size_(size), spacing_(spacing_mm), origin_(origin_lps), direction_(direction) {
  validate();
  updateMatrices();
}

Geometry Geometry::axialCentered(Size3 size, Vec3 spacing_mm, double z0_mm) {
  const double x0 = -0.5 * static_cast<double>(size.x - 1) * spacing_mm[0];
  const double y0 = -0.5 * static_cast<double>(size.y - 1) * spacing_mm[1];
  return {size, spacing_mm, {x0, y0, z0_mm}, identity3()};
}

void Geometry::validate() const {
  if (size_.x <= 0 || size_.y <= 0 || size_.z <= 0) {
    throw GeometryError("empty grid: size " + std::to_string(size_.x) + "x" +
                        std::to_string(size_.y) + "x" + std::to_string(size_.z));
  }
  for (double s : spacing_) {
    if (!std::isfinite(s) || s <= 0.0) {
      std::ostringstream os;
      os << "spacing must be positive and finite, got " << spacing_[0] << " x " << spacing_[1]
         << " x " << spacing_[2] << " mm";
      throw GeometryError(os.str());
    }
  }
  if (!finite3(origin_)) {
    throw GeometryError("origin is not finite");
  }
  constexpr double kTol = 1e-4;
  for (int a = 0; a < 3; ++a) {
    const Vec3 ca = column(direction_, a);
    if (!finite3(ca)) {
      throw GeometryError("direction cosines are not finite");
    }
    for (int b = a; b < 3; ++b) {
      const double expected = (a == b) ? 1.0 : 0.0;
      if (std::abs(dot(ca, column(direction_, b)) - expected) > kTol) {
        throw GeometryError("direction cosines are not orthonormal");
      }
    }
  }
}

void Geometry::updateMatrices() {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      indexToPhysical_[3 * r + c] = direction_[3 * r + c] * spacing_[c];
    }
  }
  physicalToIndex_ = inverse3(indexToPhysical_);
}

bool Geometry::nearestVoxel(const Vec3& ijk, Index3& out) const {
  out = {static_cast<std::int64_t>(std::llround(ijk[0])),
         static_cast<std::int64_t>(std::llround(ijk[1])),
         static_cast<std::int64_t>(std::llround(ijk[2]))};
  return contains(out);
}

Geometry Geometry::withSize(Size3 size) const {
  return {size, spacing_, origin_, direction_};
}

bool Geometry::sameGrid(const Geometry& o, double tol) const {
  if (!(size_ == o.size_)) {
    return false;
  }
  for (int a = 0; a < 3; ++a) {
    if (std::abs(spacing_[a] - o.spacing_[a]) > tol || std::abs(origin_[a] - o.origin_[a]) > tol) {
      return false;
    }
  }
  for (int a = 0; a < 9; ++a) {
    if (std::abs(direction_[a] - o.direction_[a]) > tol) {
      return false;
    }
  }
  return true;
}

std::string Geometry::describe() const {
  std::ostringstream os;
  os << size_.x << "x" << size_.y << "x" << size_.z << " voxels, " << spacing_[0] << " x "
     << spacing_[1] << " x " << spacing_[2] << " mm, origin (" << origin_[0] << ", " << origin_[1]
     << ", " << origin_[2] << ") LPS mm";
  return os.str();
}

}  // namespace idv
