#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/core/Geometry.h"

namespace idv {
namespace {

/// Rotation about a unit axis by `angle` radians, as a direction matrix.
Mat3 rotation(Vec3 axis, double angle) {
  axis = normalized(axis);
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double t = 1.0 - c;
  const double x = axis[0];
  const double y = axis[1];
  const double z = axis[2];
  return {t * x * x + c,     t * x * y - s * z, t * x * z + s * y, t * x * y + s * z, t * y * y + c,
          t * y * z - s * x, t * x * z - s * y, t * y * z + s * x, t * z * z + c};
}

TEST(Geometry, IndexToLpsFollowsDicomConvention) {
  // Axial: i runs to patient left (+x), j to posterior (+y), k along the slice normal.
  const Geometry g({10, 20, 5}, {0.7, 0.8, 2.5}, {-100.0, -50.0, 20.0});
  const Vec3 p = g.indexToLps(Vec3{2.0, 3.0, 4.0});
  EXPECT_NEAR(p[0], -100.0 + 2 * 0.7, 1e-12);
  EXPECT_NEAR(p[1], -50.0 + 3 * 0.8, 1e-12);
  EXPECT_NEAR(p[2], 20.0 + 4 * 2.5, 1e-12);
}

TEST(Geometry, RoundTripWithObliqueDirectionAndAnisotropicSpacing) {
  const Mat3 d = rotation({0.3, -0.5, 0.8}, 0.61);
  const Geometry g({512, 512, 133}, {0.703125, 0.703125, 2.5}, {-180.2, -170.9, -340.0}, d);
  double worst = 0.0;
  for (double i : {0.0, 17.25, 255.5, 511.0}) {
    for (double j : {0.0, 3.75, 400.0}) {
      for (double k : {0.0, 66.5, 132.0}) {
        const Vec3 ijk{i, j, k};
        const Vec3 back = g.lpsToIndex(g.indexToLps(ijk));
        worst = std::max(worst, norm(back - ijk));
      }
    }
  }
  EXPECT_LT(worst, 1e-9);
  // The physical step along k equals the slice spacing along the slice normal.
  const Vec3 step = g.indexToLps(Vec3{0, 0, 1}) - g.indexToLps(Vec3{0, 0, 0});
  EXPECT_NEAR(norm(step), 2.5, 1e-12);
  EXPECT_NEAR(dot(normalized(step), g.sliceNormal()), 1.0, 1e-12);
}

TEST(Geometry, RejectsZeroNegativeAndNanSpacing) {
  EXPECT_THROW(Geometry({4, 4, 4}, {0.0, 1.0, 1.0}, {0, 0, 0}), GeometryError);
  EXPECT_THROW(Geometry({4, 4, 4}, {1.0, -1.0, 1.0}, {0, 0, 0}), GeometryError);
  EXPECT_THROW(Geometry({4, 4, 4}, {1.0, 1.0, std::numeric_limits<double>::quiet_NaN()}, {0, 0, 0}),
               GeometryError);
}

TEST(Geometry, RejectsNonOrthonormalDirectionAndEmptyGrid) {
  const Mat3 skewed{1, 0.2, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_THROW(Geometry({4, 4, 4}, {1, 1, 1}, {0, 0, 0}, skewed), GeometryError);
  const Mat3 nanDir{std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_THROW(Geometry({4, 4, 4}, {1, 1, 1}, {0, 0, 0}, nanDir), GeometryError);
  EXPECT_THROW(Geometry({0, 4, 4}, {1, 1, 1}, {0, 0, 0}), GeometryError);
}

TEST(Geometry, NearestVoxelAndContainment) {
  const Geometry g({10, 10, 3}, {1, 1, 2}, {0, 0, 0});
  Index3 v;
  EXPECT_TRUE(g.nearestVoxel({4.4, 5.6, 2.49}, v));
  EXPECT_EQ(v, (Index3{4, 6, 2}));
  EXPECT_FALSE(g.nearestVoxel({-0.6, 0, 0}, v));
  EXPECT_FALSE(g.nearestVoxel({0, 0, 2.6}, v));
}

TEST(Geometry, AxialCenteredPutsGridCentreOnTheAxis) {
  const Geometry g = Geometry::axialCentered({512, 512, 10}, {0.7, 0.7, 2.0}, -100.0);
  const Vec3 c = g.indexToLps(Vec3{255.5, 255.5, 0.0});
  EXPECT_NEAR(c[0], 0.0, 1e-9);
  EXPECT_NEAR(c[1], 0.0, 1e-9);
  EXPECT_NEAR(c[2], -100.0, 1e-9);
}

TEST(Geometry, SameGridToleratesRoundingOnly) {
  const Geometry a({8, 8, 8}, {1, 1, 1}, {0, 0, 0});
  const Geometry b({8, 8, 8}, {1.00001, 1, 1}, {0, 0, 0});
  const Geometry c({8, 8, 8}, {1.01, 1, 1}, {0, 0, 0});
  EXPECT_TRUE(a.sameGrid(b));
  EXPECT_FALSE(a.sameGrid(c));
  EXPECT_FALSE(a.sameGrid(a.withSize({8, 8, 9})));
}

}  // namespace
}  // namespace idv
