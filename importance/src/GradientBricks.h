// Private to importance/: each voxel's value and central-difference gradient side by side,
// built brick by brick the first time a ray shades a sample there and kept for the next
// frames (VTK keeps a normal per voxel for the whole volume; an opaque body is only ever
// shaded near its surface). A shaded sample reads one cell of (value, gx, gy, gz) instead of
// the value's cell plus six more; gradients are in value units per voxel index, and
// interpolating them trilinearly equals the central differences of the trilinear interpolant.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <type_traits>

#include "VolumeView.h"
#include "idv/core/VoxelBuffer.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace idv::importance::detail {

/// T is the volume's voxel type (int16 or float); each voxel becomes four T.
template <typename T>
class GradientBricks {
 public:
  static constexpr int kEdge = kBrick + 2;  ///< voxels 8b-1 .. 8b+8: every cell of brick b
  static constexpr std::size_t kBlock = static_cast<std::size_t>(kEdge * kEdge * kEdge) * 4;
  /// Blocks per chunk of 16 MiB: each chunk is allocated when its first brick is built, the
  /// size of memory a freed volume leaves kept for reuse (core/VoxelBuffer.h), where one pool
  /// for every brick (550 MB on LIDC-IDRI-0001) took fresh pages only.
  static constexpr std::size_t kChunkBlocks = (std::size_t{16} << 20) / (kBlock * sizeof(T));

  /// For the volume `vol` and its grid of bricks. Nothing is built, nor any page of the pool
  /// touched, until block() asks for a brick.
  GradientBricks(const VolumeView& vol, std::int64_t bx, std::int64_t by, std::int64_t bz);

  /// The table of brick (ib, jb, kb), built on first use (thread-safe: one thread builds,
  /// others wait for it). Voxel (i, j, k) sits at local (i - 8 ib + 1, ...) and holds
  /// (value, gx, gy, gz), the gradient in units of scale().
  const T* block(std::int64_t ib, std::int64_t jb, std::int64_t kb) const;

  /// Value and gradient (value units per voxel) at a continuous index, anywhere: positions
  /// outside the grid take the clamped lookups trilinear interpolation takes.
  void at(float x, float y, float z, float out[4]) const;

  /// Value and gradient in the cell whose first voxel is at local (li, lj, lk) of `blk` (each
  /// in 0 .. kEdge - 2), at weights (u, v, w).
  void lanes(const T* blk, std::int64_t li, std::int64_t lj, std::int64_t lk, float u, float v,
             float w, float out[4]) const;

  /// Gradient lanes -> value units per voxel (1/2: the lanes hold whole differences).
  [[nodiscard]] float scale() const { return scale_; }
  /// Bricks built so far.
  [[nodiscard]] std::uint64_t built() const { return built_.load(std::memory_order_relaxed); }
  /// Whether these are the bricks of `vol` on a grid of bx x by x bz bricks: the same voxels
  /// (the same buffer, size and value range).
  [[nodiscard]] bool holds(const VolumeView& vol, std::int64_t bx, std::int64_t by,
                           std::int64_t bz) const {
    return vol.i16 == vol_.i16 && vol.f32 == vol_.f32 && vol.nx == vol_.nx && vol.ny == vol_.ny &&
           vol.nz == vol_.nz && vol.lo == vol_.lo && vol.hi == vol_.hi && bx == bx_ && by == by_ &&
           bz == bz_;
  }

 private:
  void build(std::int64_t ib, std::int64_t jb, std::int64_t kb, T* out) const;

  /// The block of slot `slot`, its chunk allocated when the slot is its first.
  T* slotBlock(std::uint32_t slot) const;

  VolumeView vol_;
  std::int64_t bx_, by_, bz_;
  float scale_ = 0.5f;
  float quantise_ = 1.0f;  // difference -> stored lane (int16 volumes spanning > 32767 only)
  std::unique_ptr<std::atomic<std::uint8_t>[]> state_;  // 0 none, 1 building, 2 ready
  // Where each built brick's block sits: blocks are laid out in the order they are built, so
  // the pages a frame touches are the pages of the bricks it builds (laid out by brick index,
  // one brick in a fresh 2 MB page cleared the whole page: 17% of an orbit's time on
  // LIDC-IDRI-0001).
  std::unique_ptr<const T*[]> where_;
  mutable std::atomic<std::uint32_t> next_slot_{0};
  std::unique_ptr<VoxelBuffer<T>[]> chunks_;  // kChunkBlocks blocks each, as needed
  std::unique_ptr<std::atomic<T*>[]> chunk_;
  mutable std::mutex chunk_mutex_;
  mutable std::atomic<std::uint64_t> built_{0};
};

#if defined(__SSE2__)
/// Two voxels along x (one 16- or 32-byte load) interpolated at u: four lanes.
inline __m128 lerpPair(const std::int16_t* p, __m128 u) {
  const __m128i r = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  const __m128 a = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(r, r), 16));
  const __m128 b = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpackhi_epi16(r, r), 16));
  return _mm_add_ps(a, _mm_mul_ps(u, _mm_sub_ps(b, a)));
}
inline __m128 lerpPair(const float* p, __m128 u) {
  const __m128 a = _mm_loadu_ps(p);
  const __m128 b = _mm_loadu_ps(p + 4);
  return _mm_add_ps(a, _mm_mul_ps(u, _mm_sub_ps(b, a)));
}
#endif

/// Trilinear interpolation of the four lanes of the cell whose first voxel is q (block
/// coordinates) at weights (u, v, w): out = (value, gx, gy, gz), the gradient lanes times
/// `scale`. The value is the same float, to the bit, as interpolateCell() on the voxels.
template <typename L>
inline void interpolateLanes(const L* q, float u, float v, float w, float scale, float out[4]) {
  constexpr std::size_t edge = static_cast<std::size_t>(kBrick) + 2;
  constexpr std::size_t sy = 4 * edge;  // block row, in lanes
  constexpr std::size_t sz = sy * edge;
#if defined(__SSE2__)
  const __m128 uu = _mm_set1_ps(u);
  const __m128 x00 = lerpPair(q, uu);
  const __m128 x10 = lerpPair(q + sy, uu);
  const __m128 x01 = lerpPair(q + sz, uu);
  const __m128 x11 = lerpPair(q + sz + sy, uu);
  const __m128 vv = _mm_set1_ps(v);
  const __m128 y0 = _mm_add_ps(x00, _mm_mul_ps(vv, _mm_sub_ps(x10, x00)));
  const __m128 y1 = _mm_add_ps(x01, _mm_mul_ps(vv, _mm_sub_ps(x11, x01)));
  _mm_storeu_ps(out, _mm_add_ps(y0, _mm_mul_ps(_mm_set1_ps(w), _mm_sub_ps(y1, y0))));
#else
  const std::size_t o[8] = {0, 4, sy, sy + 4, sz, sz + 4, sz + sy, sz + sy + 4};
  for (std::size_t a = 0; a < 4; ++a) {
    float c[8];
    for (int n = 0; n < 8; ++n) {
      c[n] = static_cast<float>(q[o[n] + a]);
    }
    out[a] = interpolateCell(c, u, v, w);
  }
#endif
  out[1] *= scale;
  out[2] *= scale;
  out[3] *= scale;
}

template <typename T>
void GradientBricks<T>::at(float x, float y, float z, float out[4]) const {
  const float p[3] = {x, y, z};
  const std::int64_t nb[3] = {bx_, by_, bz_};
  std::int64_t brick[3];
  std::int64_t local[3];
  float weight[3];
  for (int a = 0; a < 3; ++a) {
    const float f = std::floor(p[a]);
    const auto i = static_cast<std::int64_t>(f);
    weight[a] = p[a] - f;
    // Brick b holds the cells whose first voxel is 8b-1 .. 8b+7 (local 0 .. 8).
    brick[a] = std::clamp<std::int64_t>(i + 1 >= 0 ? (i + 1) / kBrick : -1, 0, nb[a] - 1);
    local[a] = std::clamp<std::int64_t>(i - kBrick * brick[a] + 1, 0, kEdge - 2);
  }
  lanes(block(brick[0], brick[1], brick[2]), local[0], local[1], local[2], weight[0], weight[1],
        weight[2], out);
}

// Inline (the explicit instantiation below would otherwise keep it out of the sample loop: a
// call per shaded sample was 18% of a plain frame).
template <typename T>
inline void GradientBricks<T>::lanes(const T* blk, std::int64_t li, std::int64_t lj,
                                     std::int64_t lk, float u, float v, float w,
                                     float out[4]) const {
  interpolateLanes(blk + 4 * (li + kEdge * (lj + kEdge * lk)), u, v, w, scale_, out);
}

extern template class GradientBricks<std::int16_t>;
extern template class GradientBricks<float>;

/// The cached gradients of one volume, for whichever voxel type it has (both null unless the
/// scene shades with central differences). Copies share the bricks: they depend on the voxels
/// alone, so a renderer for another scene of the same volume takes them over (reuseGradients);
/// `owner` keeps that volume alive, and its identity tells it apart from a volume later
/// allocated at the same address.
struct VolumeGradients {
  std::shared_ptr<const GradientBricks<std::int16_t>> i16;
  std::shared_ptr<const GradientBricks<float>> f32;
  std::shared_ptr<const void> owner;

  /// Value and gradient at a continuous index (see GradientBricks::at).
  void at(float x, float y, float z, float out[4]) const {
    if (i16) {
      i16->at(x, y, z, out);
    } else {
      f32->at(x, y, z, out);
    }
  }
  [[nodiscard]] std::uint64_t built() const {
    return i16 ? i16->built() : (f32 ? f32->built() : 0);
  }
  template <typename T>
  [[nodiscard]] const GradientBricks<T>* get() const {
    if constexpr (std::is_same_v<T, std::int16_t>) {
      return i16.get();
    } else {
      return f32.get();
    }
  }
};

}  // namespace idv::importance::detail
