// Long and short axis of digitised regions with known diameters: discs, rotated ellipses on
// anisotropic and oblique grids, a single voxel, an empty region.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "idv/core/RegionAxes.h"

namespace idv {
namespace {

/// Voxels of an elliptic cylinder (semi-axes a along direction `angle` in the slice plane and b
/// across it, mm) centred at voxel (cx, cy), on slices k0..k1; slice k0 + 1 is `grow` x larger.
std::vector<Index3> ellipse(const Geometry& g, double a, double b, double angle, double cx,
                            double cy, std::int64_t k0, std::int64_t k1, double grow = 1.0) {
  std::vector<Index3> out;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  for (std::int64_t k = k0; k <= k1; ++k) {
    const double f = k == k0 + 1 ? grow : 1.0;
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        const double x = (static_cast<double>(i) - cx) * g.spacing()[0];
        const double y = (static_cast<double>(j) - cy) * g.spacing()[1];
        const double u = c * x + s * y;
        const double v = -s * x + c * y;
        if ((u * u) / (a * a * f * f) + (v * v) / (b * b * f * f) <= 1.0) {
          out.push_back({i, j, k});
        }
      }
    }
  }
  return out;
}

TEST(RegionAxes, DiscOfTwentyMillimetresMeasuresTwentyBothWays) {
  const Geometry g({80, 80, 5}, {0.5, 0.5, 2.5}, {0, 0, 0});
  const PlanarAxes axes = planarAxes(g, ellipse(g, 10.0, 10.0, 0.0, 40, 40, 1, 3));
  EXPECT_NEAR(axes.long_axis.length_mm, 20.0, 0.5);
  EXPECT_NEAR(axes.short_axis.length_mm, 20.0, 0.6);
  EXPECT_NEAR(axes.meanDiameterMm(), 20.0, 0.5);
  // Endpoints lie on the rim: 10 mm from the centre, edge to edge.
  const Vec3 centre = g.indexToLps(Index3{40, 40, axes.slice});
  EXPECT_NEAR(norm(axes.long_axis.from_lps - centre), 10.0, 0.5);
  EXPECT_NEAR(norm(axes.long_axis.to_lps - centre), 10.0, 0.5);
}

TEST(RegionAxes, RotatedEllipseOnAnAnisotropicGridGivesItsAxesAndTheirDirections) {
  const Geometry g({120, 90, 6}, {0.6, 0.9, 3.0}, {-30, 10, -100});
  const double angle = 30.0 * std::numbers::pi / 180.0;
  // Slice 2 is the largest (1.2 x): 2 * 15 * 1.2 = 36 by 2 * 7 * 1.2 = 16.8 mm.
  const PlanarAxes axes = planarAxes(g, ellipse(g, 15.0, 7.0, angle, 60, 45, 1, 4, 1.2));
  EXPECT_EQ(axes.slice, 2);
  EXPECT_NEAR(axes.long_axis.length_mm, 36.0, 0.9);
  EXPECT_NEAR(axes.short_axis.length_mm, 16.8, 0.9);
  const Vec3 du = axes.long_axis.to_lps - axes.long_axis.from_lps;
  const Vec3 dv = axes.short_axis.to_lps - axes.short_axis.from_lps;
  const double longAngle = std::atan2(du[1], du[0]);
  EXPECT_NEAR(std::abs(std::sin(longAngle - angle)), 0.0, 0.05);
  EXPECT_NEAR(dot(du, dv) / (norm(du) * norm(dv)), 0.0, 1e-9);  // perpendicular
  EXPECT_NEAR(norm(du), axes.long_axis.length_mm, 1e-9);
  EXPECT_NEAR(norm(dv), axes.short_axis.length_mm, 1e-9);
  // Both lie in the slice measured.
  EXPECT_NEAR(g.lpsToIndex(axes.long_axis.from_lps)[2], 2.0, 1e-9);
  EXPECT_NEAR(g.lpsToIndex(axes.short_axis.to_lps)[2], 2.0, 1e-9);
}

TEST(RegionAxes, ObliqueGridMeasuresInItsOwnSlices) {
  const double t = 25.0 * std::numbers::pi / 180.0;
  const Mat3 d{std::cos(t), 0.0, std::sin(t), 0.0, 1.0, 0.0, -std::sin(t), 0.0, std::cos(t)};
  const Geometry g({60, 60, 3}, {0.7, 0.7, 1.25}, {5, 5, 5}, d);
  const PlanarAxes axes = planarAxes(g, ellipse(g, 8.0, 5.0, 0.0, 30, 30, 0, 2));
  EXPECT_NEAR(axes.long_axis.length_mm, 16.0, 0.7);
  EXPECT_NEAR(axes.short_axis.length_mm, 10.0, 0.7);
  const Vec3 du = axes.long_axis.to_lps - axes.long_axis.from_lps;
  EXPECT_NEAR(dot(du, g.sliceNormal()), 0.0, 1e-9);
}

TEST(RegionAxes, OneVoxelMeasuresOneVoxelAndNothingMeasuresNothing) {
  const Geometry g({10, 10, 10}, {0.8, 0.6, 2.0}, {0, 0, 0});
  const PlanarAxes one = planarAxes(g, {{4, 5, 6}});
  EXPECT_EQ(one.slice, 6);
  EXPECT_NEAR(one.long_axis.length_mm, 0.8, 1e-12);   // along the row axis
  EXPECT_NEAR(one.short_axis.length_mm, 0.6, 1e-12);  // across it
  EXPECT_TRUE(std::isfinite(one.meanDiameterMm()));
  const PlanarAxes none = planarAxes(g, {});
  EXPECT_EQ(none.slice, -1);
  EXPECT_EQ(none.long_axis.length_mm, 0.0);
  EXPECT_EQ(none.short_axis.length_mm, 0.0);
}

TEST(RegionAxes, VoxelWidthIsTheSpacingAlongAnAxisAndInBetweenOnADiagonal) {
  const Geometry g({4, 4, 4}, {0.5, 1.0, 2.0}, {0, 0, 0});
  EXPECT_DOUBLE_EQ(voxelWidthAlong(g, {1, 0, 0}), 0.5);
  EXPECT_DOUBLE_EQ(voxelWidthAlong(g, {0, 0, 1}), 2.0);
  const double r = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(voxelWidthAlong(g, {r, r, 0}), std::sqrt(0.125 + 0.5), 1e-12);
}

}  // namespace
}  // namespace idv
