#include "idv/core/VoxelBuffer.h"

#include <sys/mman.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <new>

namespace idv {
namespace {

// Under AddressSanitizer every buffer comes from operator new, so that the sanitizer's redzones
// guard volumes of every size (it does not watch anonymous mappings).
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kMapAtLeast = SIZE_MAX;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr std::size_t kMapAtLeast = SIZE_MAX;
#else
constexpr std::size_t kMapAtLeast = std::size_t{4} << 20;  // below: operator new
#endif
#else
constexpr std::size_t kMapAtLeast = std::size_t{4} << 20;  // below: operator new
#endif
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::align_val_t kAlign{64};

std::size_t roundUp(std::size_t n, std::size_t to) {
  return (n + to - 1) / to * to;
}

/// Freed mappings kept for the next allocations that fit (keepFreedVoxels). Memory a process
/// unmaps is returned to the kernel; on this project's VM the host takes it back within about
/// two seconds, and touching fresh memory then runs at 0.7 GB/s against 15 GB/s for pages the
/// process kept (200 MB, measured). Every mapping is 2 MiB aligned and a whole number of 2 MiB
/// long, so a kept one splits into pieces that stay so.
class KeptMappings {
 public:
  static constexpr std::size_t kMaxBytes = std::size_t{1} << 30;

  /// A kept mapping of exactly `length` bytes (the best fit, split), or null.
  void* take(std::size_t length) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t best = count_;
    for (std::size_t k = 0; k < count_; ++k) {
      if (kept_[k].length >= length && (best == count_ || kept_[k].length < kept_[best].length)) {
        best = k;
      }
    }
    if (best == count_) {
      return nullptr;
    }
    Mapping& m = kept_[best];
    char* const p = m.p;
    bytes_ -= length;
    if (m.length > length) {
      m.p += length;  // the rest stays kept
      m.length -= length;
    } else {
      m = kept_[--count_];
    }
    return p;
  }

  /// Keeps [p, p + length) for reuse; false when it is not kept (the caller unmaps it).
  bool keep(char* p, std::size_t length) noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (length > kMaxBytes) {
      return false;
    }
    while (count_ > 0 && (count_ == kept_.size() || bytes_ + length > kMaxBytes)) {
      unmapLargest();  // the oldest memory is not known to be colder: the largest goes first
    }
    kept_[count_++] = {p, length};
    bytes_ += length;
    return true;
  }

  /// Unmaps kept mappings, largest first, until `length` bytes are released or none is kept:
  /// before a fresh mapping of `length`, so the resident size never grows past what it was.
  void release(std::size_t length) noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t released = 0;
    while (count_ > 0 && released < length) {
      released += unmapLargest();
    }
  }

  [[nodiscard]] std::size_t bytes() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return bytes_;
  }

 private:
  struct Mapping {
    char* p = nullptr;
    std::size_t length = 0;
  };

  std::size_t unmapLargest() noexcept {
    std::size_t largest = 0;
    for (std::size_t k = 1; k < count_; ++k) {
      if (kept_[k].length > kept_[largest].length) {
        largest = k;
      }
    }
    const Mapping m = kept_[largest];
    ::munmap(m.p, m.length);
    bytes_ -= m.length;
    kept_[largest] = kept_[--count_];
    return m.length;
  }

  std::mutex mutex_;
  std::array<Mapping, 64> kept_{};
  std::size_t count_ = 0;
  std::size_t bytes_ = 0;
};

std::atomic<bool> gKeep{false};

KeptMappings& kept() {
  static auto* const k = new KeptMappings();  // never destroyed: buffers are freed into it at exit
  return *k;
}

}  // namespace

void keepFreedVoxels(bool keep) {
  gKeep.store(keep, std::memory_order_relaxed);
  if (!keep) {
    kept().release(SIZE_MAX);
  }
}

std::size_t keptVoxelBytes() {
  return kept().bytes();
}

void* allocateVoxels(std::size_t bytes, bool& zeroed) {
  if (bytes < kMapAtLeast) {
    zeroed = false;
    return ::operator new(bytes == 0 ? 1 : bytes, kAlign);
  }
  const std::size_t length = roundUp(bytes, kHugePage);
  if (gKeep.load(std::memory_order_relaxed)) {
    if (void* p = kept().take(length)) {
      zeroed = false;  // it holds what its last owner wrote
      return p;
    }
    kept().release(length);
  }
  // Over-map by one huge page and trim, so the buffer starts on a 2 MiB boundary and every
  // whole 2 MiB of it can be a huge page.
  const std::size_t span = length + kHugePage;
  void* p = ::mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) {
    throw std::bad_alloc();
  }
  char* const mapped = static_cast<char*>(p);
  const auto base = reinterpret_cast<std::uintptr_t>(p);
  const std::size_t head = roundUp(base, kHugePage) - base;
  if (head > 0) {
    ::munmap(mapped, head);
  }
  char* const q = mapped + head;
  if (span > head + length) {
    ::munmap(q + length, span - head - length);
  }
#if defined(MADV_HUGEPAGE)
  (void)::madvise(q, length, MADV_HUGEPAGE);  // a hint: without THP the pages stay 4 KiB
#endif
  zeroed = true;
  return q;
}

void freeVoxels(void* p, std::size_t bytes) noexcept {
  if (p == nullptr) {
    return;
  }
  if (bytes < kMapAtLeast) {
    ::operator delete(p, kAlign);
    return;
  }
  const std::size_t length = roundUp(bytes, kHugePage);
  if (gKeep.load(std::memory_order_relaxed) && kept().keep(static_cast<char*>(p), length)) {
    return;
  }
  ::munmap(p, length);
}

}  // namespace idv
