#include "idv/core/VoxelBuffer.h"

#include <sys/mman.h>

#include <cstdint>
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

}  // namespace

void* allocateVoxels(std::size_t bytes, bool& zeroed) {
  if (bytes < kMapAtLeast) {
    zeroed = false;
    return ::operator new(bytes == 0 ? 1 : bytes, kAlign);
  }
  // Over-map by one huge page and trim, so the buffer starts on a 2 MiB boundary and every
  // whole 2 MiB of it can be a huge page.
  const std::size_t length = roundUp(bytes, kHugePage);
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
  ::munmap(p, roundUp(bytes, kHugePage));
}

}  // namespace idv
