// The brick and cell grids' block statistics (private header of importance/), computed
// separably, against a voxel-by-voxel reference: every block of the bricks' bordered lattice
// (8b - 1 .. 8b + 8) and of the cells' (4c .. 4c + 4), clipped at the grid's faces, on grids
// that are not multiples of the block, with two volumes (int16 and float with NaN and infinite
// voxels) and object maps that mix values within runs and keep one value over whole blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "../../importance/src/BlockStats.h"
#include "RenderTestScenes.h"
#include "idv/importance/Renderer.h"

using namespace idv;
using idv::importance::detail::BlockStats;
using idv::importance::detail::blockStats;
using idv::importance::detail::VolumeView;
using idv::importance::detail::WindowLattice;

namespace {

struct Reference {
  float lo[2];
  float hi[2];
  std::uint64_t values;
};

TEST(BlockStats, SeparableStatisticsEqualAVoxelByVoxelPassOverEveryBlock) {
  const Size3 n{37, 22, 19};  // not multiples of 4 or 8: the last blocks are clipped
  const Geometry g(n, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0});
  const auto count = static_cast<std::size_t>(n.x * n.y * n.z);
  std::mt19937 rng(7);
  std::vector<std::int16_t> a(count);
  std::vector<float> b(count);
  Volume<std::uint8_t> objects(g, 0);
  std::uniform_int_distribution<int> hu(-1024, 3071);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t v = 0; v < count; ++v) {
    a[v] = static_cast<std::int16_t>(hu(rng));
    const float r = u(rng);
    b[v] = r < 0.02f   ? std::numeric_limits<float>::quiet_NaN()
           : r < 0.03f ? std::numeric_limits<float>::infinity()
           : r < 0.04f ? -std::numeric_limits<float>::infinity()
                       : 100.0f * u(rng) - 50.0f;
  }
  // Object values: in the lower slices one per 8 x 8 column with scattered voxels of other
  // values (up to 63); the upper slices one value (whole runs and blocks of one value).
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        auto value = static_cast<std::uint8_t>(k >= n.z / 2 ? 3 : (i / 8 + 3 * (j / 8)) % 4);
        if (k < n.z / 2 && u(rng) < 0.02f) {  // the upper half keeps its regions pure
          value = static_cast<std::uint8_t>(rng() % 64);
        }
        objects.at(i, j, k) = value;
      }
    }
  }
  std::vector<VolumeView> views(2);
  views[0].i16 = a.data();
  views[1].f32 = b.data();
  for (VolumeView& v : views) {
    v.nx = n.x;
    v.ny = n.y;
    v.nz = n.z;
  }
  for (const auto& [step, offset, length] :
       {std::tuple{8, -1, 10}, std::tuple{4, 0, 5}, std::tuple{8, 0, 8}}) {
    WindowLattice L{step,
                    offset,
                    length,
                    (n.x + step - 1) / step,
                    (n.y + step - 1) / step,
                    (n.z + step - 1) / step};
    const BlockStats s = blockStats(views, objects, L);
    int uniform = 0;
    for (std::int64_t kb = 0; kb < L.wz; ++kb) {
      for (std::int64_t jb = 0; jb < L.wy; ++jb) {
        for (std::int64_t ib = 0; ib < L.wx; ++ib) {
          constexpr float kInf = std::numeric_limits<float>::infinity();
          Reference r{{kInf, kInf}, {-kInf, -kInf}, 0};
          auto lo = [&](std::int64_t w) { return std::max<std::int64_t>(0, step * w + offset); };
          auto hi = [&](std::int64_t w, std::int64_t size) {
            return std::min<std::int64_t>(size - 1, step * w + offset + length - 1);
          };
          for (std::int64_t k = lo(kb); k <= hi(kb, n.z); ++k) {
            for (std::int64_t j = lo(jb); j <= hi(jb, n.y); ++j) {
              for (std::int64_t i = lo(ib); i <= hi(ib, n.x); ++i) {
                const auto v = static_cast<std::size_t>(i + n.x * (j + n.y * k));
                r.values |= std::uint64_t{1} << objects.at(i, j, k);
                r.lo[0] = std::min(r.lo[0], static_cast<float>(a[v]));
                r.hi[0] = std::max(r.hi[0], static_cast<float>(a[v]));
                r.lo[1] = std::min(r.lo[1], b[v]);  // NaN left out, as in the renderer
                r.hi[1] = std::max(r.hi[1], b[v]);
              }
            }
          }
          const std::size_t block = s.index(ib, jb, kb);
          ASSERT_EQ(s.values[block], r.values) << step << " block " << ib << "," << jb << "," << kb;
          uniform += r.values != 0 && (r.values & (r.values - 1)) == 0 ? 1 : 0;
          for (std::size_t v = 0; v < 2; ++v) {
            EXPECT_EQ(s.lo[block * 2 + v], r.lo[v]) << step << " volume " << v;
            EXPECT_EQ(s.hi[block * 2 + v], r.hi[v]) << step << " volume " << v;
          }
        }
      }
    }
    EXPECT_GT(uniform, 0) << "some blocks hold one object value only (the fast path)";
  }
}

}  // namespace

namespace {

using namespace idv::importance;
using namespace idv::importance::test;

// A scene of more objects than the block statistics record (70 spheres and the rest) takes the
// voxel-by-voxel classification; with one transfer function for all, its plain DVR must be the
// image (and the sample counts) of the same volume as one object, classified from statistics.
TEST(BlockStats, AScenePastSixtyThreeObjectsIsClassifiedVoxelByVoxelToTheSameImage) {
  const auto volume =
      std::shared_ptr<const Volume<float>>(field(48, 48, 48, 1.0, [](const Vec3& p) {
        return 400.0f + 300.0f * static_cast<float>(std::sin(0.31 * p[0]) * std::cos(0.23 * p[1]) +
                                                    std::sin(0.17 * p[2]));
      }));
  const TransferFunction tf = step(500, 0.9, 0.6, 0.3, 0.08);
  Scene one;
  one.volumes.push_back(volume);
  one.objects.push_back(object("all", everything(), 1.0, tf));
  one.camera = orthoFront(64, 26.0);
  one.camera.position = {60, -300, 40};  // oblique: rays cross many bricks and cells
  one.sample_distance_mm = 0.5;
  Scene many = one;
  many.objects.clear();
  for (int k = 0; k < 70; ++k) {
    const Vec3 c{-18.0 + 6.0 * (k % 7), -15.0 + 10.0 * ((k / 7) % 4), -20.0 + 14.0 * (k / 28)};
    many.objects.push_back(object("s" + std::to_string(k), sphere(c, 2.5), 1.0, tf));
  }
  many.objects.push_back(object("rest", everything(), 1.0, tf));
  RenderStats a;
  RenderStats b;
  const RgbaImage ia = Renderer(std::move(one)).render(nullptr, &a);
  const RgbaImage ib = Renderer(std::move(many)).render(nullptr, &b);
  ASSERT_EQ(ia.pixels.size(), ib.pixels.size());
  double visible = 0.0;
  for (std::size_t i = 0; i < ia.pixels.size(); ++i) {
    ASSERT_EQ(ia.pixels[i].a, ib.pixels[i].a) << "pixel " << i;
    ASSERT_EQ(ia.pixels[i].r, ib.pixels[i].r) << "pixel " << i;
    visible += static_cast<double>(ia.pixels[i].a);
  }
  EXPECT_GT(visible, 0.1 * static_cast<double>(ia.pixels.size()));
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.cells_skipped, b.cells_skipped);
  EXPECT_EQ(a.bricks_skipped, b.bricks_skipped);
  EXPECT_GT(a.cells_skipped + a.bricks_skipped, 0U) << "the scene has empty space to skip";
}

}  // namespace
