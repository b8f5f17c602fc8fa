// The specialised DVR kernel and the general per-sample loop must give the same pixels in every
// mode they share: plain DVR, MImP (cylindrical and conical, with the shaded cut-out's wall),
// AImC in image and object space, shaded and unshaded, orthographic and perspective, over a
// chest-like scene whose context has two importance bands (so bricks mix objects and the cut
// leaps them). Tolerance: the kernel shades in float, the general loop in double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "RenderTestScenes.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"

namespace idv::importance {
namespace {

using namespace test;

/// `tiers`: the inner band (0.5) between the outer (0.2) and the nodule (1.0) makes MImP's
/// second importance tier; without, both bands weigh 0.2 and the nodule's cut is the only one.
Scene bandedChest(Compositing mode, bool shaded, bool perspective, bool tiers) {
  Scene s;
  s.volumes.emplace_back(
      std::shared_ptr<const Volume<float>>(field(56, 56, 48, 1.0, [](const Vec3& p) {
        // Tissue with smooth structure, a dense shell and a nodule at the centre.
        const double r = norm(p);
        float v = 200.0F + 120.0F * static_cast<float>(std::sin(0.31 * p[0]) *
                                                       std::cos(0.23 * p[1] + 0.17 * p[2]));
        if (r > 22.0 && r < 25.0) {
          v = 600.0F;
        }
        return std::max(v, 1000.0F * sphereCoverage(p, 1.0, {1.5, 0.5, -1.0}, 6.0));
      })));
  const TransferFunction tissue({{0, .8, .6, .5, 0},
                                 {150, .8, .6, .5, .02},
                                 {400, .9, .8, .7, .1},
                                 {650, 1, 1, 1, .5},
                                 {1000, 1, 1, 1, .5}});
  SceneObject outer = object("outer band", everything(), 0.2, tissue);
  SceneObject inner =
      object("inner band", sphere({1.5, 0.5, -1.0}, 15.0), tiers ? 0.5 : 0.2, tissue);
  SceneObject focus =
      object("nodule", sphere({1.5, 0.5, -1.0}, 7.5), 1.0, step(500, 1, .2, .2, .6));
  for (SceneObject* o : {&outer, &inner, &focus}) {
    o->shaded = shaded;
  }
  s.objects = {outer, inner, focus};  // later objects claim their voxels first
  s.compositing = mode;
  s.effects.cutout_slope = 0.8;
  s.camera = orthoFront(64, 30.0);
  if (perspective) {
    s.camera.parallel = false;
    s.camera.view_angle_deg = 40.0;
    s.camera.position = {35, -70, 20};
  }
  s.sample_distance_mm = 0.5;
  return s;
}

TEST(KernelEquivalence, KernelAndGeneralLoopGiveTheSamePixelsInEverySharedMode) {
  RenderOptions general;
  general.general_loop = true;
  for (const Compositing mode :
       {Compositing::None, Compositing::MImPCylindrical, Compositing::MImPConical,
        Compositing::AImCImage, Compositing::AImCObject}) {
    for (const bool shaded : {false, true}) {
      for (const bool perspective : {false, true}) {
        for (const bool tiers : {false, true}) {
          const std::string what = toString(mode) + (shaded ? " shaded" : "") +
                                   (perspective ? " perspective" : " orthographic") +
                                   (tiers ? " tiers" : "");
          Renderer kernel(bandedChest(mode, shaded, perspective, tiers));
          Renderer loop(bandedChest(mode, shaded, perspective, tiers));
          RenderStats ks;
          RenderStats ls;
          const RgbaImage a = kernel.render(nullptr, &ks);
          const RgbaImage b = loop.render(nullptr, &ls, general);
          ASSERT_EQ(a.pixels.size(), b.pixels.size());
          float worst = 0.0F;
          int differing = 0;
          int covered = 0;
          for (std::size_t i = 0; i < a.pixels.size(); ++i) {
            const Rgba& p = a.pixels[i];
            const Rgba& q = b.pixels[i];
            const float d = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b),
                                      std::abs(p.a - q.a)});
            worst = std::max(worst, d);
            differing += d > 1.0F / 255.0F ? 1 : 0;
            covered += p.a > 0.05F ? 1 : 0;
          }
          const bool tiered =
              tiers && (mode == Compositing::MImPCylindrical || mode == Compositing::MImPConical);
          if (!tiered) {
            EXPECT_LT(worst, 2e-3F) << what;
            EXPECT_EQ(differing, 0) << what;
          } else {
            // A second tier's cut runs through dense tissue, where a sample within rounding of
            // the cut depth (the two leap in different steps) may fall on either side: measured
            // at most 6 pixels of 4096 (one, at 2/255, with exact tier footprints).
            EXPECT_LT(worst, 0.01F) << what;
            EXPECT_LE(differing, 12) << what;
          }
          EXPECT_GT(covered, 1000) << what << ": the scene must cover the image";
          if (mode == Compositing::MImPCylindrical || mode == Compositing::MImPConical) {
            // Both leap the cut: what they cut is counted, not visited.
            EXPECT_GT(ks.samples_cut, 0u) << what;
            EXPECT_GT(ls.samples_cut, 0u) << what;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace idv::importance
