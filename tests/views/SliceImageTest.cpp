// Slice pictures: the resliced values equal the volume at each pixel's LPS point (a linear
// field, which trilinear interpolation reproduces exactly) on an oblique anisotropic grid;
// window presets and percentiles; label overlays.
#include <gtest/gtest.h>

#include <cmath>

#include "idv/views/SliceImage.h"

namespace idv::views {
namespace {

Geometry oblique() {
  const double a = 20.0 * 3.14159265358979323846 / 180.0;
  const Mat3 r{std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0};
  return {{64, 48, 20}, {0.8, 1.1, 2.5}, {-20.0, -15.0, -25.0}, r};
}

TEST(SliceImage, ResliceFollowsLpsOnAnObliqueGrid) {
  const Geometry g = oblique();
  Volume<float> v(g);
  const auto field = [](const Vec3& p) { return 2.0 * p[0] - 1.0 * p[1] + 3.0 * p[2] + 100.0; };
  for (std::int64_t k = 0; k < 20; ++k)
    for (std::int64_t j = 0; j < 48; ++j)
      for (std::int64_t i = 0; i < 64; ++i)
        v.at(i, j, k) = static_cast<float>(field(g.indexToLps(Index3{i, j, k})));
  const SliceCursor c(g);
  for (const SliceOrientation o :
       {SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal}) {
    const SliceFrame f = c.frame(o, 0.7);
    const std::vector<float> values = resliceValues(v, f, -9999.0F);
    ASSERT_EQ(values.size(),
              static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height));
    int inside = 0;
    for (int y = 0; y < f.height; y += 3) {
      for (int x = 0; x < f.width; x += 3) {
        const Vec3 p = SliceCursor::pixelToLps(f, x, y);
        const Vec3 ijk = g.lpsToIndex(p);
        const bool in = ijk[0] >= 0 && ijk[1] >= 0 && ijk[2] >= 0 && ijk[0] <= 63 && ijk[1] <= 47 &&
                        ijk[2] <= 19;
        const float got = values[static_cast<std::size_t>(x + f.width * y)];
        if (in && got != -9999.0F) {
          ++inside;
          EXPECT_NEAR(got, field(p), 1e-2)
              << "view " << static_cast<int>(o) << " pixel " << x << "," << y;
        }
      }
    }
    EXPECT_GT(inside, 50);
  }
}

TEST(SliceImage, WindowPresetsPercentilesAndOverlay) {
  const auto p = ctWindowPresets();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "Lung");
  EXPECT_DOUBLE_EQ(p[0].width, 1500.0);
  EXPECT_DOUBLE_EQ(p[0].center, -600.0);
  EXPECT_DOUBLE_EQ(p[2].center, 400.0);
  // Lung window: -1350 HU and below black, 150 and above white, -600 mid grey.
  const auto rgb = paintSlice({-2000.0F, -600.0F, 500.0F, std::nanf("")}, p[0]);
  EXPECT_EQ(rgb[0], 0);
  EXPECT_EQ(rgb[3], 128);
  EXPECT_EQ(rgb[6], 255);
  EXPECT_EQ(rgb[9], 0);  // NaN paints black, never garbage
  Volume<float> mr(Geometry({10, 10, 1}, {1, 1, 1}, {0, 0, 0}));
  for (std::size_t i = 0; i < 100; ++i) {
    mr.data()[i] = static_cast<float>(i);  // 1..99 non-zero
  }
  const WindowLevel w = percentileWindow(mr, 0.0, 100.0);
  EXPECT_NEAR(w.center - 0.5 * w.width, 1.0, 1e-9);
  EXPECT_NEAR(w.center + 0.5 * w.width, 99.0, 1e-9);
  LabelVolume info(Geometry({1, 1, 1}, {1, 1, 1}, {0, 0, 0}));
  info.setLabel({3, "nodule", {0, 255, 0}});
  const std::vector<std::uint16_t> labels{0, 3};
  const auto o = paintSlice({-600.0F, -600.0F}, p[0], &labels, &info, 0.5);
  EXPECT_EQ(o[3 + 1],
            static_cast<std::uint8_t>(std::lround(0.5 * 127.5 + 0.5 * 255)));  // green channel
  EXPECT_EQ(o[1], 128);
}

}  // namespace
}  // namespace idv::views
