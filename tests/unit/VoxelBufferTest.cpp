// Large voxel buffers freed under the memory policy stay mapped for the next allocations that
// fit (core/VoxelBuffer.h): the same memory comes back, split to the size asked for, not
// zeroed; an allocation nothing kept fits releases what is kept before mapping fresh memory.
// Sanitizer builds take every buffer from operator new, where nothing is kept.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "idv/core/Volume.h"
#include "idv/core/VoxelBuffer.h"

namespace idv {
namespace {

#if defined(__SANITIZE_ADDRESS__)
#define IDV_BUFFERS_FROM_NEW 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IDV_BUFFERS_FROM_NEW 1
#endif
#endif

constexpr std::size_t kMiB = std::size_t{1} << 20;

/// Turns keeping on for one test, with nothing kept before it, and off (unmapping what is kept)
/// after it.
struct Keeping {
  Keeping() {
    keepFreedVoxels(false);
    keepFreedVoxels(true);
  }
  ~Keeping() { keepFreedVoxels(false); }
  Keeping(const Keeping&) = delete;
  Keeping& operator=(const Keeping&) = delete;
};

TEST(VoxelBuffer, AFreedLargeBufferComesBackSplitAndNotZeroed) {
#if defined(IDV_BUFFERS_FROM_NEW)
  GTEST_SKIP() << "sanitizer build: every buffer comes from operator new";
#else
  const Keeping keeping;
  ASSERT_EQ(keptVoxelBytes(), 0U);
  bool zeroed = false;
  auto* a = static_cast<std::uint8_t*>(allocateVoxels(8 * kMiB, zeroed));
  EXPECT_TRUE(zeroed);  // fresh from the kernel
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % (2 * kMiB), 0U);
  std::memset(a, 7, 8 * kMiB);
  freeVoxels(a, 8 * kMiB);
  EXPECT_EQ(keptVoxelBytes(), 8 * kMiB);

  // 5 MiB rounds up to 6: the first 6 MiB of the kept mapping, holding what was written.
  auto* b = static_cast<std::uint8_t*>(allocateVoxels(5 * kMiB, zeroed));
  EXPECT_EQ(b, a);
  EXPECT_FALSE(zeroed);
  EXPECT_EQ(b[0], 7);
  EXPECT_EQ(b[5 * kMiB - 1], 7);
  EXPECT_EQ(keptVoxelBytes(), 2 * kMiB);

  // Nothing kept holds 4 MiB: the 2 kept are unmapped and fresh memory is mapped.
  auto* c = static_cast<std::uint8_t*>(allocateVoxels(4 * kMiB, zeroed));
  EXPECT_TRUE(zeroed);
  EXPECT_EQ(c[4 * kMiB - 1], 0);
  EXPECT_EQ(keptVoxelBytes(), 0U);
  freeVoxels(b, 5 * kMiB);
  freeVoxels(c, 4 * kMiB);
  EXPECT_EQ(keptVoxelBytes(), 10 * kMiB);
  keepFreedVoxels(false);
  EXPECT_EQ(keptVoxelBytes(), 0U);
#endif
}

// A volume on kept memory still holds its fill, a zero fill included.
TEST(VoxelBuffer, AVolumeOnKeptMemoryHoldsItsFill) {
  const Keeping keeping;
  const Geometry g({256, 256, 40}, {0.7, 0.7, 1.25}, {0, 0, 0});  // 10 MB of floats
  {
    const FloatVolume old(g, 3.5F);
    EXPECT_EQ(old.at(255, 255, 39), 3.5F);
  }
  const FloatVolume zero(g);
  for (const std::size_t v : {std::size_t{0}, zero.voxelCount() / 2, zero.voxelCount() - 1}) {
    EXPECT_EQ(zero.data()[v], 0.0F);
  }
}

// Freed mappings beyond 1 GiB in all are not kept: the largest kept ones are unmapped first.
TEST(VoxelBuffer, AtMostOneGibibyteIsKept) {
#if defined(IDV_BUFFERS_FROM_NEW)
  GTEST_SKIP() << "sanitizer build: every buffer comes from operator new";
#else
  const Keeping keeping;
  bool zeroed = false;
  void* a = allocateVoxels(600 * kMiB, zeroed);  // not touched: no page is faulted in
  void* b = allocateVoxels(500 * kMiB, zeroed);
  void* c = allocateVoxels(100 * kMiB, zeroed);
  freeVoxels(a, 600 * kMiB);
  freeVoxels(b, 500 * kMiB);  // 1100 MiB would be kept: the 600 go
  EXPECT_EQ(keptVoxelBytes(), 500 * kMiB);
  freeVoxels(c, 100 * kMiB);
  EXPECT_EQ(keptVoxelBytes(), 600 * kMiB);
  void* d = allocateVoxels(1200 * kMiB, zeroed);  // more than is ever kept: never kept
  EXPECT_EQ(keptVoxelBytes(), 0U);
  freeVoxels(d, 1200 * kMiB);
  EXPECT_EQ(keptVoxelBytes(), 0U);
#endif
}

}  // namespace
}  // namespace idv
