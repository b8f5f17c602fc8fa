// The ray caster against closed forms, and the render plan against the scene.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "RenderTestScenes.h"
#include "idv/core/Errors.h"
#include "idv/importance/Renderer.h"

namespace idv::importance {
namespace {

using namespace test;

Scene slabScene(int nz, double spacing, double opacityPerMm, double step) {
  Scene s;
  s.volumes.emplace_back(std::shared_ptr<const Volume<float>>(
      field(8, nz, 8, spacing, [](const Vec3&) { return 1.0f; })));
  s.objects.push_back(
      object("slab", everything(), 1.0, TransferFunction::constant(1, 1, 1, opacityPerMm, 1.0)));
  s.camera = orthoFront(8, 2.0);
  s.sample_distance_mm = step;
  return s;
}

TEST(RayCaster, HomogeneousSlabTransmittanceIsBeerLambertForAnyStep) {
  const double alpha0 = 0.05;  // per mm
  const double tau = -std::log(1.0 - alpha0);
  for (const auto& [nz, spacing] : {std::pair{10, 1.0}, std::pair{27, 1.0}, std::pair{13, 0.7}}) {
    const double thickness = nz * spacing;  // the voxel box along the ray
    for (double step : {0.25, 0.3, 0.5, 1.0, 2.0, 3.7}) {
      Renderer r(slabScene(nz, spacing, alpha0, step));
      const RgbaImage img = r.render();
      const double expected = 1.0 - std::exp(-tau * thickness);
      for (const Rgba& p : img.pixels) {
        ASSERT_NEAR(p.a, expected, 1e-3) << "thickness " << thickness << " step " << step;
        ASSERT_NEAR(p.r, expected, 1e-3);  // white emission: colour = opacity
      }
    }
  }
}

TEST(RayCaster, SphereMatchesTheClosedFormChordIntegral) {
  const double R = 20.0;
  const double alpha0 = 0.04;
  const double tau = -std::log(1.0 - alpha0);
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(64, 64, 64, 1.0, [&](const Vec3& p) {
        return 1000.0f * sphereCoverage(p, 1.0, {0, 0, 0}, R);
      })));
  s.objects.push_back(object("sphere", everything(), 1.0, step(500, 1, 1, 1, alpha0)));
  s.camera = orthoFront(64, 32.0);
  s.sample_distance_mm = 0.25;
  Renderer r(std::move(s));
  const RgbaImage img = r.render();
  double worst = 0.0;
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const Ray ray = r.scene().camera.ray(x, y);
      const double b = std::hypot(ray.origin[0], ray.origin[2]);  // impact parameter
      if (b > 0.8 * R)
        continue;
      const double expected = 1.0 - std::exp(-tau * 2.0 * std::sqrt(R * R - b * b));
      const double err = std::abs(static_cast<double>(img.at(x, y).a) - expected);
      worst = std::max(worst, err);
      sum += err;
      ++n;
    }
  }
  EXPECT_GT(n, 400);
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(sum / n, 0.003);
}

TEST(RayCaster, EmptySpaceSkippingChangesNoPixel) {
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(64, 64, 64, 1.0, [&](const Vec3& p) {
        return 1000.0f * sphereCoverage(p, 1.0, {5, 0, -3}, 12);
      })));
  s.objects.push_back(object("sphere", everything(), 1.0, step(500, 1, 0.5, 0.2, 0.2)));
  s.objects.back().shaded = true;
  s.camera = orthoFront(48, 32.0);
  Renderer r(std::move(s));
  RenderStats withSkip;
  RenderStats without;
  RenderOptions off;
  off.skip_empty_space = false;
  const RgbaImage a = r.render(nullptr, &withSkip);
  const RgbaImage b = r.render(nullptr, &without, off);
  EXPECT_GT(withSkip.bricks_skipped, 100u);
  EXPECT_EQ(without.bricks_skipped, 0u);
  EXPECT_LT(withSkip.samples, without.samples / 2);
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    ASSERT_NEAR(a.pixels[i].a, b.pixels[i].a, 1e-6f);
    ASSERT_NEAR(a.pixels[i].r, b.pixels[i].r, 1e-6f);
  }
}

TEST(RayCaster, EarlyTerminationStopsOpaqueRays) {
  RenderStats st;
  Renderer r(slabScene(40, 1.0, 0.5, 0.5));
  const RgbaImage img = r.render(nullptr, &st);
  EXPECT_EQ(st.rays_terminated_early, st.rays);
  EXPECT_GE(img.pixels.front().a, kEarlyTerminationOpacity);
  EXPECT_LE(img.pixels.front().a, 1.0f);
}

TEST(RayCaster, PreviewIsDownsampledAndCancellationStopsTheFrame) {
  Renderer r(slabScene(10, 1.0, 0.1, 0.5));
  RenderOptions preview;
  preview.downsample = 4;
  Camera cam = r.scene().camera;
  cam.width = cam.height = 64;
  const RgbaImage small = r.render(&cam, nullptr, preview);
  EXPECT_EQ(small.width, 16);
  std::atomic<bool> cancel{true};
  RenderOptions cancelled;
  cancelled.cancel = &cancel;
  EXPECT_THROW(r.render(&cam, nullptr, cancelled), Cancelled);
}

// ---- the plan ------------------------------------------------------------------------------

Scene twoObjects(Compositing mode, bool shaded = false, Style focusStyle = Style::DVR,
                 double focusImportance = 1.0) {
  Scene s;
  s.volumes.emplace_back(std::shared_ptr<const Volume<float>>(
      field(32, 32, 32, 2.0, [](const Vec3& p) { return norm(p) < 25 ? 100.0f : 0.0f; })));
  s.objects.push_back(object("context", everything(), 0.2, step(50, 0.8, 0.8, 0.8, 0.05)));
  s.objects.push_back(
      object("focus", sphere({0, 0, 0}, 10), focusImportance, step(50, 1, 0, 0, 0.5)));
  s.objects[0].shaded = shaded;
  s.objects[1].style = focusStyle;
  s.compositing = mode;
  s.camera = orthoFront(32, 34.0);
  return s;
}

TEST(RenderPlan, NoFocusRunsNoFootprintOrCutOut) {
  EXPECT_EQ(RenderPlan::build(twoObjects(Compositing::None)).passes,
            (std::vector<Pass>{Pass::Prepare, Pass::MainCast}));
  // Equal importances: nothing stands out, so importance compositing has nothing to do.
  const auto equal =
      RenderPlan::build(twoObjects(Compositing::MImPConical, false, Style::DVR, 0.2));
  EXPECT_TRUE(equal.focus.empty());
  EXPECT_EQ(equal.passes, (std::vector<Pass>{Pass::Prepare, Pass::MainCast}));
}

TEST(RenderPlan, EachModeRunsExactlyItsPasses) {
  using P = std::vector<Pass>;
  EXPECT_EQ(RenderPlan::build(twoObjects(Compositing::MImPCylindrical)).passes,
            (P{Pass::Prepare, Pass::Footprint, Pass::Cutout, Pass::MainCast}));
  EXPECT_EQ(RenderPlan::build(twoObjects(Compositing::MImPConical)).passes,
            (P{Pass::Prepare, Pass::Footprint, Pass::Cutout, Pass::MainCast}));
  EXPECT_EQ(RenderPlan::build(twoObjects(Compositing::AImCImage)).passes,
            (P{Pass::Prepare, Pass::Footprint, Pass::Importance, Pass::MainCast}));
  EXPECT_EQ(RenderPlan::build(twoObjects(Compositing::AImCObject)).passes,
            (P{Pass::Prepare, Pass::Footprint, Pass::Cutout, Pass::Importance, Pass::MainCast}));
  Scene halo = twoObjects(Compositing::None);
  halo.effects.halo = true;
  EXPECT_EQ(RenderPlan::build(halo).passes,
            (P{Pass::Prepare, Pass::Footprint, Pass::Cutout, Pass::MainCast, Pass::Halo}));
}

TEST(RenderPlan, StatsReportThePassesRunAndUnusedEffectsCostNothing) {
  for (Compositing mode : {Compositing::None, Compositing::MImPConical, Compositing::AImCImage}) {
    Renderer r(twoObjects(mode));
    RenderStats st;
    r.render(nullptr, &st);
    std::vector<Pass> ran;
    for (const auto& p : st.plan)
      ran.push_back(p.pass);
    EXPECT_EQ(ran, r.plan().passes);
    EXPECT_EQ(st.gradient_evaluations, 0u);  // unshaded DVR: no gradients
    EXPECT_EQ(st.segments, 0u);              // one style: no two-level segments
    if (mode == Compositing::MImPConical) {
      EXPECT_GT(st.samples_cut, 0u);  // context in front of the focus was cut away
    } else {
      EXPECT_EQ(st.samples_cut, 0u);
    }
  }
  Renderer shaded(twoObjects(Compositing::None, true));
  RenderStats st;
  shaded.render(nullptr, &st);
  EXPECT_TRUE(shaded.plan().gradients);
  EXPECT_GT(st.gradient_evaluations, 0u);
  Renderer mixed(twoObjects(Compositing::None, false, Style::MIP));
  mixed.render(nullptr, &st);
  EXPECT_TRUE(mixed.plan().two_level);
  EXPECT_GT(st.segments, 0u);
  // The second frame reuses the prepared scene.
  mixed.render(nullptr, &st);
  EXPECT_EQ(st.plan.front().pass, Pass::Prepare);
  EXPECT_EQ(st.plan.front().ms, 0.0);
}

TEST(Scene, BadImportanceAndMissingPiecesAreClearErrors) {
  Scene s = twoObjects(Compositing::None);
  s.objects[1].importance = -1.0;
  EXPECT_THROW(Renderer{s}, InputError);
  s.objects[1].importance = std::nan("");
  EXPECT_THROW(Renderer{s}, InputError);
  s = twoObjects(Compositing::None);
  s.objects[0].volume = 3;
  EXPECT_THROW(Renderer{s}, InputError);
  s = twoObjects(Compositing::None);
  s.objects[0].source.kind = ObjectSource::Kind::Label;  // no label volume in the scene
  EXPECT_THROW(Renderer{s}, InputError);
  s = twoObjects(Compositing::None);
  s.camera.position = s.camera.focal_point;
  EXPECT_THROW(Renderer{s}, InputError);
}

}  // namespace
}  // namespace idv::importance
