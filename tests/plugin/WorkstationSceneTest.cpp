// The importance-driven plugin's scene from the user's choices: focus from the selected
// findings or the mask, the panel's settings reaching the scene, no focus -> plain DVR.
#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/importance/FindingImportance.h"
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

TEST(WorkstationScene, ChoicesCoverEveryMode) {
  EXPECT_EQ(compositingChoices().size(), 7u);
  EXPECT_EQ(sparsenessChoices().size(), 5u);
  EXPECT_EQ(styleChoices().size(), 5u);
}

}  // namespace
