// The linked cursor without widgets: a click at a pixel of one view gives the right LPS point
// and slice indices in the others, for an anisotropic axis-aligned grid and an oblique one.
#include <gtest/gtest.h>

#include <cmath>

#include "idv/views/SliceCursor.h"

namespace idv::views {
namespace {

Geometry anisotropic() {
  return {{512, 512, 100}, {0.7, 0.7, 2.0}, {-179.0, -179.0, -300.0}};
}

Geometry oblique() {
  const double a = 20.0 * 3.14159265358979323846 / 180.0;
  const Mat3 r{std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0};
  return {{128, 96, 40}, {0.8, 1.1, 2.5}, {-40.0, -30.0, -50.0}, r};
}

TEST(SliceCursor, ClickInAxialMovesCoronalAndSagittalOnAnisotropicGrid) {
  SliceCursor c(anisotropic());
  const SliceFrame ax = c.frame(SliceOrientation::Axial, 0.7);
  const double z = c.position()[2];
  const Vec3 target{-50.3, 20.1, z};
  const auto px = SliceCursor::lpsToPixel(ax, target);
  c.click(ax, px[0], px[1]);
  EXPECT_NEAR(c.position()[0], -50.3, 1e-9);
  EXPECT_NEAR(c.position()[1], 20.1, 1e-9);
  EXPECT_DOUBLE_EQ(c.position()[2], z);  // the clicked view keeps its slice
  EXPECT_NEAR(c.slicePositionMm(SliceOrientation::Coronal), 20.1, 1e-9);
  EXPECT_NEAR(c.slicePositionMm(SliceOrientation::Sagittal), -50.3, 1e-9);
  const Vec3 ijk = anisotropic().lpsToIndex(c.position());
  const Index3 v = c.voxel();
  EXPECT_EQ(v.i, std::lround(ijk[0]));
  EXPECT_EQ(v.j, std::lround(ijk[1]));
  EXPECT_EQ(v.k, std::lround(ijk[2]));
  // Radiological convention: the patient's right (-x) on the screen's left, anterior (-y) up.
  EXPECT_LT(SliceCursor::lpsToPixel(ax, {-100, 0, z})[0],
            SliceCursor::lpsToPixel(ax, {100, 0, z})[0]);
  EXPECT_LT(SliceCursor::lpsToPixel(ax, {0, -100, z})[1],
            SliceCursor::lpsToPixel(ax, {0, 100, z})[1]);
}

TEST(SliceCursor, ClickInCoronalOnAnObliqueGridRoundTrips) {
  const Geometry g = oblique();
  SliceCursor c(g);
  const SliceFrame co = c.frame(SliceOrientation::Coronal, 0.5);
  // The frame covers the whole volume: every corner projects inside the image.
  for (int k = 0; k < 8; ++k) {
    const Vec3 ijk{(k & 1) ? 127.0 : 0.0, (k & 2) ? 95.0 : 0.0, (k & 4) ? 39.0 : 0.0};
    const auto p = SliceCursor::lpsToPixel(co, g.indexToLps(ijk));
    EXPECT_GE(p[0], -1e-9);
    EXPECT_GE(p[1], -1e-9);
    EXPECT_LE(p[0], co.width - 1 + 1e-9);
    EXPECT_LE(p[1], co.height - 1 + 1e-9);
  }
  const double y = c.position()[1];
  c.click(co, 0.5 * co.width, 0.25 * co.height);
  const Vec3 expect = SliceCursor::pixelToLps(co, 0.5 * co.width, 0.25 * co.height);
  EXPECT_NEAR(c.position()[0], expect[0], 1e-9);
  EXPECT_NEAR(c.position()[2], expect[2], 1e-9);
  EXPECT_DOUBLE_EQ(c.position()[1], y);
  // Superior up: a smaller v is more superior.
  EXPECT_GT(c.position()[2], SliceCursor::pixelToLps(co, 0.0, 0.75 * co.height)[2]);
  // The axial and sagittal views now show the clicked point's z and x; its voxel is the
  // nearest index of the clicked LPS point on the oblique grid.
  EXPECT_NEAR(c.slicePositionMm(SliceOrientation::Axial), expect[2], 1e-9);
  EXPECT_NEAR(c.slicePositionMm(SliceOrientation::Sagittal), expect[0], 1e-9);
  const Vec3 ijk = g.lpsToIndex(c.position());
  EXPECT_EQ(c.voxel().k, std::lround(ijk[2]));
  // Round trip of the cursor through the sagittal view.
  const SliceFrame sa = c.frame(SliceOrientation::Sagittal, 0.5);
  const auto uv = SliceCursor::lpsToPixel(sa, c.position());
  const Vec3 back = SliceCursor::pixelToLps(sa, uv[0], uv[1]);
  EXPECT_NEAR(norm(back - c.position()), 0.0, 1e-9);
}

TEST(SliceCursor, ScrollingStepsBySpacingAndStopsAtTheVolume) {
  SliceCursor c(anisotropic());
  const double z = c.position()[2];
  c.scroll(SliceOrientation::Axial, 1);
  EXPECT_NEAR(c.position()[2], z + 2.0, 1e-9);
  c.scroll(SliceOrientation::Coronal, -3);
  EXPECT_NEAR(c.sliceStepMm(SliceOrientation::Coronal), 0.7, 1e-12);
  c.scroll(SliceOrientation::Axial, 10000);
  EXPECT_NEAR(c.position()[2], -300.0 + 99 * 2.0, 1e-9);  // the last slice
  c.setPosition({std::nan(""), 1e9, -1e9});               // NaN ignored, the rest clamped
  EXPECT_NEAR(c.position()[1], -179.0 + 511 * 0.7, 1e-9);
  EXPECT_NEAR(c.position()[2], -300.0, 1e-9);
  EXPECT_TRUE(std::isfinite(c.position()[0]));
}

TEST(SliceCursor, OrientationLabels) {
  const auto a = SliceCursor::labels(SliceOrientation::Axial);
  EXPECT_EQ(a.left + a.right + a.top + a.bottom, "RLAP");
  const auto c = SliceCursor::labels(SliceOrientation::Coronal);
  EXPECT_EQ(c.left + c.right + c.top + c.bottom, "RLSI");
  const auto s = SliceCursor::labels(SliceOrientation::Sagittal);
  EXPECT_EQ(s.left + s.right + s.top + s.bottom, "APSI");
}

}  // namespace
}  // namespace idv::views
