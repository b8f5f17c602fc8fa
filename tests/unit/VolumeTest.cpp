#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/core/Volume4D.h"

namespace idv {
namespace {

const Geometry kGrid({4, 3, 2}, {0.5, 0.5, 2.0}, {10, 20, 30});

TEST(Volume, OffsetIsXFastest) {
  CtVolume v(kGrid, -1000);
  v.at(1, 2, 1) = 40;
  EXPECT_EQ(v.offset(1, 2, 1), 1u + 4u * (2u + 3u * 1u));
  EXPECT_EQ(v.data()[v.offset(1, 2, 1)], 40);
  EXPECT_EQ(v.slice(1)[1 + 4 * 2], 40);
  EXPECT_EQ(v.voxelCount(), 24u);
  EXPECT_TRUE(v.ownsBuffer());
}

// A large volume's buffer is a kernel-zeroed mapping whose zero fill is skipped; any other fill
// (including -0.0, whose bits are not zero) is still written, small and large buffers alike.
TEST(Volume, LargeAndSmallBuffersHoldTheirFill) {
  const Geometry large({512, 512, 9}, {0.7, 0.7, 1.25}, {0, 0, 0});  // 9.4 MB of floats
  for (const Geometry& g : {kGrid, large}) {
    const FloatVolume zero(g);
    const FloatVolume minusZero(g, -0.0F);
    const Volume<std::int16_t> air(g, -1024);
    for (const std::size_t v : {std::size_t{0}, zero.voxelCount() / 2, zero.voxelCount() - 1}) {
      EXPECT_EQ(zero.data()[v], 0.0F);
      EXPECT_FALSE(std::signbit(zero.data()[v]));
      EXPECT_TRUE(std::signbit(minusZero.data()[v]));
      EXPECT_EQ(air.data()[v], -1024);
    }
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(zero.data()) % 64, 0U);
  }
  // Written through, cloned, moved: the values stay and the moved-from volume is empty.
  FloatVolume a(large, 3.0F);
  a.at(511, 511, 8) = -7.5F;
  FloatVolume b = a.clone();
  EXPECT_EQ(b.at(511, 511, 8), -7.5F);
  EXPECT_EQ(b.at(0, 0, 0), 3.0F);
  FloatVolume c = std::move(b);
  EXPECT_TRUE(b.empty());  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  EXPECT_EQ(c.at(511, 511, 8), -7.5F);
  EXPECT_TRUE(c.ownsBuffer());
}

TEST(Volume, ViewAliasesForeignBufferWithoutOwning) {
  std::vector<float> buffer(24, 1.5f);
  {
    FloatVolume view = FloatVolume::view(kGrid, buffer.data());
    EXPECT_FALSE(view.ownsBuffer());
    view.at(3, 2, 1) = 7.0f;
  }
  EXPECT_EQ(buffer[23], 7.0f);  // the view wrote through and freed nothing
}

TEST(Volume, CloneIsDeepAndMoveLeavesSourceEmpty) {
  CtVolume a(kGrid, 5);
  CtVolume b = a.clone();
  b.at(0, 0, 0) = 9;
  EXPECT_EQ(a.at(0, 0, 0), 5);
  CtVolume c = std::move(a);
  EXPECT_TRUE(a.empty());  // NOLINT(bugprone-use-after-move): checking the moved-from state
  EXPECT_EQ(c.at(0, 0, 0), 5);
}

TEST(LabelVolume, CountsVolumeAndCentroid) {
  LabelVolume l(kGrid);
  l.voxels().at(1, 1, 0) = 3;
  l.voxels().at(3, 1, 0) = 3;
  l.setLabel({3, "nodule", {255, 0, 0}});
  l.setLabel({1, "lung", {0, 0, 255}});
  l.setLabel({3, "nodule A", {255, 0, 0}});
  EXPECT_EQ(l.countVoxels(3), 2);
  EXPECT_DOUBLE_EQ(l.volumeMm3(3), 2 * 0.5 * 0.5 * 2.0);
  ASSERT_EQ(l.labels().size(), 2u);
  EXPECT_EQ(l.labels().front().id, 1);
  EXPECT_EQ(l.label(3)->name, "nodule A");
  const auto c = l.centroidLps(3);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ((*c)[0], 10 + 2 * 0.5);
  EXPECT_DOUBLE_EQ((*c)[1], 20 + 1 * 0.5);
  EXPECT_FALSE(l.centroidLps(7).has_value());
}

TEST(Volume4D, SortsPhasesByTimeAndRejectsOtherGrids) {
  Volume4D<std::uint16_t> dce;
  dce.addPhase(150.0, Volume<std::uint16_t>(kGrid, 3));
  dce.addPhase(0.0, Volume<std::uint16_t>(kGrid, 1));
  dce.addPhase(75.0, Volume<std::uint16_t>(kGrid, 2));
  EXPECT_EQ(dce.times(), (std::vector<double>{0.0, 75.0, 150.0}));
  EXPECT_EQ(dce.phase(1).volume.at(0, 0, 0), 2);
  EXPECT_THROW(dce.addPhase(200.0, Volume<std::uint16_t>(kGrid.withSize({4, 3, 3}), 0)),
               GeometryError);
  EXPECT_EQ(dce.phaseCount(), 3u);
}

}  // namespace
}  // namespace idv
