// The compositing rules of the thesis (../shared/seed/, Sec. 3.2 and 4.1-4.3) checked on
// scenes with closed-form answers: summation as a line integral, levels of sparseness that
// do not depend on the sampling distance, a screen door keeping the fraction S, style levels
// that blend instead of switching, cool-to-warm shading over its whole range, a placed light.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "../../importance/src/Sparseness.h"
#include "RenderTestScenes.h"
#include "idv/importance/Renderer.h"
#include "idv/phantoms/AnalyticScenes.h"

namespace idv::importance {
namespace {

using namespace test;

/// A slab of value 100 between y = -t/2 and t/2 (t whole voxels of 1 mm), 0 elsewhere, seen
/// along +y through summation normalised over [0, 100] and 100 mm.
Scene summationSlab(int voxels) {
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(32, 48, 32, 1.0, [voxels](const Vec3& p) {
        const double half = 0.5 * voxels;
        return std::abs(p[1]) < half ? 100.0f : 0.0f;
      })));
  SceneObject o = object("slab", everything(), 1.0, step(50, 1, 1, 1, 0.1));
  o.style = Style::Summation;
  o.summation_lo = 0.0;
  o.summation_hi = 100.0;
  o.summation_length_mm = 100.0;
  s.objects.push_back(o);
  s.camera = orthoFront(16, 8.0);
  s.sample_distance_mm = 0.25;
  return s;
}

TEST(Summation, TwiceTheThicknessGivesTwiceTheIntegral) {
  // field() centres the grid: voxel centres at half-integers along y for an even count, so a
  // slab of t voxels is t mm of value 100 with one-voxel trilinear ramps: its integral is t mm.
  const RgbaImage thin = Renderer(summationSlab(10)).render();
  const RgbaImage thick = Renderer(summationSlab(20)).render();
  const Rgba& a = thin.pixels[thin.pixels.size() / 2 + 8];
  const Rgba& b = thick.pixels[thick.pixels.size() / 2 + 8];
  EXPECT_NEAR(a.r, 0.10f, 0.003f);  // 10 mm of the normalised value 1 over 100 mm
  EXPECT_NEAR(b.r, 0.20f, 0.003f);
  EXPECT_NEAR(b.r / a.r, 2.0f, 0.04f);
  EXPECT_FLOAT_EQ(a.r, a.g);  // grey
  EXPECT_FLOAT_EQ(a.r, a.a);
}

TEST(Summation, ThroughTheTransferFunctionTakesItsColourAtTheIntegral) {
  Scene s = summationSlab(20);
  s.objects[0].summation_grey = false;
  s.objects[0].tf = TransferFunction({{0, 0, 0, 1, 0.1}, {100, 1, 0, 0, 0.1}}, 1.0);
  const RgbaImage img = Renderer(s).render();
  const Rgba& p = img.pixels[img.pixels.size() / 2 + 8];
  // I = 0.2: the colour at value 20 (0.2 red, 0.8 blue), opacity 0.2, premultiplied.
  EXPECT_NEAR(p.a, 0.2f, 0.004f);
  EXPECT_NEAR(p.r / p.a, 0.2f, 0.02f);
  EXPECT_NEAR(p.b / p.a, 0.8f, 0.02f);
}

/// A dense context slab (opacity 0.9 per mm) in front of a focus ball, image-space AImC.
Scene denseSlabBeforeBall(double sampleMm) {
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(48, 48, 48, 1.0, [](const Vec3& p) {
        const float ball = 1000.0f * sphereCoverage(p, 1.0, {0, 0, 0}, 8.0);
        const float slab = (p[1] > -20 && p[1] < -12) ? 300.0f : 0.0f;
        return std::max(ball, slab);
      })));
  ObjectSource slab;  // a box around the slab: no voxel of the ball's rim falls in it
  slab.kind = ObjectSource::Kind::Box;
  slab.a = {-30, -21, -30};
  slab.b = {30, -11, 30};
  s.objects.push_back(
      object("slab", slab, 0.2,
             TransferFunction({{0, .7, .7, .7, 0}, {250, .7, .7, .7, .9}, {350, .7, .7, .7, .9}})));
  s.objects.push_back(object("ball", sphere({0, 0, 0}, 9.5), 1.0, step(500, 1, 0, 0, 0.3)));
  s.compositing = Compositing::AImCImage;
  s.camera = orthoFront(48, 24.0);
  s.sample_distance_mm = sampleMm;
  return s;
}

TEST(AImC, TheImageDoesNotDependOnTheSamplingDistance) {
  RenderOptions o;
  o.jitter = false;
  const RgbaImage ref = Renderer(denseSlabBeforeBall(0.25)).render(nullptr, nullptr, o);
  for (const double h : {0.5, 1.0}) {
    const RgbaImage img = Renderer(denseSlabBeforeBall(h)).render(nullptr, nullptr, o);
    float worst = 0.0f;
    // The centre of the ball's footprint: S_slab = 0.2 / 1.2 over its whole 8 mm.
    for (int y = 20; y < 28; ++y) {
      for (int x = 20; x < 28; ++x) {
        const std::size_t i = static_cast<std::size_t>(x + 48 * y);
        worst = std::max({worst, std::abs(img.pixels[i].r - ref.pixels[i].r),
                          std::abs(img.pixels[i].g - ref.pixels[i].g)});
      }
    }
    // Scaling the step-corrected opacity instead made the slab's transmittance 0.09 at 0.25 mm
    // and 0.27 at 1 mm steps (0.85^8 with S on the reference opacity, at any step).
    EXPECT_LT(worst, 0.01f) << "sample distance " << h << " mm";
  }
}

TEST(ScreenDoor, TheFractionKeptIsTheLevelOfSparseness) {
  float last = -1.0f;
  for (int n = 1; n <= 9; ++n) {
    const float S = 0.1f * static_cast<float>(n);
    const float q = detail::screenDoorPlaneFraction(S);
    EXPECT_GT(q, last);  // denser lattices for denser levels
    last = q;
    EXPECT_NEAR(3.0f * q * q - 2.0f * q * q * q, S, 1e-5f);
    long kept = 0;
    constexpr long kN = 128;
    for (long k = 0; k < kN; ++k) {
      for (long j = 0; j < kN; ++j) {
        for (long i = 0; i < kN; ++i) {
          kept += detail::screenDoorKeeps(i, j, k, q) ? 1 : 0;
        }
      }
    }
    EXPECT_NEAR(static_cast<double>(kept) / static_cast<double>(kN * kN * kN), S, 0.012)
        << "S = " << S;
  }
  EXPECT_EQ(detail::screenDoorPlaneFraction(1.0f), 1.0f);
  EXPECT_NEAR(detail::screenDoorPlaneFraction(0.0f), 0.0f, 1e-6f);
}

/// The slab of denseSlabBeforeBall with Style sparseness (MIP when sparse) at importance I_c
/// in front of the focus ball of importance 1: S = I_c / (I_c + 1) over the ball's footprint
/// (above 0.5 where the slab is the more important).
RgbaImage styleLevel(double slabImportance) {
  Scene s = denseSlabBeforeBall(0.5);
  s.objects[0].tf =
      TransferFunction({{0, .7, .7, .7, 0}, {250, .7, .7, .7, .3}, {350, .2, .9, .2, .3}});
  s.objects[0].importance = slabImportance;
  s.objects[0].sparseness = Sparseness::Style;
  s.objects[0].sparse_style = Style::MIP;
  s.objects[1].focus = true;  // the ball stays the focus when the slab is the more important
  RenderOptions o;
  o.jitter = false;
  return Renderer(s).render(nullptr, nullptr, o);
}

float centreDifference(const RgbaImage& a, const RgbaImage& b) {
  float worst = 0.0f;
  for (int y = 20; y < 28; ++y) {
    for (int x = 20; x < 28; ++x) {
      const std::size_t i = static_cast<std::size_t>(x + 48 * y);
      worst = std::max({worst, std::abs(a.pixels[i].r - b.pixels[i].r),
                        std::abs(a.pixels[i].g - b.pixels[i].g),
                        std::abs(a.pixels[i].a - b.pixels[i].a)});
    }
  }
  return worst;
}

TEST(StyleSparseness, StylesBlendAcrossTheLevelsInsteadOfSwitching) {
  EXPECT_EQ(detail::sparseStyleWeight(0.8f), 0.0f);
  EXPECT_EQ(detail::sparseStyleWeight(0.2f), 1.0f);
  EXPECT_NEAR(detail::sparseStyleWeight(0.5f), 0.5f, 1e-6f);
  // S from 0.3 to 0.7 in steps of 0.05 (I_c = S / (1 - S)): the styles change gradually, no
  // pair of neighbouring levels holds much of the change (a hard switch at S = 0.5 put most
  // of it between 0.5 and 0.55), and the ends differ.
  std::vector<RgbaImage> levels;
  for (int k = 0; k <= 8; ++k) {
    const double S = 0.3 + 0.05 * k;
    levels.push_back(styleLevel(S / (1.0 - S)));
  }
  const float ends = centreDifference(levels.front(), levels.back());
  float steepest = 0.0f;
  for (std::size_t k = 1; k < levels.size(); ++k) {
    steepest = std::max(steepest, centreDifference(levels[k - 1], levels[k]));
  }
  EXPECT_GT(ends, 0.2f);
  EXPECT_LT(steepest, 0.25f * ends);  // measured: 0.09 of 0.5
}

/// A value ramp filling the volume along y (40 per mm, rising or falling along the view),
/// white, tone-shaded: every sample has N.L = +1 or -1.
RgbaImage toneRamp(double slope) {
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(24, 24, 24, 1.0, [slope](const Vec3& p) {
        return static_cast<float>(500.0 + slope * p[1]);
      })));
  SceneObject o = object(
      "ramp", everything(), 1.0,
      TransferFunction(
          {{0, 1, 1, 1, 0}, {300, 1, 1, 1, 0.05}, {700, 1, 1, 1, 0.05}, {1000, 1, 1, 1, 0}}, 1.0));
  o.shaded = true;
  s.objects.push_back(o);
  s.effects.tone_shading = true;
  s.camera = orthoFront(12, 6.0);
  s.sample_distance_mm = 0.5;
  return Renderer(s).render();
}

TEST(ToneShading, SpansTheWholeCoolToWarmRange) {
  // Gradient along the view (N.L = 1): warm (0.8, 0.8, 0.5); against it (N.L = -1): cool
  // (0.25, 0.25, 0.8). Clamping N.L at 0 left the cool end at the middle (0.525, 0.525, 0.65).
  const RgbaImage warm = toneRamp(40.0);
  const RgbaImage cool = toneRamp(-40.0);
  const Rgba& w = warm.pixels[6 + 12 * 6];
  const Rgba& c = cool.pixels[6 + 12 * 6];
  ASSERT_GT(w.a, 0.1f);
  ASSERT_GT(c.a, 0.1f);
  EXPECT_NEAR(w.b / w.r, 0.5f / 0.8f, 0.01f);
  EXPECT_NEAR(c.b / c.r, 0.8f / 0.25f, 0.05f);
}

/// A shaded ball seen from the front, lit from `azimuth` degrees.
RgbaImage litBall(double azimuth) {
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(40, 40, 40, 1.0, [](const Vec3& p) {
        return 1000.0f * sphereCoverage(p, 1.0, {0, 0, 0}, 14.0);
      })));
  SceneObject o = object("ball", everything(), 1.0, step(500, 1, 1, 1, 1.0));
  o.shaded = true;
  s.objects.push_back(o);
  s.effects.light_azimuth_deg = azimuth;
  s.camera = orthoFront(40, 20.0);
  s.sample_distance_mm = 0.5;
  return Renderer(s).render();
}

double halfBrightness(const RgbaImage& img, bool right) {
  double sum = 0.0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = right ? img.width / 2 : 0; x < (right ? img.width : img.width / 2); ++x) {
      sum += static_cast<double>(img.pixels[static_cast<std::size_t>(x + img.width * y)].r);
    }
  }
  return sum;
}

TEST(Light, APlacedLightShadesTheSideItFacesAndTheHeadlightIsSymmetric) {
  const RgbaImage head = litBall(0.0);
  EXPECT_NEAR(halfBrightness(head, true) / halfBrightness(head, false), 1.0, 0.02);
  const RgbaImage right = litBall(60.0);
  EXPECT_GT(halfBrightness(right, true), 1.3 * halfBrightness(right, false));
  const RgbaImage left = litBall(-60.0);
  EXPECT_GT(halfBrightness(left, false), 1.3 * halfBrightness(left, true));
}

/// The thesis's example (Fig. 4.14): a cube (importance 1) inside an inner sphere inside an
/// outer sphere, MImP cylindrical; `inner` is the inner sphere's importance.
Scene nestedSpheres(double inner) {
  static const auto shared = [] {
    phantoms::AnalyticScene a = phantoms::makeNestedSpheres(64);
    return std::make_pair(std::make_shared<const CtVolume>(std::move(a.values)),
                          std::make_shared<const LabelVolume>(std::move(a.labels)));
  }();
  Scene s;
  s.volumes.emplace_back(shared.first);
  s.labels = shared.second;
  ObjectSource l;
  l.kind = ObjectSource::Kind::Label;
  const double importance[] = {0.1, inner, 1.0};
  const double opacity[] = {0.3, 0.15, 0.6};
  for (std::uint16_t id : {1, 2, 3}) {
    l.label = id;
    s.objects.push_back(object(
        "o" + std::to_string(id), l, importance[id - 1],
        id == 3 ? step(50, 1, 0, 0, opacity[id - 1]) : step(50, 0.6, 0.6, 1, opacity[id - 1])));
  }
  s.objects[2].focus = true;
  s.compositing = Compositing::MImPCylindrical;
  s.effects.visibility = true;
  s.sample_distance_mm = 0.5;
  s.camera = Camera::framing(shared.first->geometry(), {1, -1, 0.6}, {0, 0, 1}, 96, 96);
  return s;
}

TEST(MImP, EachImportanceTierCutsTheLessImportantInFrontOfIt) {
  // Three levels: the cube (1.0) and the inner sphere (0.3) each make a cut-out buffer; the
  // outer sphere (0.1) is cut in front of the inner sphere, both in front of the cube. Exact
  // tier footprints (rays), so that the cut follows the inner sphere's silhouette.
  Scene exact = nestedSpheres(0.3);
  exact.effects.exact_tier_footprints = true;
  Renderer tiered(exact);
  ASSERT_EQ(tiered.plan().cut_tiers, (std::vector<float>{1.0f, 0.3f}));
  RenderStats st;
  RenderBuffers buf;
  const RgbaImage a = tiered.render(nullptr, &st, {.jitter = false}, &buf);
  ASSERT_EQ(st.cut_tiers.size(), 2u);
  EXPECT_DOUBLE_EQ(st.cut_tiers[0].importance, 1.0);
  EXPECT_NEAR(st.cut_tiers[1].importance, 0.3, 1e-6);
  EXPECT_GT(st.cut_tiers[0].footprint_pixels, 0);
  EXPECT_GT(st.cut_tiers[1].footprint_pixels, 2 * st.cut_tiers[0].footprint_pixels);
  // The inner sphere as unimportant as the outer one: one tier, the cube's cut alone.
  Renderer flat(nestedSpheres(0.1));
  EXPECT_TRUE(flat.plan().cut_tiers.empty());
  RenderStats fs;
  RenderBuffers fb;
  const RgbaImage b = flat.render(nullptr, &fs, {.jitter = false}, &fb);
  EXPECT_TRUE(fs.cut_tiers.empty());
  // Where the inner sphere projects, the outer sphere lost what lay in front of it; the inner
  // sphere gained; the cube, cut free in both, is as visible.
  EXPECT_LT(st.objects[0].visibility, 0.8 * fs.objects[0].visibility);
  EXPECT_GT(st.objects[1].visibility, 1.2 * fs.objects[1].visibility);
  EXPECT_NEAR(st.objects[2].visibility, fs.objects[2].visibility, 0.01 * fs.objects[2].visibility);
  EXPECT_GT(st.samples_cut, fs.samples_cut);
  // Per pixel: the outer sphere's visibility falls only where the inner sphere projects.
  const std::size_t nObj = 3;
  int fell = 0;
  int outside = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const bool innerHere = fb.visibility[i * nObj + 1] > 0.0f;
    const float outerT = buf.visibility[i * nObj + 0];
    const float outerF = fb.visibility[i * nObj + 0];
    if (!innerHere && outerF > 0.0f) {
      ++outside;
      EXPECT_NEAR(outerT, outerF, 1e-6f) << "pixel " << i;
    } else if (innerHere && outerT < outerF - 0.02f) {
      ++fell;
    }
  }
  EXPECT_GT(outside, 100);
  EXPECT_GT(fell, st.cut_tiers[1].footprint_pixels / 4);

  // The default: the lower tier's footprint from its bricks' boxes -- larger, the same order.
  Renderer boxes(nestedSpheres(0.3));
  RenderStats bs;
  (void)boxes.render(nullptr, &bs, {.jitter = false});
  ASSERT_EQ(bs.cut_tiers.size(), 2u);
  EXPECT_EQ(bs.cut_tiers[0].footprint_pixels, st.cut_tiers[0].footprint_pixels);
  EXPECT_GE(bs.cut_tiers[1].footprint_pixels, st.cut_tiers[1].footprint_pixels);
  EXPECT_LT(bs.objects[0].visibility, 0.8 * fs.objects[0].visibility);
  EXPECT_GT(bs.objects[1].visibility, 1.2 * fs.objects[1].visibility);
  EXPECT_NEAR(bs.objects[2].visibility, fs.objects[2].visibility, 0.01 * fs.objects[2].visibility);
}

}  // namespace
}  // namespace idv::importance
