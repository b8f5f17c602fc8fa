// Measurement lines without widgets: a nodule's axes show on the slice they were measured on
// only, a click near an endpoint grabs the nearest one, and a dragged endpoint moves within its
// plane to the pixel, on an anisotropic grid and on an oblique one.
#include <gtest/gtest.h>

#include <cmath>

#include "idv/views/MeasureLines.h"

namespace idv::views {
namespace {

Geometry anisotropic() {
  return {{512, 512, 100}, {0.7, 0.7, 2.0}, {-179.0, -179.0, -300.0}};
}

TEST(MeasureLines, ShowOnTheirSliceOnlyAndTheNearestEndpointIsGrabbed) {
  SliceCursor c(anisotropic());
  c.setPosition({10.0, 20.0, -200.0});
  const SliceFrame ax = c.frame(SliceOrientation::Axial, 0.7);
  const double tolerance = 0.5 * c.sliceStepMm(SliceOrientation::Axial);  // 1 mm
  EXPECT_DOUBLE_EQ(tolerance, 1.0);
  std::vector<MeasureLine> lines{{{0.0, 20.0, -200.0}, {14.0, 20.0, -200.0}, {255, 220, 0}, "long"},
                                 {{7.0, 15.0, -200.0}, {7.0, 25.0, -200.0}, {0, 220, 255}, "short"},
                                 {{0.0, 0.0, -204.0}, {10.0, 0.0, -204.0}, {255, 0, 0}, "other"}};
  EXPECT_NEAR(distanceFromPlane(ax, lines[2].from_lps), -4.0 * dot(Vec3{0, 0, 1}, ax.normal), 1e-9);
  EXPECT_TRUE(inPlane(ax, lines[0], tolerance));
  EXPECT_TRUE(inPlane(ax, lines[1], tolerance));
  EXPECT_FALSE(inPlane(ax, lines[2], tolerance)) << "two slices away";
  // A line with one end off the slice is not shown either.
  MeasureLine tilted = lines[0];
  tilted.to_lps[2] = -201.5;
  EXPECT_FALSE(inPlane(ax, tilted, tolerance));

  // 3 px from the long axis' far end, 9 px from the short axis' nearest end: the long axis.
  const auto end = SliceCursor::lpsToPixel(ax, lines[0].to_lps);
  const auto hit = pickEndpoint(ax, lines, end[0] + 3.0, end[1], 6.0, tolerance);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->line, 0U);
  EXPECT_TRUE(hit->to_end);
  EXPECT_FALSE(pickEndpoint(ax, lines, end[0] + 7.0, end[1], 6.0, tolerance).has_value());
  // The off-slice line's endpoint is not grabbed even when the click is on it.
  const auto off = SliceCursor::lpsToPixel(ax, lines[2].from_lps);
  EXPECT_FALSE(pickEndpoint(ax, lines, off[0], off[1], 6.0, tolerance).has_value());

  // Dragged 10 px to the right on screen: 7 mm towards the patient's left (+x), same slice.
  MeasureLine edited = lines[0];
  moveEndpoint(ax, edited, true, end[0] + 10.0, end[1]);
  EXPECT_NEAR(edited.to_lps[0], 14.0 + 7.0, 1e-9);
  EXPECT_NEAR(edited.to_lps[1], 20.0, 1e-9);
  EXPECT_NEAR(edited.to_lps[2], -200.0, 1e-9);
  EXPECT_EQ(edited.from_lps, lines[0].from_lps);
  EXPECT_NEAR(norm(edited.to_lps - edited.from_lps), 21.0, 1e-9);
}

TEST(MeasureLines, ADraggedEndpointKeepsItsOffsetFromAnObliquePlane) {
  const double a = 20.0 * 3.14159265358979323846 / 180.0;
  const Mat3 r{std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0};
  SliceCursor c(Geometry{{128, 96, 40}, {0.8, 1.1, 2.5}, {-40.0, -30.0, -50.0}, r});
  const SliceFrame sag = c.frame(SliceOrientation::Sagittal, 0.8);
  // Endpoint 0.4 mm off the sagittal plane (within half of its 0.8 mm step).
  const Vec3 p0 = SliceCursor::pixelToLps(sag, 20.0, 30.0) + 0.4 * sag.normal;
  const Vec3 p1 = SliceCursor::pixelToLps(sag, 40.0, 30.0) + 0.4 * sag.normal;
  MeasureLine l{p0, p1, {255, 220, 0}, "long"};
  moveEndpoint(sag, l, false, 25.0, 35.0);
  EXPECT_NEAR(distanceFromPlane(sag, l.from_lps), 0.4, 1e-9);
  const auto px = SliceCursor::lpsToPixel(sag, l.from_lps);
  EXPECT_NEAR(px[0], 25.0, 1e-9);
  EXPECT_NEAR(px[1], 35.0, 1e-9);
  EXPECT_EQ(l.to_lps, p1);
}

}  // namespace
}  // namespace idv::views
