// The programs' heap policy (core/MemoryPolicy.h): after it, a large block comes from the heap,
// not from its own mapping, and freeing it keeps its pages, so the next block of that size is
// the same memory, already faulted in. glibc only; sanitizer builds have their own allocator.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "idv/core/MemoryPolicy.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define IDV_OWN_ALLOCATOR 1
#endif

namespace idv {
namespace {

TEST(MemoryPolicy, LargeBlocksComeFromTheHeapAndStayForReuse) {
#if !defined(__GLIBC__) || defined(IDV_OWN_ALLOCATOR)
  GTEST_SKIP() << "not glibc's allocator: the policy changes nothing here";
#else
  constexpr std::size_t kBytes = std::size_t{96} << 20;  // above glibc's largest mmap threshold
  keepFreedMemoryForReuse();
  const struct mallinfo2 before = mallinfo2();
  void* a = std::malloc(kBytes);
  if (a == nullptr) {
    FAIL() << "no memory for a test block";
  }
  std::memset(a, 1, kBytes);
  const struct mallinfo2 held = mallinfo2();
  const auto first = reinterpret_cast<std::uintptr_t>(a);
  std::free(a);
  const struct mallinfo2 freed = mallinfo2();
  void* b = std::malloc(kBytes);
  const auto second = reinterpret_cast<std::uintptr_t>(b);
  std::free(b);
  EXPECT_EQ(held.hblkhd, before.hblkhd) << "the block was mapped on its own";
  EXPECT_GE(freed.arena, before.arena + kBytes) << "the freed block went back to the kernel";
  EXPECT_EQ(second, first);  // the same memory again
#endif
}

}  // namespace
}  // namespace idv
