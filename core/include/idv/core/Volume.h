// A 3D image of voxels of type T on a Geometry (spacing mm, origin and direction in LPS).
// Values carry the modality's units: HU for CT volumes, scanner units for MR, labels for masks.
// The buffer is x-fastest (offset = i + nx * (j + ny * k)); a Volume owns it, or views a
// buffer owned elsewhere. Copying is explicit (clone()) so large volumes are never copied by
// accident; the ITK and VTK views (core/itk, core/vtk) alias the same buffer without copying.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <span>
#include <utility>

#include "idv/core/Geometry.h"
#include "idv/core/VoxelBuffer.h"

namespace idv {

template <typename T>
class Volume {
 public:
  using value_type = T;

  Volume() = default;
  /// Allocates an owned buffer filled with `fill` (a zero fill of a kernel-zeroed buffer is
  /// skipped: its pages are touched first where the voxels are written).
  explicit Volume(const Geometry& g, T fill = T{})
      : geometry_(g), buffer_(static_cast<std::size_t>(g.voxelCount())) {
    data_ = buffer_.get();
    if (!buffer_.zeroed() || !allZeroBits(fill)) {
      std::fill_n(data_, g.voxelCount(), fill);
    }
  }
  /// A non-owning view of `data` (at least g.voxelCount() elements, outliving the view).
  static Volume view(const Geometry& g, T* data) {
    Volume v;
    v.geometry_ = g;
    v.data_ = data;
    return v;
  }

  Volume(Volume&& o) noexcept
      : geometry_(o.geometry_),
        buffer_(std::move(o.buffer_)),
        data_(std::exchange(o.data_, nullptr)) {}
  Volume& operator=(Volume&& o) noexcept {
    geometry_ = o.geometry_;
    buffer_ = std::move(o.buffer_);
    data_ = std::exchange(o.data_, nullptr);
    return *this;
  }
  Volume(const Volume&) = delete;
  Volume& operator=(const Volume&) = delete;
  ~Volume() = default;

  /// Deep copy with an owned buffer.
  [[nodiscard]] Volume clone() const {
    Volume v(geometry_);
    std::copy_n(data_, geometry_.voxelCount(), v.data_);
    return v;
  }

  [[nodiscard]] const Geometry& geometry() const { return geometry_; }
  [[nodiscard]] const Size3& size() const { return geometry_.size(); }
  [[nodiscard]] bool empty() const { return data_ == nullptr; }
  [[nodiscard]] bool ownsBuffer() const { return static_cast<bool>(buffer_); }
  [[nodiscard]] std::size_t voxelCount() const {
    return static_cast<std::size_t>(geometry_.voxelCount());
  }
  [[nodiscard]] T* data() { return data_; }
  [[nodiscard]] const T* data() const { return data_; }
  [[nodiscard]] std::span<T> voxels() { return {data_, voxelCount()}; }
  [[nodiscard]] std::span<const T> voxels() const { return {data_, voxelCount()}; }
  /// The slice k as a contiguous span of nx * ny voxels.
  [[nodiscard]] std::span<T> slice(std::int64_t k) {
    const auto n = static_cast<std::size_t>(size().x * size().y);
    return {data_ + static_cast<std::size_t>(k) * n, n};
  }
  [[nodiscard]] std::span<const T> slice(std::int64_t k) const {
    const auto n = static_cast<std::size_t>(size().x * size().y);
    return {data_ + static_cast<std::size_t>(k) * n, n};
  }

  [[nodiscard]] std::size_t offset(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>(i + size().x * (j + size().y * k));
  }
  T& at(std::int64_t i, std::int64_t j, std::int64_t k) { return data_[offset(i, j, k)]; }
  const T& at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return data_[offset(i, j, k)];
  }
  T& at(const Index3& v) { return at(v.i, v.j, v.k); }
  const T& at(const Index3& v) const { return at(v.i, v.j, v.k); }

 private:
  static bool allZeroBits(const T& v) {
    const std::array<unsigned char, sizeof(T)> zero{};
    // The bits, not the value, on purpose: -0.0F == 0 but is not what a zeroed page holds.
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
    return std::memcmp(&v, zero.data(), sizeof(T)) == 0;
  }

  Geometry geometry_;
  VoxelBuffer<T> buffer_;
  T* data_ = nullptr;
};

using CtVolume = Volume<std::int16_t>;   ///< CT in HU
using MrVolume = Volume<std::uint16_t>;  ///< MR in scanner units
using FloatVolume = Volume<float>;

}  // namespace idv
