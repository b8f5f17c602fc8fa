// The per-brick cache of values and central differences (private header of importance/):
// against central differences of the trilinear interpolant, at the grid's faces, with a value
// span that does not fit int16, with non-finite voxels, under two threads, and through the
// renderer (built once, reused while only the camera changes, never for unshaded scenes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "../../importance/src/GradientBricks.h"
#include "RenderTestScenes.h"
#include "idv/importance/Renderer.h"

using namespace idv;
using namespace idv::importance;
using namespace idv::importance::test;
using detail::GradientBricks;
using detail::VolumeView;

namespace {

struct Grid16 {
  std::int64_t nx = 21, ny = 19, nz = 13;
  std::vector<std::int16_t> v;
  VolumeView view;
  Grid16(int lo, int hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> d(lo, hi);
    v.resize(static_cast<std::size_t>(nx * ny * nz));
    for (auto& x : v) {
      x = static_cast<std::int16_t>(d(rng));
    }
    v.front() = static_cast<std::int16_t>(lo);  // the span is exactly [lo, hi]
    v.back() = static_cast<std::int16_t>(hi);
    view.i16 = v.data();
    view.nx = nx;
    view.ny = ny;
    view.nz = nz;
    view.lo = static_cast<float>(lo);
    view.hi = static_cast<float>(hi);
  }
};

std::int64_t bricks(std::int64_t n) {
  return (n + detail::kBrick - 1) / detail::kBrick;
}

/// Central differences of the trilinear interpolant, one voxel apart (the reference).
void reference(const VolumeView& v, float x, float y, float z, float g[3]) {
  g[0] = 0.5f * (v.sample(x + 1, y, z) - v.sample(x - 1, y, z));
  g[1] = 0.5f * (v.sample(x, y + 1, z) - v.sample(x, y - 1, z));
  g[2] = 0.5f * (v.sample(x, y, z + 1) - v.sample(x, y, z - 1));
}

}  // namespace

TEST(GradientBricks, LanesAreTheValueAndTheCentralDifferencesOfTheInterpolant) {
  const Grid16 grid(-1024, 3071, 7);  // CT values: whole differences fit int16, stored exactly
  const GradientBricks<std::int16_t> cache(grid.view, bricks(grid.nx), bricks(grid.ny),
                                           bricks(grid.nz));
  EXPECT_EQ(cache.scale(), 0.5f);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(0.0f, static_cast<float>(grid.nx - 1));
  std::uniform_real_distribution<float> uy(0.0f, static_cast<float>(grid.ny - 1));
  std::uniform_real_distribution<float> uz(0.0f, static_cast<float>(grid.nz - 1));
  for (int n = 0; n < 4000; ++n) {
    // Every third position on a face of the grid (the clamped neighbours).
    float x = ux(rng), y = uy(rng), z = uz(rng);
    if (n % 3 == 0) {
      x = n % 2 == 0 ? 0.0f : static_cast<float>(grid.nx - 1);
    }
    float lanes[4];
    cache.at(x, y, z, lanes);
    float g[3];
    reference(grid.view, x, y, z, g);
    ASSERT_EQ(lanes[0], grid.view.sample(x, y, z)) << x << " " << y << " " << z;
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(lanes[1 + a], g[a], 1e-3f * (1.0f + std::abs(g[a]))) << "axis " << a;
    }
  }
  // Half a voxel outside the first face the lookups clamp to the face's voxels.
  float out[4];
  float face[4];
  cache.at(-0.4f, 5.5f, 6.25f, out);
  cache.at(0.0f, 5.5f, 6.25f, face);
  for (int a = 0; a < 4; ++a) {
    EXPECT_FLOAT_EQ(out[a], face[a]);
  }
  EXPECT_GT(cache.built(), 0u);
  EXPECT_LE(cache.built(),
            static_cast<std::uint64_t>(bricks(grid.nx) * bricks(grid.ny) * bricks(grid.nz)));
}

TEST(GradientBricks, AValueSpanWiderThanInt16IsQuantisedNotWrapped) {
  // Extreme values: a difference of 65535 does not fit int16; it is stored at half precision.
  const Grid16 grid(-32768, 32767, 11);
  const GradientBricks<std::int16_t> cache(grid.view, bricks(grid.nx), bricks(grid.ny),
                                           bricks(grid.nz));
  EXPECT_NEAR(cache.scale(), 0.5f * 65535.0f / 32767.0f, 1e-4f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 12.0f);
  float worst = 0.0f;
  for (int n = 0; n < 2000; ++n) {
    const float x = u(rng), y = u(rng), z = u(rng);
    float lanes[4];
    cache.at(x, y, z, lanes);
    float g[3];
    reference(grid.view, x, y, z, g);
    ASSERT_EQ(lanes[0], grid.view.sample(x, y, z));
    for (int a = 0; a < 3; ++a) {
      worst = std::max(worst, std::abs(lanes[1 + a] - g[a]));
    }
  }
  EXPECT_LT(worst, 1.1f);  // half a stored step (scale ~1) plus float rounding, not 32768
}

TEST(GradientBricks, FloatVolumesAreExactAndNonFiniteVoxelsHaveNoDirection) {
  const std::int64_t n = 12;
  std::vector<float> v(static_cast<std::size_t>(n * n * n));
  for (std::int64_t k = 0; k < n; ++k) {
    for (std::int64_t j = 0; j < n; ++j) {
      for (std::int64_t i = 0; i < n; ++i) {
        v[static_cast<std::size_t>(i + n * (j + n * k))] =
            0.25f * static_cast<float>(i * i) - 3.0f * static_cast<float>(j) + 1e-3f * k;
      }
    }
  }
  VolumeView view;
  view.f32 = v.data();
  view.nx = view.ny = view.nz = n;
  view.lo = -40.0f;
  view.hi = 40.0f;
  const GradientBricks<float> cache(view, 2, 2, 2);
  float lanes[4];
  cache.at(4.5f, 6.0f, 3.25f, lanes);
  // d/dx of 0.25 x^2 by central differences at x = 4.5 (interpolated between 4 and 5): 2.25.
  EXPECT_FLOAT_EQ(lanes[1], 2.25f);
  EXPECT_FLOAT_EQ(lanes[2], -3.0f);
  EXPECT_NEAR(lanes[3], 1e-3f, 1e-6f);
  // A NaN voxel: its neighbours' differences through it are 0, not NaN.
  v[static_cast<std::size_t>(8 + n * (8 + n * 8))] = std::numeric_limits<float>::quiet_NaN();
  const GradientBricks<float> withNan(view, 2, 2, 2);
  withNan.at(9.0f, 8.0f, 8.0f, lanes);
  EXPECT_EQ(lanes[1], 0.0f);
  EXPECT_TRUE(std::isfinite(lanes[2]) && std::isfinite(lanes[3]));
}

TEST(GradientBricks, TwoThreadsBuildEachBrickOnceWithTheSameContents) {
  const Grid16 grid(-1000, 2000, 13);
  const std::int64_t bx = bricks(grid.nx), by = bricks(grid.ny), bz = bricks(grid.nz);
  const GradientBricks<std::int16_t> shared(grid.view, bx, by, bz);
  const GradientBricks<std::int16_t> alone(grid.view, bx, by, bz);
  auto visit = [&](bool reverse) {
    for (int pass = 0; pass < 50; ++pass) {
      for (std::int64_t b = 0; b < bx * by * bz; ++b) {
        const std::int64_t c = reverse ? bx * by * bz - 1 - b : b;
        (void)shared.block(c % bx, (c / bx) % by, c / (bx * by));
      }
    }
  };
  std::thread t1(visit, false);
  std::thread t2(visit, true);
  t1.join();
  t2.join();
  EXPECT_EQ(shared.built(), static_cast<std::uint64_t>(bx * by * bz));
  for (std::int64_t c = 0; c < bx * by * bz; ++c) {
    const std::int16_t* a = shared.block(c % bx, (c / bx) % by, c / (bx * by));
    const std::int16_t* b = alone.block(c % bx, (c / bx) % by, c / (bx * by));
    for (std::size_t q = 0; q < GradientBricks<std::int16_t>::kBlock; ++q) {
      ASSERT_EQ(a[q], b[q]) << "brick " << c << " lane " << q;
    }
  }
}

// Blocks live in chunks allocated as bricks are built: over more bricks than a chunk holds,
// built from both ends by two threads, every block is its own memory and holds its brick.
TEST(GradientBricks, BlocksOverSeveralChunksEachHoldTheirOwnBrick) {
  using Bricks = GradientBricks<std::int16_t>;
  const std::int64_t bx = 8, by = 8;
  const auto bz = static_cast<std::int64_t>(Bricks::kChunkBlocks / (bx * by) + 3);  // 2 chunks
  std::vector<std::int16_t> v(static_cast<std::size_t>(bx * by * bz) * 512);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> d(-1024, 2000);
  for (auto& x : v) {
    x = static_cast<std::int16_t>(d(rng));
  }
  VolumeView view;
  view.i16 = v.data();
  view.nx = 8 * bx;
  view.ny = 8 * by;
  view.nz = 8 * bz;
  view.lo = -1024.0f;
  view.hi = 2000.0f;
  const Bricks cache(view, bx, by, bz);
  const std::int64_t n = bx * by * bz;
  ASSERT_GT(static_cast<std::size_t>(n), Bricks::kChunkBlocks);
  std::vector<const std::int16_t*> block(static_cast<std::size_t>(n));
  auto visit = [&](bool reverse) {
    for (std::int64_t b = 0; b < n; ++b) {
      const std::int64_t c = reverse ? n - 1 - b : b;
      block[static_cast<std::size_t>(c)] = cache.block(c % bx, (c / bx) % by, c / (bx * by));
    }
  };
  std::thread t1(visit, false);
  std::thread t2(visit, true);
  t1.join();
  t2.join();
  EXPECT_EQ(cache.built(), static_cast<std::uint64_t>(n));
  std::vector<const std::int16_t*> sorted = block;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    ASSERT_GE(sorted[k] - sorted[k - 1], static_cast<std::ptrdiff_t>(Bricks::kBlock));
  }
  // Each block's voxel (1, 1, 1) is its brick's first voxel, with its central differences.
  const std::int64_t nx = view.nx, ny = view.ny, nz = view.nz;
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    i = std::clamp<std::int64_t>(i, 0, nx - 1);
    j = std::clamp<std::int64_t>(j, 0, ny - 1);
    k = std::clamp<std::int64_t>(k, 0, nz - 1);
    return static_cast<int>(v[static_cast<std::size_t>(i + nx * (j + ny * k))]);
  };
  for (std::int64_t c = 0; c < n; ++c) {
    const std::int64_t i = 8 * (c % bx), j = 8 * ((c / bx) % by), k = 8 * (c / (bx * by));
    constexpr std::ptrdiff_t kEdge = Bricks::kEdge;
    constexpr std::ptrdiff_t kFirst = 4 * (1 + kEdge * (1 + kEdge));  // voxel (1, 1, 1)
    const std::int16_t* q = block[static_cast<std::size_t>(c)] + kFirst;
    ASSERT_EQ(q[0], at(i, j, k)) << "brick " << c;
    ASSERT_EQ(q[1], at(i + 1, j, k) - at(i - 1, j, k)) << "brick " << c;
    ASSERT_EQ(q[2], at(i, j + 1, k) - at(i, j - 1, k)) << "brick " << c;
    ASSERT_EQ(q[3], at(i, j, k + 1) - at(i, j, k - 1)) << "brick " << c;
  }
}

TEST(GradientBricks, TheRendererBuildsThemOnceAndOnlyForCentralDifferenceShading) {
  auto sphereScene = [](bool shaded, bool fast) {
    Scene s;
    s.volumes.emplace_back(
        std::shared_ptr<const Volume<float>>(field(48, 48, 48, 1.0, [](const Vec3& p) {
          return 1000.0f * sphereCoverage(p, 1.0, {3, 0, -2}, 11);
        })));
    s.objects.push_back(object("sphere", everything(), 1.0, step(500, 1, 0.5, 0.2, 0.3)));
    s.objects.back().shaded = shaded;
    s.effects.fast_gradients = fast;
    s.camera = orthoFront(40, 26.0);
    return s;
  };
  Renderer shaded(sphereScene(true, false));
  RenderStats first;
  RenderStats again;
  const RgbaImage a = shaded.render(nullptr, &first);
  const RgbaImage b = shaded.render(nullptr, &again);
  EXPECT_GT(first.gradient_bricks_built, 0u);
  EXPECT_GT(first.gradient_evaluations, 0u);
  EXPECT_EQ(again.gradient_bricks_built, 0u);  // the same view: every brick it shades is cached
  EXPECT_EQ(again.gradient_evaluations, first.gradient_evaluations);
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    ASSERT_EQ(a.pixels[i].r, b.pixels[i].r);
  }
  // Seen from the side, the sphere's other bricks are built; coming back builds none.
  Camera side = shaded.scene().camera;
  side.position = {-300, 0, 0};
  RenderStats sideStats;
  RenderStats backStats;
  (void)shaded.render(&side, &sideStats);
  (void)shaded.render(nullptr, &backStats);
  EXPECT_GT(sideStats.gradient_bricks_built, 0u);
  EXPECT_EQ(backStats.gradient_bricks_built, 0u);
  // The general loop (visibility on) shades from the same cache: the same image to 1e-5.
  Scene withVisibility = sphereScene(true, false);
  withVisibility.effects.visibility = true;
  Renderer general(std::move(withVisibility));
  const RgbaImage c = general.render(nullptr, nullptr);
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    ASSERT_NEAR(a.pixels[i].r, c.pixels[i].r, 1e-5f) << "pixel " << i;
    ASSERT_NEAR(a.pixels[i].a, c.pixels[i].a, 1e-5f) << "pixel " << i;
  }
  for (const bool fast : {false, true}) {
    Renderer other(sphereScene(fast, fast));  // unshaded, or shaded with cell gradients
    RenderStats st;
    (void)other.render(nullptr, &st);
    EXPECT_EQ(st.gradient_bricks_built, 0u);
  }
}

// A renderer for another scene of the same volume (the workstation's next mode or transfer
// function) takes over the bricks its predecessor built and makes the same image a fresh one
// makes; a scene of another volume, even with the same voxels, builds its own.
TEST(GradientBricks, ARendererOfTheSameVolumeReusesThePreviousRenderersBricks) {
  const auto volume =
      std::shared_ptr<const Volume<float>>(field(48, 48, 48, 1.0, [](const Vec3& p) {
        return 1000.0f * sphereCoverage(p, 1.0, {3, 0, -2}, 11);
      }));
  auto sceneOf = [](std::shared_ptr<const Volume<float>> v, double opacity) {
    Scene s;
    s.volumes.emplace_back(std::move(v));
    s.objects.push_back(object("sphere", everything(), 1.0, step(500, 1, opacity, 0.2, 0.3)));
    s.objects.back().shaded = true;
    s.camera = orthoFront(40, 26.0);
    return s;
  };
  Renderer before(sceneOf(volume, 0.5));
  RenderStats beforeStats;
  (void)before.render(nullptr, &beforeStats);
  ASSERT_GT(beforeStats.gradient_bricks_built, 0u);

  // A more opaque sphere (rays stop sooner, in bricks already shaded): none is built again.
  Renderer after(sceneOf(volume, 0.9));
  after.reuseGradients(before);
  Renderer fresh(sceneOf(volume, 0.9));
  RenderStats afterStats;
  RenderStats freshStats;
  const RgbaImage a = after.render(nullptr, &afterStats);
  const RgbaImage f = fresh.render(nullptr, &freshStats);
  EXPECT_EQ(afterStats.gradient_bricks_built, 0u);
  EXPECT_GT(freshStats.gradient_bricks_built, 0u);
  ASSERT_EQ(a.pixels.size(), f.pixels.size());
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    ASSERT_EQ(a.pixels[i].r, f.pixels[i].r) << "pixel " << i;
    ASSERT_EQ(a.pixels[i].a, f.pixels[i].a) << "pixel " << i;
  }

  // The same voxels in another volume object: not the same study's volume, its own bricks.
  Renderer copy(sceneOf(
      std::shared_ptr<const Volume<float>>(std::make_shared<Volume<float>>(volume->clone())), 0.5));
  copy.reuseGradients(before);
  RenderStats copyStats;
  (void)copy.render(nullptr, &copyStats);
  EXPECT_EQ(copyStats.gradient_bricks_built, beforeStats.gradient_bricks_built);

  // Handed on again by the renderer that took them over.
  Renderer third(sceneOf(volume, 0.5));
  third.reuseGradients(after);
  RenderStats thirdStats;
  (void)third.render(nullptr, &thirdStats);
  EXPECT_EQ(thirdStats.gradient_bricks_built, 0u);
}
