// Small fixed-size vector and matrix types for patient-space geometry.
// Vec3 holds either a continuous voxel index (i, j, k) or a point in patient LPS (mm);
// Mat3 is row-major and multiplies column vectors.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace idv {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major: m[3 * row + col]

/// Voxel counts along i, j, k.
struct Size3 {
  std::int64_t x = 0;
  std::int64_t y = 0;
  std::int64_t z = 0;
  [[nodiscard]] std::int64_t count() const { return x * y * z; }
  bool operator==(const Size3&) const = default;
};

/// Integer voxel index.
struct Index3 {
  std::int64_t i = 0;
  std::int64_t j = 0;
  std::int64_t k = 0;
  bool operator==(const Index3&) const = default;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline Vec3 operator-(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3 operator*(double s, const Vec3& a) {
  return {s * a[0], s * a[1], s * a[2]};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0.0 ? (1.0 / n) * a : Vec3{0.0, 0.0, 0.0};
}

inline Vec3 operator*(const Mat3& m, const Vec3& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

inline Mat3 identity3() {
  return {1, 0, 0, 0, 1, 0, 0, 0, 1};
}

/// Column c of m (for a direction matrix: the LPS direction of index axis c).
inline Vec3 column(const Mat3& m, int c) {
  return {m[c], m[3 + c], m[6 + c]};
}

}  // namespace idv
