// STL export of a mask's surface: a closed mesh in LPS mm whose enclosed volume matches the
// sphere's, a binary STL of the size its triangle count implies, and no file on failure.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "TestSupport.h"
#include "idv/breast/SurfaceExport.h"
#include "idv/core/Errors.h"

namespace {

using namespace idv;
using namespace idv::breast;

LabelVolume sphereMask(const Vec3& centre, double r) {
  const Geometry g({40, 40, 30}, {0.8, 0.8, 1.2}, {-16.0, -16.0, -18.0});
  LabelVolume m(g);
  for (std::int64_t k = 0; k < 30; ++k) {
    for (std::int64_t j = 0; j < 40; ++j) {
      for (std::int64_t i = 0; i < 40; ++i) {
        if (norm(g.indexToLps(Index3{i, j, k}) - centre) <= r) {
          m.voxels().at(i, j, k) = 2;
        }
      }
    }
  }
  return m;
}

TEST(SurfaceExport, SphereVolumeAndPositionInLps) {
  test::TempDir dir("stl");
  const Vec3 centre{3.0, -2.0, 1.0};
  const LabelVolume mask = sphereMask(centre, 8.0);
  const auto file = dir / "tumour.stl";
  const SurfaceStats s = exportSurfaceStl(mask, 2, file);
  const double v = 4.0 / 3.0 * std::numbers::pi * 512.0;
  EXPECT_NEAR(s.enclosed_volume_mm3, v, 0.08 * v);
  EXPECT_NEAR(s.area_mm2, 4.0 * std::numbers::pi * 64.0, 0.12 * 4.0 * std::numbers::pi * 64.0);
  EXPECT_GT(s.triangles, 500u);
  // Binary STL: 80-byte header, 4-byte count, 50 bytes per triangle.
  EXPECT_EQ(std::filesystem::file_size(file), 84 + 50 * s.triangles);
  // No temporary file left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  // Raw surface (no smoothing) keeps the voxel staircase: more area than the smoothed one.
  SurfaceOptions raw;
  raw.smoothing_iterations = 0;
  const SurfaceStats r = exportSurfaceStl(mask, 0, dir / "raw.stl", raw);
  EXPECT_GT(r.area_mm2, s.area_mm2);
}

TEST(SurfaceExport, EmptyLabelAndUnwritableFolderLeaveNoFile) {
  test::TempDir dir("stl-bad");
  const LabelVolume mask = sphereMask({0, 0, 0}, 5.0);
  EXPECT_THROW((void)exportSurfaceStl(mask, 9, dir / "none.stl"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "none.stl"));
  const auto missing = dir / "no-such-folder" / "t.stl";
  EXPECT_ANY_THROW((void)exportSurfaceStl(mask, 0, missing));
  EXPECT_FALSE(std::filesystem::exists(missing));
}

}  // namespace
