#include "GradientBricks.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <thread>
#include <type_traits>

namespace idv::importance::detail {

template <typename T>
GradientBricks<T>::GradientBricks(const VolumeView& vol, std::int64_t bx, std::int64_t by,
                                  std::int64_t bz)
    : vol_(vol), bx_(bx), by_(by), bz_(bz) {
  const auto bricks = static_cast<std::size_t>(bx * by * bz);
  state_ = std::make_unique<std::atomic<std::uint8_t>[]>(bricks);  // value-initialised: 0
  where_ = std::make_unique<const T*[]>(bricks);
  // Chunks are not filled (a brick's block is written whole when it is built); fresh ones are
  // anonymous mappings on huge pages where the kernel offers them (measured: 4 KB pages 1.17 s,
  // 2 MB pages 0.91 s for 415 MB).
  const std::size_t chunks = (bricks + kChunkBlocks - 1) / kChunkBlocks;
  chunks_ = std::make_unique<VoxelBuffer<T>[]>(chunks);
  chunk_ = std::make_unique<std::atomic<T*>[]>(chunks);
  // Whole differences of int16 voxels fit in int16 when the values span at most 32767 (CT
  // does): stored exactly. A wider span is quantised to it; float lanes are exact.
  const float range = vol.hi - vol.lo;
  if (std::is_same_v<T, std::int16_t> && range > 32767.0f) {
    quantise_ = 32767.0f / range;
  }
  scale_ = 0.5f / quantise_;
}

template <typename T>
const T* GradientBricks<T>::block(std::int64_t ib, std::int64_t jb, std::int64_t kb) const {
  assert(ib >= 0 && ib < bx_ && jb >= 0 && jb < by_ && kb >= 0 && kb < bz_);
  const auto b = static_cast<std::size_t>(ib + bx_ * (jb + by_ * kb));
  std::atomic<std::uint8_t>& s = state_[b];
  if (s.load(std::memory_order_acquire) != 2) {
    std::uint8_t expected = 0;
    if (s.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      T* out = slotBlock(next_slot_.fetch_add(1, std::memory_order_relaxed));
      build(ib, jb, kb, out);
      where_[b] = out;  // published by the release below
      s.store(2, std::memory_order_release);
      built_.fetch_add(1, std::memory_order_relaxed);
      return out;
    }
    while (s.load(std::memory_order_acquire) != 2) {
      std::this_thread::yield();  // another thread builds this brick (microseconds)
    }
  }
  return where_[b];
}

template <typename T>
T* GradientBricks<T>::slotBlock(std::uint32_t slot) const {
  const std::size_t c = slot / kChunkBlocks;
  T* base = chunk_[c].load(std::memory_order_acquire);
  if (base == nullptr) {
    const std::lock_guard<std::mutex> lock(chunk_mutex_);
    base = chunk_[c].load(std::memory_order_relaxed);
    if (base == nullptr) {
      const auto bricks = static_cast<std::size_t>(bx_ * by_ * bz_);
      const std::size_t blocks = std::min(kChunkBlocks, bricks - c * kChunkBlocks);
      chunks_[c] = VoxelBuffer<T>(blocks * kBlock);
      base = chunks_[c].get();
      chunk_[c].store(base, std::memory_order_release);
    }
  }
  return base + (slot % kChunkBlocks) * kBlock;
}

template <typename T>
void GradientBricks<T>::build(std::int64_t ib, std::int64_t jb, std::int64_t kb, T* out) const {
  const std::int64_t nx = vol_.nx, ny = vol_.ny, nz = vol_.nz;
  auto clampTo = [](std::int64_t x, std::int64_t n) {
    return std::clamp<std::int64_t>(x, 0, n - 1);
  };
  // Clamped voxel indices (and their clamped neighbours) of the block's positions per axis.
  std::int64_t ix[kEdge], ixm[kEdge], ixp[kEdge];
  std::int64_t jy[kEdge], jym[kEdge], jyp[kEdge];
  std::int64_t kz[kEdge], kzm[kEdge], kzp[kEdge];
  for (int l = 0; l < kEdge; ++l) {
    ix[l] = clampTo(ib * kBrick - 1 + l, nx);
    jy[l] = clampTo(jb * kBrick - 1 + l, ny);
    kz[l] = clampTo(kb * kBrick - 1 + l, nz);
    ixm[l] = clampTo(ix[l] - 1, nx);
    ixp[l] = clampTo(ix[l] + 1, nx);
    jym[l] = clampTo(jy[l] - 1, ny);
    jyp[l] = clampTo(jy[l] + 1, ny);
    kzm[l] = clampTo(kz[l] - 1, nz);
    kzp[l] = clampTo(kz[l] + 1, nz);
  }
  const T* data = nullptr;
  if constexpr (std::is_same_v<T, std::int16_t>) {
    data = vol_.i16;
  } else {
    data = vol_.f32;
  }
  const bool exact = quantise_ == 1.0f;
  auto lane = [&](T a, T b) -> T {  // by reference: the float lanes use no member
    if constexpr (std::is_same_v<T, std::int16_t>) {
      const int d = static_cast<int>(a) - static_cast<int>(b);
      if (exact) {
        return static_cast<std::int16_t>(d);  // |d| <= the value span <= 32767
      }
      const float q = std::clamp(static_cast<float>(d) * quantise_, -32767.0f, 32767.0f);
      return static_cast<std::int16_t>(q + (q < 0.0f ? -0.5f : 0.5f));  // rounded
    } else {
      const float d = a - b;
      return std::isfinite(d) ? d : 0.0f;  // a non-finite voxel has no direction
    }
  };
  auto row = [&](std::int64_t j, std::int64_t k) {
    return data + static_cast<std::size_t>(nx * (j + ny * k));
  };
  T* o = out;
  // Exact int16 lanes of a block whose voxels and neighbours along x lie inside the grid: the
  // row's indices are consecutive, so the loop reads the rows directly (the same numbers).
  if constexpr (std::is_same_v<T, std::int16_t>) {
    const bool interiorX = ib * kBrick - 2 >= 0 && ib * kBrick + kBrick + 1 < nx;
    if (exact && interiorX) {
      const std::int64_t x0 = ib * kBrick - 1;
      for (int lk = 0; lk < kEdge; ++lk) {
        for (int lj = 0; lj < kEdge; ++lj) {
          const T* r = row(jy[lj], kz[lk]) + x0;
          const T* rym = row(jym[lj], kz[lk]) + x0;
          const T* ryp = row(jyp[lj], kz[lk]) + x0;
          const T* rzm = row(jy[lj], kzm[lk]) + x0;
          const T* rzp = row(jy[lj], kzp[lk]) + x0;
          for (int li = 0; li < kEdge; ++li) {
            o[0] = r[li];
            o[1] = static_cast<T>(r[li + 1] - r[li - 1]);
            o[2] = static_cast<T>(ryp[li] - rym[li]);
            o[3] = static_cast<T>(rzp[li] - rzm[li]);
            o += 4;
          }
        }
      }
      return;
    }
  }
  for (int lk = 0; lk < kEdge; ++lk) {
    for (int lj = 0; lj < kEdge; ++lj) {
      const T* r = row(jy[lj], kz[lk]);
      const T* rym = row(jym[lj], kz[lk]);
      const T* ryp = row(jyp[lj], kz[lk]);
      const T* rzm = row(jy[lj], kzm[lk]);
      const T* rzp = row(jy[lj], kzp[lk]);
      for (int li = 0; li < kEdge; ++li) {
        const std::int64_t i = ix[li];
        o[0] = r[i];
        o[1] = lane(r[ixp[li]], r[ixm[li]]);
        o[2] = lane(ryp[i], rym[i]);
        o[3] = lane(rzp[i], rzm[i]);
        o += 4;
      }
    }
  }
}

template class GradientBricks<std::int16_t>;
template class GradientBricks<float>;

}  // namespace idv::importance::detail
