// Importance compositing (thesis Ch. 4): MImP cut-aways, the conical cut of Eq. 4.2, and
// average importance compositing with the levels of sparseness of Eq. 4.1.
#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "RenderTestScenes.h"
#include "idv/importance/CutoutBuffer.h"
#include "idv/importance/Renderer.h"
#include "idv/phantoms/AnalyticScenes.h"

namespace idv::importance {
namespace {

using namespace test;

/// A focus ball at the origin behind a context slab (in front of it only, along +y view).
Scene focusBehindSlab(Compositing mode, bool withContext = true) {
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(48, 48, 48, 1.0, [](const Vec3& p) {
        const float ball = 1000.0f * sphereCoverage(p, 1.0, {0, 0, 0}, 8.0);
        const float slab =
            (p[1] > -20 && p[1] < -12) ? 300.0f : 0.0f;  // between the eye and the ball
        return std::max(ball, slab);
      })));
  ObjectSource slab;
  slab.kind = ObjectSource::Kind::IntensityRange;
  slab.lo = 250;
  slab.hi = 350;
  s.objects.push_back(object(
      "slab", slab, 0.2,
      withContext
          ? TransferFunction({{0, .7, .7, .7, 0}, {250, .7, .7, .7, .3}, {350, .7, .7, .7, .3}})
          : TransferFunction::constant(0, 0, 0, 0)));
  s.objects.push_back(object("ball", sphere({0, 0, 0}, 9.5), 1.0, step(500, 1, 0, 0, 0.3)));
  s.compositing = mode;
  s.camera = orthoFront(48, 24.0);
  s.sample_distance_mm = 0.5;
  return s;
}

TEST(MImP, InsideTheFootprintTheImageIsTheFocusAlone) {
  for (Compositing mode : {Compositing::MImPCylindrical, Compositing::MImPConical}) {
    Renderer cut(focusBehindSlab(mode));
    Renderer alone(focusBehindSlab(Compositing::None, false));
    Renderer dvr(focusBehindSlab(Compositing::None));
    const RgbaImage a = cut.render();
    const RgbaImage b = alone.render();
    const RgbaImage c = dvr.render();
    int inside = 0;
    int differsFromDvr = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      if (b.pixels[i].a > 0.05f) {  // the focus footprint
        ++inside;
        ASSERT_NEAR(a.pixels[i].r, b.pixels[i].r, 1e-5f);
        ASSERT_NEAR(a.pixels[i].a, b.pixels[i].a, 1e-5f);
        differsFromDvr +=
            std::abs(c.pixels[i].g - b.pixels[i].g) > 0.05f ? 1 : 0;  // grey slab vs red ball
      }
    }
    EXPECT_GT(inside, 150);
    EXPECT_GT(differsFromDvr, 100);  // without the cut the slab hides the ball
  }
}

TEST(MImP, ConicalCutFollowsEquation42AndItsRadiusGrowsWithTheSlope) {
  std::vector<double> radiusAt10mm;
  for (double slope : {0.5, 1.0, 2.0}) {
    Scene s = focusBehindSlab(Compositing::MImPConical);
    s.effects.cutout_slope = slope;
    Renderer r(std::move(s));
    RenderBuffers buf;
    r.render(nullptr, nullptr, {}, &buf);
    const Camera& cam = r.scene().camera;
    const double px = cam.pixelSizeAt(0);
    // e_max: the deepest last hit of the footprint (the ball's centre ray).
    float emax = -1e30f;
    for (float e : buf.cut_depth)
      emax = std::isfinite(e) ? std::max(emax, e) : emax;
    // Radius of the region whose cut reaches 10 mm in front of e_max.
    int count = 0;
    for (float e : buf.cut_depth)
      count += (std::isfinite(e) && e >= emax - 10.0f) ? 1 : 0;
    radiusAt10mm.push_back(std::sqrt(count / M_PI) * px);
  }
  // Eq. 4.2: e = e_max - d / s_c, so at 10 mm above e_max the cut is 10 s_c wider than the
  // footprint there; doubling the slope doubles that widening (within a pixel or two).
  EXPECT_NEAR((radiusAt10mm[2] - radiusAt10mm[1]) / (radiusAt10mm[1] - radiusAt10mm[0]), 2.0, 0.35);
  EXPECT_GT(radiusAt10mm[1] - radiusAt10mm[0], 3.0);
}

TEST(MImP, TheFocusIsVisibleFrom26ViewpointsOfTheNestedSpheres) {
  auto a = phantoms::makeNestedSpheres(64);
  auto labels = std::make_shared<const LabelVolume>(std::move(a.labels));
  auto values = std::make_shared<const CtVolume>(std::move(a.values));
  auto scene = [&](Compositing mode) {
    Scene s;
    s.volumes.emplace_back(values);
    s.labels = labels;
    ObjectSource l;
    l.kind = ObjectSource::Kind::Label;
    const double opacities[] = {0.3, 0.3, 0.6};
    for (std::uint16_t id : {1, 2, 3}) {
      l.label = id;
      s.objects.push_back(object("o" + std::to_string(id), l, id == 3 ? 1.0 : 0.1 * id,
                                 id == 3 ? step(50, 1, 0, 0, opacities[id - 1])
                                         : step(50, 0.6, 0.6, 1, opacities[id - 1])));
    }
    s.compositing = mode;
    s.sample_distance_mm = 1.0;
    return s;
  };
  Renderer cut(scene(Compositing::MImPConical));
  Renderer plain(scene(Compositing::None));
  int visible = 0;
  int hiddenWithoutCut = 0;
  int views = 0;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x == 0 && y == 0 && z == 0)
          continue;
        ++views;
        const Vec3 from{static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)};
        const Vec3 up = std::abs(normalized(from)[2]) > 0.9 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
        const Camera cam = Camera::framing(values->geometry(), from, up, 32, 32);
        const Rgba c = cut.render(&cam).at(16, 16);
        const Rgba p = plain.render(&cam).at(16, 16);
        visible += (c.r > 0.5f && c.r > c.b + 0.3f) ? 1 : 0;
        hiddenWithoutCut += (p.r > p.b + 0.3f) ? 0 : 1;
      }
    }
  }
  EXPECT_EQ(views, 26);
  EXPECT_EQ(visible, 26);
  EXPECT_EQ(hiddenWithoutCut, 26);  // the shells hide the cube in plain DVR
}

TEST(AImC, LevelsOfSparsenessPerPixelSumToOne) {
  Scene s = focusBehindSlab(Compositing::AImCImage);
  Renderer r(std::move(s));
  RenderBuffers buf;
  r.render(nullptr, nullptr, {}, &buf);
  ASSERT_EQ(buf.objects, 2);
  int both = 0;
  for (std::size_t i = 0; i < buf.sparseness.size() / 2; ++i) {
    const float slab = buf.sparseness[2 * i];
    const float ball = buf.sparseness[2 * i + 1];
    if (slab < 1.0f && ball < 1.0f) {  // both cover this pixel
      ++both;
      ASSERT_NEAR(slab + ball, 1.0f, 1e-5f);
    }
  }
  EXPECT_GT(both, 150);
  // Inside the ball's full footprint S_slab = I_slab / (I_slab + I_ball) = 0.2 / 1.2.
  const std::size_t centre = static_cast<std::size_t>(24 + 48 * 24);
  EXPECT_NEAR(buf.sparseness[2 * centre], 0.2f / 1.2f, 1e-5f);
}

TEST(AImC, FallOffWeightsAreTheDistanceToEachFootprint) {
  // Two balls off the image centre (one near a corner, the focus; one of lower importance)
  // behind a slab that covers every pixel. From S_slab and S_ball the test recovers each
  // ball's weight w per half-resolution pixel (w_slab = 1 everywhere) and checks it against
  // clamp(1 - d / r), d the distance to the nearest pixel of weight 1, found by brute force:
  // windows, cropping or culling that lose part of a footprint or of its fall-off fail here.
  const Vec3 centreA{15, 0, 14};
  const Vec3 centreB{-11, 0, -9};
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(48, 48, 48, 1.0, [&](const Vec3& p) {
        const float a = 1000.0f * sphereCoverage(p, 1.0, centreA, 5.0);
        const float b = 1000.0f * sphereCoverage(p, 1.0, centreB, 4.0);
        const float slab = (p[1] > -20 && p[1] < -12) ? 300.0f : 0.0f;
        return std::max({a, b, slab});
      })));
  ObjectSource slab;
  slab.kind = ObjectSource::Kind::IntensityRange;
  slab.lo = 250;
  slab.hi = 350;
  const double iSlab = 0.2;
  const double iA = 1.0;
  const double iB = 0.5;
  s.objects.push_back(
      object("slab", slab, iSlab,
             TransferFunction({{0, .7, .7, .7, 0}, {250, .7, .7, .7, .3}, {350, .7, .7, .7, .3}})));
  s.objects.push_back(object("a", sphere(centreA, 6.5), iA, step(500, 1, 0, 0, 0.3)));
  s.objects.push_back(object("b", sphere(centreB, 5.5), iB, step(500, 0, 1, 0, 0.3)));
  s.compositing = Compositing::AImCImage;
  s.camera = orthoFront(64, 24.0);
  s.sample_distance_mm = 0.5;
  s.effects.footprint_dilation_px = 10;  // r = 5 half-resolution pixels
  const double r = 5.0;
  Renderer ren(std::move(s));
  RenderBuffers buf;
  ren.render(nullptr, nullptr, {}, &buf);
  ASSERT_EQ(buf.objects, 3);
  const int W = 64;
  const int cw = W / 2;
  // w per half-resolution pixel, from the pixel (2x, 2y) of its block.
  std::vector<double> wA(static_cast<std::size_t>(cw * cw), 0.0);
  std::vector<double> wB(wA.size(), 0.0);
  for (int y = 0; y < cw; ++y) {
    for (int x = 0; x < cw; ++x) {
      const std::size_t pix = static_cast<std::size_t>(2 * x + W * 2 * y) * 3;
      const auto sSlab = static_cast<double>(buf.sparseness[pix]);
      const auto sA = static_cast<double>(buf.sparseness[pix + 1]);
      const auto sB = static_cast<double>(buf.sparseness[pix + 2]);
      const std::size_t h = static_cast<std::size_t>(x + cw * y);
      // S_o = I_o w_o / sum with w_slab = 1 (the slab covers every pixel): w_o = S_o I_slab /
      // (S_slab I_o). Where no ball weighs in, S = 1 for all three.
      if (sSlab == 1.0) {
        ASSERT_EQ(sA, 1.0);
        ASSERT_EQ(sB, 1.0);
        continue;
      }
      wA[h] = sA < 1.0 ? sA * iSlab / (sSlab * iA) : 0.0;
      wB[h] = sB < 1.0 ? sB * iSlab / (sSlab * iB) : 0.0;
    }
  }
  const Camera& cam = ren.scene().camera;
  for (const auto& [w, centre, radius] :
       {std::tuple{&wA, centreA, 5.0}, std::tuple{&wB, centreB, 4.0}}) {
    int seeds = 0;
    int fallOff = 0;
    for (int y = 0; y < cw; ++y) {
      for (int x = 0; x < cw; ++x) {
        const double wi = (*w)[static_cast<std::size_t>(x + cw * y)];
        // The coverage ray of this block: inside the visible ball by a margin, it is a seed.
        const Ray ray = cam.ray(2.0 * x + 0.5, 2.0 * y + 0.5);
        const Vec3 rel = centre - ray.origin;
        const double miss = norm(rel - dot(rel, ray.direction) * ray.direction);
        if (miss < radius - 1.5) {
          ASSERT_NEAR(wi, 1.0, 1e-5) << "(" << x << ", " << y << ") lies over the ball";
        }
        if (std::abs(wi - 1.0) < 1e-5) {
          ++seeds;
          continue;
        }
        double d = 1e9;
        for (int v = 0; v < cw; ++v) {
          for (int u = 0; u < cw; ++u) {
            if (std::abs((*w)[static_cast<std::size_t>(u + cw * v)] - 1.0) < 1e-5) {
              d = std::min(d, std::hypot(u - x, v - y));
            }
          }
        }
        ASSERT_NEAR(wi, std::clamp(1.0 - d / r, 0.0, 1.0), 1e-4) << "(" << x << ", " << y << ")";
        fallOff += wi > 0.0 ? 1 : 0;
      }
    }
    EXPECT_GT(seeds, 8);
    EXPECT_GT(fallOff, 20);
  }
}

TEST(AImC, LevelsOfANewViewDoNotDependOnTheViewBefore) {
  // The renderer keeps its levels buffer between frames and rewrites only where levels can
  // differ from 1, this frame's windows and the last frame's: after a view whose footprint
  // lies elsewhere, a view's levels and image are those of a fresh renderer.
  for (Compositing mode : {Compositing::AImCImage, Compositing::AImCObject}) {
    Renderer orbiting(focusBehindSlab(mode));
    Renderer fresh(focusBehindSlab(mode));
    const Camera first = orbiting.scene().camera;
    Camera moved = first;
    moved.focal_point = first.focal_point + Vec3{9.0, 0.0, 7.0};  // the ball off centre
    moved.position = first.position + Vec3{9.0, 0.0, 7.0};
    RenderBuffers a;
    RenderBuffers b;
    RenderBuffers c;
    orbiting.render(&first, nullptr, {}, &a);
    const RgbaImage seen = orbiting.render(&moved, nullptr, {}, &b);
    const RgbaImage alone = fresh.render(&moved, nullptr, {}, &c);
    ASSERT_EQ(b.sparseness.size(), c.sparseness.size());
    int thinned = 0;
    for (std::size_t i = 0; i < b.sparseness.size(); ++i) {
      ASSERT_EQ(b.sparseness[i], c.sparseness[i]) << i;
      thinned += b.sparseness[i] < 1.0f ? 1 : 0;
    }
    EXPECT_GT(thinned, 100);
    // The first view thinned pixels the moved one does not.
    int onlyFirst = 0;
    for (std::size_t i = 0; i < a.sparseness.size(); ++i) {
      onlyFirst += a.sparseness[i] < 1.0f && b.sparseness[i] == 1.0f ? 1 : 0;
    }
    EXPECT_GT(onlyFirst, 20);
    for (std::size_t i = 0; i < seen.pixels.size(); ++i) {
      ASSERT_EQ(seen.pixels[i].a, alone.pixels[i].a) << i;
    }
  }
}

TEST(AImC, ObjectSpaceLeavesContextBehindTheFocusIdenticalToDvr) {
  // Context behind the ball only (the slab moved behind it).
  auto behind = [](Compositing mode) {
    Scene s = focusBehindSlab(mode);
    s.volumes[0] = std::shared_ptr<const Volume<float>>(field(48, 48, 48, 1.0, [](const Vec3& p) {
      const float ball = 1000.0f * sphereCoverage(p, 1.0, {0, 0, 0}, 8.0);
      const float slab = (p[1] > 12 && p[1] < 20) ? 300.0f : 0.0f;
      return std::max(ball, slab);
    }));
    return s;
  };
  Renderer object(behind(Compositing::AImCObject));
  Renderer image(behind(Compositing::AImCImage));
  Renderer dvr(behind(Compositing::None));
  const RgbaImage o = object.render();
  const RgbaImage im = image.render();
  const RgbaImage d = dvr.render();
  int suppressedByImageSpace = 0;
  for (std::size_t i = 0; i < d.pixels.size(); ++i) {
    ASSERT_NEAR(o.pixels[i].a, d.pixels[i].a, 1e-6f) << i;
    ASSERT_NEAR(o.pixels[i].g, d.pixels[i].g, 1e-6f) << i;
    suppressedByImageSpace += std::abs(im.pixels[i].a - d.pixels[i].a) > 1e-3f ? 1 : 0;
  }
  EXPECT_GT(suppressedByImageSpace, 50);  // image-space AImC also thins the context behind
}

TEST(AImC, ZeroImportanceSumsAreDefinedNotNan) {
  // Context of importance 0 alone on a ray: sum I w = 0 there -> S = 1 (no suppression).
  Scene s = focusBehindSlab(Compositing::AImCImage);
  s.objects[0].importance = 0.0;
  Renderer r(std::move(s));
  RenderBuffers buf;
  const RgbaImage img = r.render(nullptr, nullptr, {}, &buf);
  for (float v : buf.sparseness) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
  EXPECT_EQ(buf.sparseness[0], 1.0f);  // corner pixel: slab only, importance 0
  for (const Rgba& p : img.pixels)
    ASSERT_TRUE(std::isfinite(p.a) && std::isfinite(p.r));
  // Every importance zero: no focus, plain DVR.
  Scene z = focusBehindSlab(Compositing::AImCImage);
  z.objects[0].importance = z.objects[1].importance = 0.0;
  Renderer zr(std::move(z));
  EXPECT_EQ(zr.plan().passes, (std::vector<Pass>{Pass::Prepare, Pass::MainCast}));
}

TEST(Sparseness, SchemesThinTheContextInTheirOwnWay) {
  double alphaAtCentre[3];
  int k = 0;
  for (Sparseness scheme :
       {Sparseness::Opacity, Sparseness::OpacitySaturation, Sparseness::ScreenDoor}) {
    Scene s = focusBehindSlab(Compositing::AImCImage);
    s.objects[0].sparseness = scheme;
    s.objects[1].tf = step(500, 0, 0, 0, 0.0005);  // nearly invisible, but it has a footprint
    s.objects[1].importance = 1.0;
    Renderer r(std::move(s));
    const RgbaImage img = r.render();
    alphaAtCentre[k++] = static_cast<double>(img.at(24, 24).a);
    // Outside every footprint the context is dense: no ball there, S = 1.
    EXPECT_GT(img.at(2, 2).a, 0.8f);
  }
  EXPECT_LT(alphaAtCentre[0], 0.5);
  EXPECT_NEAR(alphaAtCentre[0], alphaAtCentre[1], 1e-5);  // same opacity, other colour
  EXPECT_LT(alphaAtCentre[2], 0.8);
}

TEST(Sparseness, VolumeThinningKeepsTheStrongestGradientsFirst) {
  // A context shell with a soft inner gradient: thinning at S keeps about the top S of voxels.
  Scene s = focusBehindSlab(Compositing::AImCImage);
  s.objects[0].sparseness = Sparseness::Thinning;
  s.objects[1].tf = step(500, 0, 0, 0, 0.0005);
  Renderer thin(s);
  s.objects[0].sparseness = Sparseness::Opacity;
  s.compositing = Compositing::None;
  Renderer dense(s);
  const float a = thin.render().at(24, 24).a;
  const float d = dense.render().at(24, 24).a;
  EXPECT_LT(a, d);     // the context in front of the focus is thinned ...
  EXPECT_GT(a, 0.0f);  // ... not removed: the strongest gradients (slab faces) remain
}

TEST(MImP, FastBrickCutOutCoversTheExactFootprint) {
  Scene exact = focusBehindSlab(Compositing::MImPConical);
  Scene fast = exact;
  fast.effects.fast_cutout = true;
  Renderer re(std::move(exact));
  Renderer rf(std::move(fast));
  RenderBuffers be;
  RenderBuffers bf;
  re.render(nullptr, nullptr, {}, &be);
  const RgbaImage img = rf.render(nullptr, nullptr, {}, &bf);
  int footprint = 0;
  for (std::size_t i = 0; i < be.cut_depth.size(); ++i) {
    if (std::isfinite(be.cut_depth[i]) && std::isfinite(bf.cut_depth[i])) {
      ++footprint;
    }
  }
  int exactPixels = 0;
  for (float e : be.cut_depth)
    exactPixels += std::isfinite(e) ? 1 : 0;
  EXPECT_EQ(footprint, exactPixels);  // the brick boxes enclose the exact cut
  EXPECT_GT(img.at(24, 24).r, 0.5f);  // and the focus shows through
}

}  // namespace
}  // namespace idv::importance

TEST(NearestSeed, ExactEuclideanAgainstBruteForce) {
  // Random masks of several densities and shapes (1 x n, n x 1, square, empty): the returned
  // seed is a seed and as near as the nearest one found by brute force, to the exact distance.
  std::mt19937 rng(3);
  for (const auto& [w, h, density] :
       {std::tuple{1, 17, 0.2}, std::tuple{23, 1, 0.1}, std::tuple{31, 29, 0.01},
        std::tuple{40, 33, 0.3}, std::tuple{64, 48, 0.002}, std::tuple{12, 12, 0.0}}) {
    std::bernoulli_distribution coin(density);
    std::vector<bool> seed(static_cast<std::size_t>(w * h));
    for (std::size_t i = 0; i < seed.size(); ++i) {
      seed[i] = coin(rng);
    }
    const std::vector<int> nearest = idv::importance::nearestSeed(w, h, seed);
    ASSERT_EQ(nearest.size(), seed.size());
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        long best = -1;
        for (int q = 0; q < w * h; ++q) {
          if (seed[static_cast<std::size_t>(q)]) {
            const long dx = x - q % w, dy = y - q / w;
            best = best < 0 ? dx * dx + dy * dy : std::min(best, dx * dx + dy * dy);
          }
        }
        const int got = nearest[static_cast<std::size_t>(x + w * y)];
        if (best < 0) {
          ASSERT_EQ(got, -1);
          continue;
        }
        ASSERT_GE(got, 0);
        ASSERT_TRUE(seed[static_cast<std::size_t>(got)]);
        const long dx = x - got % w, dy = y - got / w;
        ASSERT_EQ(dx * dx + dy * dy, best) << w << "x" << h << " at " << x << "," << y;
      }
    }
  }
}
