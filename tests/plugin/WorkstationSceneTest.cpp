// The importance-driven plugin's scene from the user's choices: focus from the selected
// findings or the mask, the panel's settings reaching the scene, no focus -> plain DVR; a breast
// DCE phantom's context from its early subtraction and in kinetic colours, rendered.
#include <gtest/gtest.h>

#include <cstdlib>

#include "idv/breast/DceSeries.h"
#include "idv/core/Errors.h"
#include "idv/importance/FindingImportance.h"
#include "idv/importance/Image.h"
#include "idv/importance/Renderer.h"
#include "idv/phantoms/BreastPhantom.h"
#include "idv/plugin/WorkstationScene.h"

namespace {

using namespace idv;
using namespace idv::plugin;

std::filesystem::path resources() {
  return std::filesystem::path(IDV_SOURCE_DIR) / "resources";
}

Dataset ctDataset() {
  Dataset d;
  d.modality = "CT";
  const Geometry g({40, 40, 20}, {1.0, 1.0, 2.0}, {-20.0, -20.0, -20.0});
  auto v = std::make_shared<CtVolume>(g);
  std::fill(v->voxels().begin(), v->voxels().end(), std::int16_t{-800});
  d.phases.push_back(v);
  d.phase_times_s = {0.0};
  return d;
}

Finding finding(const char* id, Vec3 c, double p, std::uint16_t label) {
  Finding f;
  f.id = id;
  f.center_lps = c;
  f.diameter_mm = 6.0;
  f.probability = p;
  f.label = label;
  return f;
}

TEST(WorkstationScene, NoFocusIsPlainDvrWhateverTheMode) {
  const Dataset d = ctDataset();
  RenderSettings s;
  s.compositing = importance::Compositing::MImPConical;
  const importance::Scene scene =
      buildWorkstationScene(d, 0, s, {}, resources(), defaultCamera(d, 64, 64));
  EXPECT_EQ(scene.compositing, importance::Compositing::None);
  EXPECT_FALSE(scene.effects.halo);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].source.kind, importance::ObjectSource::Kind::Everything);
}

TEST(WorkstationScene, SelectedFindingsAreTheFocusAndSettingsReachTheScene) {
  const Dataset d = ctDataset();
  const std::vector<Finding> all = {finding("F01", {-5, 0, -5}, 0.9, 1),
                                    finding("F02", {8, 5, 0}, 0.4, 2),
                                    finding("F03", {0, -8, 5}, 0.3, 3)};
  RenderSettings s;
  s.compositing = importance::Compositing::AImCObject;
  s.cutout_slope = 2.5;
  s.sparseness = importance::Sparseness::ScreenDoor;
  s.context_style = importance::Style::Contour;
  s.halo = true;
  FocusChoice focus;
  focus.findings = selectFindings(all, {2, 0, 2, 7, -1});  // duplicates and bad indices dropped
  ASSERT_EQ(focus.findings.size(), 2u);
  EXPECT_EQ(focus.findings[0].id, "F01");
  EXPECT_EQ(focus.findings[1].id, "F03");
  const importance::Scene scene =
      buildWorkstationScene(d, 0, s, focus, resources(), defaultCamera(d, 64, 64));
  EXPECT_EQ(scene.compositing, importance::Compositing::AImCObject);
  EXPECT_DOUBLE_EQ(scene.effects.cutout_slope, 2.5);
  EXPECT_TRUE(scene.effects.halo);
  int focusObjects = 0;
  for (const importance::SceneObject& o : scene.objects) {
    if (o.focus) {
      ++focusObjects;
      EXPECT_GT(o.importance, 0.9);
    } else {
      EXPECT_EQ(o.style, importance::Style::Contour) << o.name;
      EXPECT_EQ(o.sparseness, importance::Sparseness::ScreenDoor) << o.name;
    }
  }
  EXPECT_EQ(focusObjects, 2);
  // The focus voxels are the two selected spheres: the unselected F02 centre is context.
  ASSERT_TRUE(scene.labels);
  Index3 f1;
  Index3 f2;
  ASSERT_TRUE(d.geometry().nearestVoxel(d.geometry().lpsToIndex(all[0].center_lps), f1));
  ASSERT_TRUE(d.geometry().nearestVoxel(d.geometry().lpsToIndex(all[1].center_lps), f2));
  EXPECT_GT(scene.labels->voxels().at(f1), 0);
  EXPECT_LT(scene.labels->voxels().at(f1), importance::kBandLabel0);
  EXPECT_GE(scene.labels->voxels().at(f2), importance::kBandLabel0);
}

TEST(WorkstationScene, MaskFocusForMrAndPhaseChecks) {
  Dataset d = ctDataset();
  d.modality = "MR";
  d.phases.push_back(d.phases.front());
  d.phase_times_s = {0.0, 60.0};
  auto mask = std::make_shared<LabelVolume>(d.geometry());
  mask->voxels().at(20, 20, 10) = 1;
  d.mask = mask;
  FocusChoice focus;
  focus.mask = true;
  const importance::Scene scene =
      buildWorkstationScene(d, 1, RenderSettings{}, focus, resources(), defaultCamera(d, 64, 64));
  ASSERT_EQ(scene.objects.size(), 2u);
  EXPECT_TRUE(scene.objects[1].focus);
  EXPECT_EQ(scene.objects[1].source.kind, importance::ObjectSource::Kind::Label);
  EXPECT_EQ(scene.compositing, importance::Compositing::MImPConical);
  EXPECT_THROW((void)buildWorkstationScene(d, 2, RenderSettings{}, focus, resources(),
                                           defaultCamera(d, 64, 64)),
               InputError);
  RenderSettings bad;
  bad.context_preset = "no-such-preset";
  EXPECT_THROW((void)buildWorkstationScene(d, 0, bad, focus, resources(), defaultCamera(d, 64, 64)),
               InputError);
}

Dataset breastDataset() {
  phantoms::BreastDceSpec spec;
  spec.seed = 1;
  spec.effects = phantoms::EffectSpec::parse("noise");
  phantoms::BreastPhantom p = phantoms::makeBreastDce(spec);
  Dataset d;
  d.modality = "MR";
  breast::DceSeries series = breast::DceSeries::fromMr(p.dce);
  d.phases = std::move(series.phases);
  d.phase_times_s = std::move(series.times_s);
  d.mask = std::make_shared<const LabelVolume>(std::move(p.tumours));
  d.mask_name = "tumour";
  return d;
}

/// Pixels in the washout colour (red; the tumour's orange has as much green as red).
int redPixels(const importance::RgbaImage& img) {
  int n = 0;
  for (const importance::Rgba& p : img.pixels) {
    n += p.r > 0.1F && p.r > 2.0F * p.g && p.r > 2.0F * p.b ? 1 : 0;
  }
  return n;
}

TEST(WorkstationScene, DceContextFromTheEarlySubtractionAndInKineticColours) {
  const Dataset d = breastDataset();
  const breast::DceSeries series{d.phases, d.phase_times_s};
  const auto images = std::make_shared<const DceImages>(dceImages(series));
  ASSERT_NE(images->kinetic_map, nullptr);
  EXPECT_GT(images->enhancement_lo, 0.0);
  EXPECT_GT(images->enhancement_hi, images->enhancement_lo);
  const std::size_t v = d.phases[0]->offset(128, 128, 32);
  EXPECT_EQ(images->subtraction->data()[v],
            static_cast<float>(d.phases[1]->data()[v] - d.phases[0]->data()[v]));
  FocusChoice focus;
  focus.mask = true;
  const importance::Camera camera = defaultCamera(d, 192, 192);
  const auto scene = [&](DceContextKind kind, std::shared_ptr<const DceImages> im) {
    const DceContext c{kind, std::move(im)};
    return buildWorkstationScene(d, 1, RenderSettings{}, focus, resources(), camera, &c);
  };

  const importance::Scene phase = scene(DceContextKind::Phase, nullptr);
  EXPECT_EQ(phase.volumes.size(), 1U);
  const importance::Scene sub = scene(DceContextKind::Subtraction, images);
  ASSERT_EQ(sub.volumes.size(), 2U);
  ASSERT_EQ(sub.objects.size(), 2U);
  EXPECT_EQ(sub.objects[0].volume, 1);                      // the breast samples the subtraction
  EXPECT_EQ(sub.objects[1].volume, 0);                      // the tumour its phase
  EXPECT_EQ(sub.objects[0].tf.evaluate(0.0).opacity, 0.0);  // unenhanced tissue is clear
  EXPECT_GT(sub.objects[0].tf.evaluate(images->enhancement_hi).opacity, 0.2);
  const importance::Scene kin = scene(DceContextKind::KineticMap, images);
  ASSERT_EQ(kin.objects.size(), 5U);  // breast, persistent, plateau, washout, tumour
  EXPECT_EQ(kin.objects[1].name, "persistent enhancement");
  EXPECT_EQ(kin.objects[3].name, "washout enhancement");
  EXPECT_EQ(kin.objects[1].importance, kin.objects[0].importance);  // context, coloured
  EXPECT_EQ(kin.objects[0].volume, 0);  // the breast's anatomy from the phase
  EXPECT_EQ(kin.objects[1].volume, 1);  // the classes' opacity from the subtraction
  EXPECT_TRUE(kin.objects[4].focus);
  EXPECT_EQ(kin.objects[4].source.label, 1);
  std::size_t tumour = 0;
  for (std::size_t n = 0; n < kin.labels->voxels().voxelCount(); ++n) {
    const std::uint16_t m = d.mask->voxels().data()[n];
    const std::uint16_t k = images->kinetic_map->voxels().data()[n];
    const std::uint16_t l = kin.labels->voxels().data()[n];
    ASSERT_EQ(l, m != 0 ? 1 : k != 0 ? 1 + k : 0) << "voxel " << n;
    tumour += l == 1 ? 1 : 0;
  }
  EXPECT_EQ(static_cast<std::int64_t>(tumour), d.mask->countVoxels(1) + d.mask->countVoxels(2));
  EXPECT_THROW((void)scene(DceContextKind::Subtraction, nullptr), InputError);
  auto noKinetics = std::make_shared<DceImages>(*images);
  noKinetics->kinetic_map.reset();
  EXPECT_THROW((void)scene(DceContextKind::KineticMap, noKinetics), InputError);

  // Rendered from below (the prone default): the phantom's heart enhances early and washes out,
  // so the kinetic colours show it red; the phase and the plain subtraction have no red.
  const int plain = redPixels(importance::Renderer(phase).render());
  const importance::RgbaImage coloured = importance::Renderer(kin).render();
  const int washout = redPixels(coloured);
  const int grey = redPixels(importance::Renderer(sub).render());
  std::printf("washout-red pixels: phase %d, subtraction %d, kinetic colours %d of %zu\n", plain,
              grey, washout, coloured.pixels.size());
  EXPECT_GT(washout, 500);
  EXPECT_LT(plain + grey, washout / 20);
  if (const char* dir = std::getenv("IDV_FIGURE_DIR")) {  // the README's figures
    const importance::Camera big = defaultCamera(d, 400, 400);
    importance::writePng(importance::Renderer(kin).render(&big),
                         std::filesystem::path(dir) / "breast-kinetic-context-3d.png");
    importance::writePng(importance::Renderer(phase).render(&big),
                         std::filesystem::path(dir) / "breast-phase-context-3d.png");
  }
}

TEST(WorkstationScene, ChoicesCoverEveryMode) {
  EXPECT_EQ(compositingChoices().size(), 7u);
  EXPECT_EQ(sparsenessChoices().size(), 5u);
  EXPECT_EQ(styleChoices().size(), 5u);
}

}  // namespace
