// Visibility evaluation (Sec. 5.1), local VPImC (Eq. 5.1) and global VPImC (Eq. 5.2) on
// analytic scenes, with the thesis's cases and the zero cases, asserting the numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "RenderTestScenes.h"
#include "idv/core/Errors.h"
#include "idv/importance/BestView.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/VisibilityBalance.h"

namespace idv::importance {
namespace {

using namespace test;

/// Orthographic camera on a circle around z at angle `deg` from anterior.
Camera orbit(double deg, int size, double halfHeight) {
  Camera c = orthoFront(size, halfHeight);
  const double a = deg * 3.14159265358979323846 / 180.0;
  c.position = {300.0 * std::sin(a), -300.0 * std::cos(a), 0.0};
  return c;
}

const ObjectVisibility& find(const RenderStats& st, const std::string& name) {
  for (const auto& o : st.objects) {
    if (o.name == name) {
      return o;
    }
  }
  throw std::runtime_error("no object " + name);
}

/// A slab (value 100) in front of a sphere (value 200, radius 8 mm at the origin).
Scene slabAndSphere(double slabOpacityPerMm, double slabFrom, double slabTo) {
  Scene s;
  s.volumes.emplace_back(field(96, 96, 48, 1.0, [=](const Vec3& p) {
    if (norm(p) <= 8.0) {
      return 200.0f;
    }
    return p[1] >= slabFrom && p[1] <= slabTo && std::abs(p[0]) < 44.0 && std::abs(p[2]) < 22.0
               ? 100.0f
               : 0.0f;
  }));
  const TransferFunction tf({{50, 0.8, 0.8, 0.8, 0.0},
                             {60, 0.8, 0.8, 0.8, slabOpacityPerMm},
                             {140, 0.8, 0.8, 0.8, slabOpacityPerMm},
                             {150, 1.0, 0.2, 0.2, 0.9},
                             {1e6, 1.0, 0.2, 0.2, 0.9}},
                            1.0);
  s.objects = {object("context", everything(), 0.3, tf),
               object("focus", sphere({0, 0, 0}, 8.5), 1.0, tf)};
  s.sample_distance_mm = 0.5;
  s.camera = orthoFront(96, 24.0);
  return s;
}

TEST(Visibility, PerPixelVisibilitiesSumToThePixelOpacityAndMatchTheSlab) {
  Scene s = slabAndSphere(0.05, -30.0, -12.0);
  s.effects.visibility = true;
  Renderer r(s);
  EXPECT_TRUE(r.plan().has(Pass::Visibility));
  RenderStats st;
  const RgbaImage img = r.render(nullptr, &st, {.jitter = false});
  ASSERT_EQ(st.objects.size(), 2u);
  double alphaSum = 0.0;
  for (const Rgba& p : img.pixels) {
    alphaSum += static_cast<double>(p.a);
  }
  // Conservation: the objects' visibilities add up to the image's opacity.
  EXPECT_NEAR(st.objects[0].visibility + st.objects[1].visibility, alphaSum, 1e-3 * alphaSum);
  // The focus behind 18 mm of 0.05/mm: each of its pixels sees exp(-0.9) of it.
  const ObjectVisibility& f = find(st, "focus");
  EXPECT_GT(f.projected_area, 150);
  EXPECT_NEAR(f.normalised_visibility, std::exp(-0.9) * 0.97, 0.04);  // opaque sphere: ~0.97 of 1
  EXPECT_DOUBLE_EQ(f.normalised_visibility, f.visibility / static_cast<double>(f.projected_area));
}

TEST(Visibility, NoPassUnlessAsked) {
  Scene s = slabAndSphere(0.05, -30.0, -12.0);
  Renderer r(s);
  EXPECT_FALSE(r.plan().has(Pass::Visibility));
  EXPECT_FALSE(r.plan().has(Pass::VpimcLocal));
  RenderStats st;
  r.render(nullptr, &st);
  EXPECT_TRUE(st.objects.empty());
  s.compositing = Compositing::VPImCLocal;
  Renderer local(s);
  const auto& p = local.plan().passes;
  EXPECT_EQ(p, (std::vector<Pass>{Pass::Prepare, Pass::Footprint, Pass::Cutout, Pass::MainCast,
                                  Pass::VpimcLocal, Pass::Visibility}));
}

/// The sphere behind a wedge: thickness along y grows with x, from 4 mm at x = -44 to 30 mm at
/// x = +44 (value 100), so rotated views look through different thicknesses.
Scene wedgeAndSphere(double opacityPerMm) {
  Scene s = slabAndSphere(opacityPerMm, 0.0, 0.0);
  s.volumes.front() = field(96, 96, 48, 1.0, [](const Vec3& p) {
    if (norm(p) <= 8.0) {
      return 200.0f;
    }
    const double front = -16.0 - 4.0 - 26.0 * (p[0] + 44.0) / 88.0;
    return p[1] >= front && p[1] <= -12.0 && std::abs(p[0]) < 44.0 && std::abs(p[2]) < 22.0 ? 100.0f
                                                                                            : 0.0f;
  });
  return s;
}

std::vector<double> focusVisibilityOverViews(Compositing mode) {
  Scene s = wedgeAndSphere(0.1);
  s.compositing = mode;
  s.effects.visibility = true;
  Renderer r(s);
  std::vector<double> v;
  for (const double deg : {-40.0, -20.0, 0.0, 20.0, 40.0}) {
    const Camera c = orbit(deg, 96, 24.0);
    RenderStats st;
    r.render(&c, &st, {.jitter = false});
    v.push_back(find(st, "focus").visibility);
  }
  return v;
}

double relativeSpread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  double mean = 0.0;
  for (const double x : v) {
    mean += x / static_cast<double>(v.size());
  }
  return (*hi - *lo) / mean;
}

TEST(LocalVpimc, FocusVisibilityStaysConstantWhateverTheOccludersThickness) {
  // Views from 0 to 45 degrees look through the wedge where it is thicker and obliquely.
  const std::vector<double> vp = focusVisibilityOverViews(Compositing::VPImCLocal);
  const std::vector<double> aimc = focusVisibilityOverViews(Compositing::AImCImage);
  std::printf("focus visibility spread over 5 views: local VPImC %.2f%%, AImC %.2f%%\n",
              100.0 * relativeSpread(vp), 100.0 * relativeSpread(aimc));
  EXPECT_LT(relativeSpread(vp), 0.05) << "local VPImC";
  EXPECT_GT(relativeSpread(aimc), 0.10) << "AImC";
  EXPECT_GT(relativeSpread(aimc), 2.0 * relativeSpread(vp));
}

TEST(LocalVpimc, AverageOccluderOpacityBecomesTheTarget) {
  Scene s = slabAndSphere(0.1, -30.0, -12.0);
  s.compositing = Compositing::VPImCLocal;
  Renderer r(s);
  RenderStats st;
  const RgbaImage img = r.render(nullptr, &st, {.jitter = false});
  const LocalVpimcStats& lv = st.local_vpimc;
  EXPECT_NEAR(lv.target, 0.3 / 1.3, 1e-6);  // importances are floats in the caster
  EXPECT_NEAR(lv.alpha_avg, 1.0 - std::exp(-1.8), 0.02);
  EXPECT_NEAR(lv.scale, lv.target / lv.alpha_avg, 1e-12);
  EXPECT_GT(lv.footprint_pixels, 150);
  for (const Rgba& p : img.pixels) {
    ASSERT_TRUE(std::isfinite(p.a) && p.a >= 0.0f && p.a <= 1.0f);
  }
}

TEST(LocalVpimc, TransparentOccluderFullyOpaqueOccluderAndFocusOutOfView) {
  // alpha_avg = 0: nothing to rescale, scale 1, the focus as if alone.
  {
    Scene s = slabAndSphere(0.0, -30.0, -12.0);
    s.compositing = Compositing::VPImCLocal;
    Renderer r(s);
    RenderStats st;
    r.render(nullptr, &st, {.jitter = false});
    EXPECT_EQ(st.local_vpimc.alpha_avg, 0.0);
    EXPECT_EQ(st.local_vpimc.scale, 1.0);
    EXPECT_NEAR(find(st, "focus").normalised_visibility, 0.97, 0.03);
  }
  // A fully opaque occluder (opacity 1 per mm): its average becomes S_o, so the focus keeps
  // 1 - S_o of its visibility instead of none.
  {
    Scene s = slabAndSphere(1.0, -30.0, -12.0);
    s.compositing = Compositing::VPImCLocal;
    Renderer r(s);
    RenderStats st;
    r.render(nullptr, &st, {.jitter = false});
    EXPECT_NEAR(st.local_vpimc.alpha_avg, 1.0, 1e-3);
    EXPECT_NEAR(find(st, "focus").normalised_visibility, (1.0 - 0.3 / 1.3) * 0.97, 0.03);
  }
  // The focus outside the view: empty footprint, no correction, zero focus visibility.
  {
    Scene s = slabAndSphere(0.1, -30.0, -12.0);
    s.compositing = Compositing::VPImCLocal;
    Renderer r(s);
    Camera c = orthoFront(64, 6.0);
    c.focal_point = {30.0, 0.0, 0.0};
    c.position = {30.0, -300.0, 0.0};
    RenderStats st;
    const RgbaImage img = r.render(&c, &st, {.jitter = false});
    EXPECT_EQ(st.local_vpimc.footprint_pixels, 0);
    EXPECT_EQ(st.local_vpimc.scale, 1.0);
    EXPECT_EQ(find(st, "focus").visibility, 0.0);
    EXPECT_EQ(find(st, "focus").normalised_visibility, 0.0);
    for (const Rgba& p : img.pixels) {
      ASSERT_TRUE(std::isfinite(p.a));
    }
  }
}

/// The thesis's orange (Fig. 5.6): rind (shell), pulp, seeds; values 100, 200, 300.
Scene orange() {
  std::vector<Vec3> seeds;  // eight seeds on a ring around the core, as in a cut orange
  for (int n = 0; n < 8; ++n) {
    const double a = n * 3.14159265358979323846 / 4.0;
    seeds.push_back({11.0 * std::cos(a), 3.0 * std::sin(2.0 * a), 11.0 * std::sin(a)});
  }
  Scene s;
  s.volumes.emplace_back(field(64, 64, 64, 1.0, [&](const Vec3& p) {
    const double r = norm(p);
    if (r > 26.0) {
      return 0.0f;
    }
    for (const Vec3& c : seeds) {
      if (norm(p - c) <= 4.0) {
        return 300.0f;
      }
    }
    return r > 22.0 ? 100.0f : 200.0f;
  }));
  ObjectSource rind;
  rind.kind = ObjectSource::Kind::IntensityRange;
  rind.lo = 90;
  rind.hi = 110;
  ObjectSource pulp = rind;
  pulp.lo = 190;
  pulp.hi = 210;
  ObjectSource seed = rind;
  seed.lo = 290;
  seed.hi = 310;
  // Sparse to start with (as Fig. 5.6 a): the balance sets the ratios, the scale-up densifies.
  const TransferFunction tf({{50, 1.0, 0.6, 0.1, 0.0},
                             {60, 1.0, 0.6, 0.1, 0.02},
                             {140, 1.0, 0.6, 0.1, 0.02},
                             {160, 1.0, 0.8, 0.3, 0.01},
                             {240, 1.0, 0.8, 0.3, 0.01},
                             {260, 0.9, 0.9, 0.6, 0.08},
                             {1e6, 0.9, 0.9, 0.6, 0.08}},
                            1.0);
  s.objects = {object("rind", rind, 1.0, tf), object("pulp", pulp, 2.0, tf),
               object("seeds", seed, 0.5, tf)};
  s.compositing = Compositing::VPImCGlobal;
  s.sample_distance_mm = 0.5;
  s.camera = orthoFront(64, 30.0);
  s.effects.vpimc_epsilon = 0.01;
  s.effects.vpimc_downsample = 1;
  return s;
}

TEST(GlobalVpimc, OrangeReachesTwoSeventhsFourSeventhsOneSeventhAndScalesUp) {
  Renderer r(orange());
  const BalanceReport rep = balanceVisibility(r);
  EXPECT_TRUE(rep.converged) << rep.stop_reason << ", residual " << rep.residual;
  EXPECT_EQ(rep.stop_reason, "converged");
  ASSERT_EQ(rep.shares.size(), 3u);
  EXPECT_NEAR(rep.shares[0], 2.0 / 7.0, 0.01);
  EXPECT_NEAR(rep.shares[1], 4.0 / 7.0, 0.01);
  EXPECT_NEAR(rep.shares[2], 1.0 / 7.0, 0.01);
  EXPECT_LE(rep.residual, 0.01);
  EXPECT_GT(rep.absolute_sum, rep.absolute_sum_balanced);
  EXPECT_GE(rep.scale_up_steps, 1);
  EXPECT_LE(rep.iterations, 40 + 8 * 11);  // balancing cap, then up to 8 scale-ups of 11 renders
  // The renderer keeps the balanced scales: a fresh render shows the same shares.
  RenderStats st;
  r.render(nullptr, &st, {.downsample = 1, .jitter = false});
  double sum = 0.0;
  for (const auto& o : st.objects) {
    sum += o.visibility;
  }
  EXPECT_NEAR(st.objects[1].visibility / sum, 4.0 / 7.0, 0.012);
}

Scene bodyAndOrgan(bool normalised) {
  Scene s;
  s.volumes.emplace_back(field(64, 64, 64, 1.0, [](const Vec3& p) {
    const double r = norm(p);
    return r <= 8.0 ? 200.0f : r <= 28.0 ? 100.0f : 0.0f;
  }));
  const TransferFunction tf({{50, 0.9, 0.7, 0.6, 0.0},
                             {60, 0.9, 0.7, 0.6, 0.03},
                             {150, 0.9, 0.2, 0.2, 0.3},
                             {1e6, 0.9, 0.2, 0.2, 0.3}},
                            1.0);
  s.objects = {object("body", everything(), 1.0, tf),
               object("organ", sphere({0, 0, 0}, 8.5), 1.0, tf)};
  s.compositing = Compositing::VPImCGlobal;
  s.effects.vpimc_normalised = normalised;
  s.effects.vpimc_downsample = 1;
  s.sample_distance_mm = 0.5;
  s.camera = orthoFront(64, 30.0);
  return s;
}

TEST(GlobalVpimc, BodyAndOrganEqualImportanceNormalisedAndNot) {
  std::vector<double> organScale;
  for (const bool normalised : {false, true}) {
    Renderer r(bodyAndOrgan(normalised));
    const BalanceReport rep = balanceVisibility(r);
    EXPECT_TRUE(rep.converged) << (normalised ? "normalised: " : "plain: ") << rep.stop_reason;
    EXPECT_NEAR(rep.shares[0], 0.5, 0.01);
    EXPECT_NEAR(rep.shares[1], 0.5, 0.01);
    organScale.push_back(rep.scales[1] / rep.scales[0]);
  }
  // Equal totals need a far denser organ than equal per-pixel visibility does.
  EXPECT_GT(organScale[0], 1.5 * organScale[1]);
}

TEST(GlobalVpimc, AMovedCameraIsRebalancedAndAWarmStartNeedsFewerRenders) {
  // The wedge is thicker on one side: visibility shares change as the camera orbits.
  Scene s = wedgeAndSphere(0.1);
  s.compositing = Compositing::VPImCGlobal;
  s.effects.vpimc_downsample = 1;
  Renderer r(s);
  const Camera a = orbit(-30.0, 96, 24.0);
  const BalanceReport first = balanceVisibility(r, &a);
  ASSERT_TRUE(first.converged) << first.stop_reason;
  int warmRenders = 0;
  int coldRenders = 0;
  BalanceReport last = first;
  for (const double deg : {-10.0, 10.0, 30.0}) {
    const Camera c = orbit(deg, 96, 24.0);
    // The last view's scales no longer hold here (visibility is view-dependent) ...
    RenderStats st;
    r.render(&c, &st, {.downsample = 1, .jitter = false});
    const double sum = st.objects[0].visibility + st.objects[1].visibility;
    const double target = 1.0 / 1.3;  // focus 1.0 against context 0.3
    const double stale = std::abs(st.objects[1].visibility / sum - target);
    // ... a warm start from them balances again in fewer renders than a cold one.
    const BalanceReport warm = balanceVisibility(r, &c, 2, &last);
    EXPECT_TRUE(warm.converged) << deg << ": " << warm.stop_reason;
    EXPECT_TRUE(warm.warm_start);
    EXPECT_LE(warm.residual, warm.epsilon);
    EXPECT_NEAR(warm.shares[1], target, 0.011);
    if (deg == -10.0) {
      EXPECT_GT(stale, warm.epsilon);  // the first move of 20 degrees breaks the balance
    }
    Renderer fresh(s);
    const BalanceReport cold = balanceVisibility(fresh, &c);
    EXPECT_TRUE(cold.converged) << deg << ": " << cold.stop_reason;
    warmRenders += warm.iterations;
    coldRenders += cold.iterations;
    last = warm;
  }
  EXPECT_LT(2 * warmRenders, coldRenders) << "warm " << warmRenders << ", cold " << coldRenders;
}

TEST(GlobalVpimc, UnreachableAndDegenerateTargetsEndCleanly) {
  // An object with no samples (a sphere outside the volume) is unreachable, the rest balances.
  {
    Scene s = bodyAndOrgan(false);
    s.objects.push_back(object("nowhere", sphere({500, 0, 0}, 5.0), 1.0, s.objects[0].tf));
    Renderer r(s);
    const BalanceReport rep = balanceVisibility(r);
    ASSERT_EQ(rep.unreachable.size(), 1u);
    EXPECT_EQ(rep.unreachable[0], "nowhere");
    EXPECT_TRUE(rep.converged);
    EXPECT_EQ(rep.targets[2], 0.0);
    EXPECT_NEAR(rep.shares[0] + rep.shares[1], 1.0, 1e-9);
  }
  // All importances zero: no target; scales untouched, a clear reason.
  {
    Scene s = bodyAndOrgan(false);
    s.objects[0].importance = 0.0;
    s.objects[1].importance = 0.0;
    Renderer r(s);
    const BalanceReport rep = balanceVisibility(r);
    EXPECT_FALSE(rep.converged);
    EXPECT_NE(rep.stop_reason.find("all importances are zero"), std::string::npos);
    EXPECT_EQ(rep.scales, (std::vector<double>{1.0, 1.0}));
  }
  // A fully hidden object (behind an opaque body) cannot reach its share: the iteration cap
  // ends it with the residual reported, never a NaN.
  {
    Scene s = bodyAndOrgan(false);
    s.objects[0].tf =
        TransferFunction({{50, 1, 1, 1, 0.0}, {60, 1, 1, 1, 1.0}, {1e6, 1, 1, 1, 1.0}}, 1.0);
    s.effects.vpimc_max_iterations = 6;
    Renderer r(s);
    const BalanceReport rep = balanceVisibility(r);
    EXPECT_LE(rep.iterations, 6);
    EXPECT_TRUE(std::isfinite(rep.residual));
    for (const double x : rep.scales) {
      EXPECT_TRUE(std::isfinite(x) && x > 0.0);
    }
    if (!rep.converged) {
      EXPECT_EQ(rep.stop_reason, "iteration cap");
      EXPECT_GT(rep.residual, rep.epsilon);
    }
  }
}

}  // namespace
}  // namespace idv::importance

namespace idv::importance {
namespace {

TEST(BestView, TwentySixDirectionsAndAViewAroundTheOccluder) {
  const auto d = sphereDirections26();
  ASSERT_EQ(d.size(), 26u);
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(norm(d[i]), 1.0, 1e-12);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GT(norm(d[i] - d[j]), 0.5);
    }
  }
  // An opaque plate covers the focus from the anterior half (-y): the best view must come from
  // behind or the side, where the focus is seen whole.
  Scene s;
  s.volumes.emplace_back(field(64, 64, 64, 1.0, [](const Vec3& p) {
    if (norm(p) <= 6.0) {
      return 200.0f;
    }
    return p[1] > -16.0 && p[1] < -10.0 && std::abs(p[0]) < 30.0 && std::abs(p[2]) < 30.0 ? 100.0f
                                                                                          : 0.0f;
  }));
  const TransferFunction tf({{50, 0.8, 0.8, 0.8, 0.0},
                             {60, 0.8, 0.8, 0.8, 1.0},
                             {140, 0.8, 0.8, 0.8, 1.0},
                             {150, 1.0, 0.2, 0.2, 0.8},
                             {1e6, 1.0, 0.2, 0.2, 0.8}},
                            1.0);
  s.objects = {object("plate", everything(), 0.2, tf),
               object("focus", sphere({0, 0, 0}, 6.5), 1.0, tf)};
  s.camera = orthoFront(64, 32.0);
  s.sample_distance_mm = 1.0;
  EXPECT_EQ(focusCentre(s), (Vec3{0, 0, 0}));
  const BestViewResult r = bestView(s, focusCentre(s), {.size = 48});
  EXPECT_EQ(r.scored.size(), 26u + 16u);
  EXPECT_GT(r.best.direction[1], -0.3) << "best view looks through the plate";
  EXPECT_GT(r.best.focus_visibility, 0.0);
  // The anterior view scores lower than the best.
  for (const ViewScore& v : r.scored) {
    if (v.direction[1] < -0.99) {
      EXPECT_LT(v.score, r.best.score);
      EXPECT_LT(v.focus_visibility, 0.2 * r.best.focus_visibility);
    }
  }
  EXPECT_NEAR(norm(r.camera.focal_point), 0.0, 1e-9);
  // A scene without focus has no best view.
  Scene none = s;
  none.objects.pop_back();
  EXPECT_THROW(bestView(none, {0, 0, 0}), InputError);
}

}  // namespace
}  // namespace idv::importance
