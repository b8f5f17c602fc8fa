// The ray kernel's building blocks (private headers of importance/): the per-frame ray
// generator against Camera::ray, the brick walk against the bricks the ray's points lie in, and
// the skipping kernel against exhaustive sampling from many directions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "../../importance/src/DvrKernel.h"
#include "../../importance/src/IndexRay.h"
#include "RenderTestScenes.h"
#include "idv/importance/Renderer.h"

using namespace idv;
using namespace idv::importance;
using namespace idv::importance::test;

namespace {

/// An oblique, anisotropic grid (rotated about z by 30 degrees, 0.7 x 0.9 x 2.5 mm).
Geometry obliqueGrid() {
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  return {{40, 50, 20}, {0.7, 0.9, 2.5}, {-12.0, -20.0, -25.0}, {c, -s, 0, s, c, 0, 0, 0, 1}};
}

Camera cameraAt(const Geometry& g, const Vec3& from, bool parallel) {
  Camera cam = Camera::framing(g, from, {0, 0, 1}, 37, 23, parallel);
  return cam;
}

}  // namespace

TEST(PixelRays, MatchCameraRayInIndexSpace) {
  const Geometry g = obliqueGrid();
  for (const bool parallel : {false, true}) {
    for (const Vec3& from : {Vec3{0, -1, 0.2}, Vec3{1, 0.3, -0.4}, Vec3{-0.2, 0.1, 1}}) {
      const Camera cam = cameraAt(g, from, parallel);
      const detail::PixelRays rays(cam, g);
      for (double y : {0.0, 7.0, 22.0, 11.5}) {
        for (double x : {0.0, 18.0, 36.0, 3.25}) {
          const detail::IndexRay a = rays.at(x, y);
          const detail::IndexRay b = detail::toIndexRay(g, cam.ray(x, y));
          ASSERT_EQ(a.hit, b.hit);
          EXPECT_NEAR(a.ox, b.ox, 1e-3);
          EXPECT_NEAR(a.oy, b.oy, 1e-3);
          EXPECT_NEAR(a.oz, b.oz, 1e-3);
          EXPECT_NEAR(a.dx, b.dx, 1e-6);
          EXPECT_NEAR(a.dy, b.dy, 1e-6);
          EXPECT_NEAR(a.dz, b.dz, 1e-6);
          if (a.hit) {
            EXPECT_NEAR(a.t0, b.t0, 1e-3);
            EXPECT_NEAR(a.t1, b.t1, 1e-3);
            // The reciprocal directions are exact inverses where the ray moves along the axis.
            EXPECT_NEAR(a.dx * a.idx, std::abs(a.dx) > 1e-12f ? 1.0f : 0.0f, 1e-5);
          }
        }
      }
    }
  }
}

TEST(BrickWalk, VisitsTheBricksTheRayCrossesInOrder) {
  // Random rays through a 5 x 4 x 3 brick grid: every visited brick contains the midpoint of
  // its [entry, exit] interval, exits increase, and the walk ends where the ray leaves.
  const Size3 n{40, 32, 24};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int walks = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 o{20 + 60 * u(rng), 16 + 60 * u(rng), 12 + 60 * u(rng)};
    const Vec3 target{20 + 15 * u(rng), 16 + 12 * u(rng), 12 + 9 * u(rng)};
    const Vec3 d = normalized(target - o);
    const detail::IndexRay r = detail::clipIndexRay(o, d, n);
    if (!r.hit) {
      continue;
    }
    ++walks;
    detail::BrickWalk walk(r, 5, 4, 3);
    float entry = r.t0;
    int visited = 0;
    for (;;) {
      const float exit = std::min(walk.exit(), r.t1);
      ASSERT_GE(exit, entry - 1e-4f);
      const float tm = 0.5f * (entry + exit);
      const float p[3] = {r.ox + tm * r.dx, r.oy + tm * r.dy, r.oz + tm * r.dz};
      const std::int64_t bi = static_cast<std::int64_t>(std::floor((p[0] + 0.5f) / 8.0f));
      const std::int64_t bj = static_cast<std::int64_t>(std::floor((p[1] + 0.5f) / 8.0f));
      const std::int64_t bk = static_cast<std::int64_t>(std::floor((p[2] + 0.5f) / 8.0f));
      if (exit - entry > 1e-3f) {  // a corner clipped by less than that has no interior
        ASSERT_EQ(static_cast<std::int64_t>(walk.index()), bi + 5 * (bj + 4 * bk))
            << "trial " << trial << " brick " << visited;
      }
      ++visited;
      ASSERT_LT(visited, 5 + 4 + 3 + 1);  // a straight line crosses at most this many bricks
      entry = exit;
      if (exit >= r.t1 || !walk.next()) {
        break;
      }
    }
    EXPECT_NEAR(entry, r.t1, 1e-3) << "trial " << trial;
  }
  EXPECT_GT(walks, 200);
}

TEST(BrickWalk, AxisParallelRayOnABrickFace) {
  // A grazing ray along x exactly on the face y = 7.5 between two brick rows: it never steps
  // in y or z, visits the 5 bricks of one row and ends at the far face.
  const detail::IndexRay r = detail::clipIndexRay({-10.0, 7.5, 3.0}, {1.0, 0.0, 0.0}, {40, 32, 24});
  ASSERT_TRUE(r.hit);
  detail::BrickWalk walk(r, 5, 4, 3);
  int visited = 1;
  const std::size_t row = walk.index();
  while (walk.exit() < r.t1 && walk.next()) {
    ++visited;
  }
  EXPECT_EQ(visited, 5);
  EXPECT_EQ(walk.index(), row + 4);
  EXPECT_FLOAT_EQ(walk.exit(), r.t1);
  EXPECT_FLOAT_EQ(r.t1 - r.t0, 40.0f);
}

TEST(DvrKernel, SkippingMatchesExhaustiveSamplingFromEveryDirection) {
  // Two objects (a shell and a blob) with transparent gaps, a dense layer on the box's faces
  // (rays overhanging the box still sample it) and an anisotropic grid: with bricks walked,
  // empty bricks and cell blocks skipped, every pixel equals the exhaustive cast to 1e-5.
  auto vol = field(37, 29, 23, 1.0, [](const Vec3& p) {
    const double r = norm(p - Vec3{3, -2, 1});
    const bool face = std::abs(p[0]) > 16.5 || std::abs(p[2]) > 10.2;
    return static_cast<float>((r > 8 && r < 10) || r < 2.5 || face ? 800.0 : 0.0);
  });
  Scene s;
  s.volumes.emplace_back(std::shared_ptr<const Volume<float>>(vol));
  s.objects.push_back(object("blob", sphere({3, -2, 1}, 4.0), 1.0, step(400, 1, 0.2, 0.2, 0.3)));
  s.objects.push_back(object("rest", everything(), 0.5, step(400, 0.8, 0.8, 0.8, 0.08)));
  s.sample_distance_mm = 0.7;
  Renderer r(std::move(s));
  RenderOptions off;
  off.skip_empty_space = false;
  std::uint64_t bricks = 0, cells = 0;
  for (int view = 0; view < 26; ++view) {
    const int a = view % 9, b = view / 9;
    const Vec3 from{std::cos(0.7 * a) * std::cos(0.5 * b - 0.5),
                    std::sin(0.7 * a) * std::cos(0.5 * b - 0.5), std::sin(0.5 * b - 0.5) + 0.05};
    Camera cam = Camera::framing(vol->geometry(), from, {0, 0, 1}, 40, 40, view % 2 == 0);
    RenderStats fast;
    RenderStats slow;
    const RgbaImage x = r.render(&cam, &fast);
    const RgbaImage y = r.render(&cam, &slow, off);
    for (std::size_t i = 0; i < x.pixels.size(); ++i) {
      ASSERT_NEAR(x.pixels[i].a, y.pixels[i].a, 1e-5f) << "view " << view << " pixel " << i;
      ASSERT_NEAR(x.pixels[i].r, y.pixels[i].r, 1e-5f) << "view " << view << " pixel " << i;
      ASSERT_NEAR(x.pixels[i].g, y.pixels[i].g, 1e-5f) << "view " << view << " pixel " << i;
    }
    EXPECT_EQ(slow.bricks_skipped, 0u);
    EXPECT_EQ(slow.cells_skipped, 0u);
    EXPECT_LT(fast.samples, slow.samples);
    bricks += fast.bricks_skipped;
    cells += fast.cells_skipped;
  }
  EXPECT_GT(bricks, 0u);
  EXPECT_GT(cells, 0u);
}
