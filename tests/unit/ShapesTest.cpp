#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/phantoms/Shapes.h"

namespace idv::phantoms {
namespace {

std::int64_t count(const Volume<MaterialId>& v, MaterialId m) {
  std::int64_t n = 0;
  for (MaterialId x : v.voxels()) {
    n += x == m ? 1 : 0;
  }
  return n;
}

TEST(Rasterizer, SphereVolumeWithinVoxelisationError) {
  const Geometry g = Geometry::axialCentered({128, 128, 48}, {0.7, 0.7, 2.0}, -47.0);
  for (double r : {1.5, 3.0, 6.0, 15.0}) {
    const Shape s = Shape::sphere({0.3, -0.2, 0.4}, r, 1);
    const Volume<MaterialId> v = rasterize(
        g, [](auto, auto, const auto&) {}, std::span(&s, 1));
    const double voxelVolume = static_cast<double>(count(v, 1)) * g.voxelVolumeMm3();
    const double analytic = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    // Only voxels the surface passes through can be misclassified: the error is bounded by
    // the surface area times half the voxel diagonal.
    const double halfDiagonal = 0.5 * std::sqrt(0.7 * 0.7 * 2 + 2.0 * 2.0);
    EXPECT_LE(std::abs(voxelVolume - analytic), 4.0 * std::numbers::pi * r * r * halfDiagonal) << r;
    if (r >= 6.0) {
      EXPECT_NEAR(voxelVolume / analytic, 1.0, 0.05) << r;
    }
  }
}

TEST(Rasterizer, LaterShapesPaintOverEarlierOnesAndCentresDecide) {
  const Geometry g({10, 10, 1}, {1, 1, 1}, {0, 0, 0});
  const Shape shapes[] = {Shape::box({0, 0, -1}, {9, 9, 1}, 1), Shape::sphere({5, 5, 0}, 2.0, 2)};
  const Volume<MaterialId> v = rasterize(
      g,
      [](auto, auto slice, const auto&) { std::fill(slice.begin(), slice.end(), MaterialId{7}); },
      shapes);
  EXPECT_EQ(v.at(0, 0, 0), 1);
  EXPECT_EQ(v.at(5, 5, 0), 2);
  EXPECT_EQ(v.at(7, 5, 0), 2);  // centre exactly on the surface counts as inside
  EXPECT_EQ(v.at(7, 6, 0), 1);
  EXPECT_EQ(count(v, 2), 13);  // lattice points in a disc of radius 2
}

TEST(Rasterizer, TaperedCapsuleContainsItsAxisAndRespectsRadii) {
  const Shape c = Shape::capsule({0, 0, 0}, {10, 0, 0}, 3.0, 1.0, 1);
  EXPECT_TRUE(c.contains({0, 2.9, 0}));
  EXPECT_FALSE(c.contains({10, 1.1, 0}));
  EXPECT_TRUE(c.contains({5, 1.9, 0}));
  EXPECT_NEAR(c.distance({5, 5, 0}), 3.0, 1e-12);
}

TEST(Rasterizer, RefusesObliqueGrids) {
  const Mat3 d{0, 1, 0, 1, 0, 0, 0, 0, 1};
  const Geometry g({4, 4, 4}, {1, 1, 1}, {0, 0, 0}, d);
  EXPECT_THROW(rasterize(g, [](auto, auto, const auto&) {}, {}), GeometryError);
}

}  // namespace
}  // namespace idv::phantoms
