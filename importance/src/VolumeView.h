// Private to importance/: the renderer's view of a volume on its native voxel type and the
// trilinear interpolation the ray caster samples with (index units). Shared with the
// micro-benchmarks in bench/.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace idv::importance::detail {

inline constexpr int kBrick = 8;  ///< brick edge (voxels) of the skipping grid

/// floor() for x > -1 without a libm call (positions in the volume box are >= -0.5).
inline float floorFast(float x) {
  return static_cast<float>(static_cast<std::int64_t>(x + 1.0f) - 1);
}
/// Trilinear interpolation of a cell's corner values c (x fastest, then y, then z) at the
/// weights (u, v, w) in [0, 1]; with `grad`, also the interpolant's gradient (index units).
inline float interpolateCell(const float c[8], float u, float v, float w, float* grad = nullptr) {
  const float c00 = c[0] + u * (c[1] - c[0]);
  const float c10 = c[2] + u * (c[3] - c[2]);
  const float c01 = c[4] + u * (c[5] - c[4]);
  const float c11 = c[6] + u * (c[7] - c[6]);
  const float c0 = c00 + v * (c10 - c00);
  const float c1 = c01 + v * (c11 - c01);
  if (grad != nullptr) {
    const float dx00 = c[1] - c[0], dx10 = c[3] - c[2], dx01 = c[5] - c[4], dx11 = c[7] - c[6];
    const float dx0 = dx00 + v * (dx10 - dx00);
    const float dx1 = dx01 + v * (dx11 - dx01);
    grad[0] = dx0 + w * (dx1 - dx0);
    grad[1] = (c10 - c00) + w * ((c11 - c01) - (c10 - c00));
    grad[2] = c1 - c0;
  }
  return c0 + w * (c1 - c0);
}

/// The eight corner values of the cell whose first voxel is q (strides sy, sz), as floats.
template <typename T>
inline void loadCell(const T* q, std::size_t sy, std::size_t sz, float c[8]) {
  c[0] = static_cast<float>(q[0]);
  c[1] = static_cast<float>(q[1]);
  c[2] = static_cast<float>(q[sy]);
  c[3] = static_cast<float>(q[sy + 1]);
  c[4] = static_cast<float>(q[sz]);
  c[5] = static_cast<float>(q[sz + 1]);
  c[6] = static_cast<float>(q[sz + sy]);
  c[7] = static_cast<float>(q[sz + sy + 1]);
}

struct VolumeView {
  const std::int16_t* i16 = nullptr;
  const float* f32 = nullptr;
  std::int64_t nx = 0, ny = 0, nz = 0;
  float lo = 0.0f, hi = 0.0f;

  [[nodiscard]] float voxel(std::int64_t i, std::int64_t j, std::int64_t k) const {
    i = std::clamp<std::int64_t>(i, 0, nx - 1);
    j = std::clamp<std::int64_t>(j, 0, ny - 1);
    k = std::clamp<std::int64_t>(k, 0, nz - 1);
    const std::size_t o = static_cast<std::size_t>(i + nx * (j + ny * k));
    return i16 != nullptr ? static_cast<float>(i16[o]) : f32[o];
  }
  /// Trilinear interpolation at a continuous index, on the native voxel type.
  /// Trilinear interpolation at a continuous index, on the native voxel type; with `grad`,
  /// also the analytic gradient of the trilinear interpolant (index units) from the same eight
  /// voxels, so shading costs no extra lookups.
  [[nodiscard]] float sample(float x, float y, float z, float* grad = nullptr) const {
    const float fx = x > -1.0f ? floorFast(x) : std::floor(x);
    const float fy = y > -1.0f ? floorFast(y) : std::floor(y);
    const float fz = z > -1.0f ? floorFast(z) : std::floor(z);
    const auto i = static_cast<std::int64_t>(fx);
    const auto j = static_cast<std::int64_t>(fy);
    const auto k = static_cast<std::int64_t>(fz);
    const float u = x - fx;
    const float v = y - fy;
    const float w = z - fz;
    float c[8];
    if (i >= 0 && j >= 0 && k >= 0 && i + 1 < nx && j + 1 < ny && k + 1 < nz) {
      const std::size_t o = static_cast<std::size_t>(i + nx * (j + ny * k));
      const std::size_t sy = static_cast<std::size_t>(nx);
      const std::size_t sz = static_cast<std::size_t>(nx * ny);
      const std::size_t q[8] = {o,      o + 1,      o + sy,      o + sy + 1,
                                o + sz, o + sz + 1, o + sz + sy, o + sz + sy + 1};
      if (i16 != nullptr) {
        for (int n = 0; n < 8; ++n) {
          c[n] = static_cast<float>(i16[q[n]]);
        }
      } else {
        for (int n = 0; n < 8; ++n) {
          c[n] = f32[q[n]];
        }
      }
    } else {
      for (int n = 0; n < 8; ++n) {
        c[n] = voxel(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
      }
    }
    return interpolateCell(c, u, v, w, grad);
  }
};

}  // namespace idv::importance::detail
