// The owned storage behind a Volume: large buffers (4 MiB and up) are anonymous mappings,
// zero-filled by the kernel and backed by 2 MiB pages where the kernel offers them, so a fresh
// volume costs one page fault per 2 MiB instead of per 4 KiB plus a zero fill (on this VM a
// detection run spent a quarter of its time there). Small buffers come from operator new.
#pragma once

#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>

namespace idv {

/// `bytes` of storage aligned to at least 64 bytes; `zeroed` says whether it already reads 0.
/// Throws std::bad_alloc when there is no memory.
void* allocateVoxels(std::size_t bytes, bool& zeroed);
/// Frees what allocateVoxels(bytes, ...) returned.
void freeVoxels(void* p, std::size_t bytes) noexcept;
/// Whether freed large buffers stay mapped (up to 1 GiB) for the next large allocations that
/// fit, which then report zeroed = false; off by default, on under the programs' memory policy
/// (core/MemoryPolicy.h). Turning it off unmaps what is kept.
void keepFreedVoxels(bool keep);
/// Bytes of freed large buffers kept for reuse.
[[nodiscard]] std::size_t keptVoxelBytes();

/// An owned, uninitialised (or kernel-zeroed) array of n trivially copyable voxels.
template <typename T>
class VoxelBuffer {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "voxels are plain values");

 public:
  VoxelBuffer() = default;
  explicit VoxelBuffer(std::size_t n) {
    bool zeroed = false;
    const std::size_t bytes = n * sizeof(T);
    data_.reset(static_cast<T*>(allocateVoxels(bytes, zeroed)));
    data_.get_deleter().bytes = bytes;
    zeroed_ = zeroed;
    size_ = n;
  }
  VoxelBuffer(VoxelBuffer&& o) noexcept
      : data_(std::move(o.data_)),
        size_(std::exchange(o.size_, 0)),
        zeroed_(std::exchange(o.zeroed_, false)) {}
  VoxelBuffer& operator=(VoxelBuffer&& o) noexcept {
    data_ = std::move(o.data_);
    size_ = std::exchange(o.size_, 0);
    zeroed_ = std::exchange(o.zeroed_, false);
    return *this;
  }
  VoxelBuffer(const VoxelBuffer&) = delete;
  VoxelBuffer& operator=(const VoxelBuffer&) = delete;
  ~VoxelBuffer() = default;

  [[nodiscard]] T* get() const { return data_.get(); }
  [[nodiscard]] std::size_t size() const { return size_; }
  /// True while nothing has been written since the kernel zero-filled it (as the caller knows).
  [[nodiscard]] bool zeroed() const { return zeroed_; }
  explicit operator bool() const { return data_ != nullptr; }

 private:
  struct Deleter {
    std::size_t bytes = 0;
    void operator()(T* p) const noexcept { freeVoxels(p, bytes); }
  };
  std::unique_ptr<T, Deleter> data_;
  std::size_t size_ = 0;
  bool zeroed_ = false;
};

}  // namespace idv
