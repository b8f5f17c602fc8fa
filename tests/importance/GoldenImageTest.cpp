// Golden images of the example scenes (resources/scenes), compared as tests/support/GoldenImage.h
// says; <name>-actual.png (and on a mismatch <name>-diff.png) land in the test's working folder.
// Regenerate only on purpose: IDV_UPDATE_GOLDEN=1 ctest -R Golden.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "GoldenImage.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/phantoms/AnalyticScenes.h"

namespace idv::importance {
namespace {

namespace fs = std::filesystem;
const fs::path kResources = IDV_SOURCE_DIR "/resources";

/// The analytic example scenes, resolved without the CLI (labels = the scene's truth).
Scene loadAnalytic(const std::string& name) {
  SceneFile f = readSceneFile(kResources / "scenes" / (name + ".json"), kResources);
  const std::string kind = f.volumes.at(0).at("analytic").get<std::string>();
  phantoms::AnalyticScene a = kind == "nested-spheres"
                                  ? phantoms::makeNestedSpheres(f.volumes[0].value("size", 128))
                                  : phantoms::makeBodyOrgan(f.volumes[0].value("size", 128));
  Scene s = std::move(f.scene);
  s.labels = std::make_shared<const LabelVolume>(std::move(a.labels));
  s.volumes.emplace_back(std::make_shared<const CtVolume>(std::move(a.values)));
  s.camera = cameraFromJson(f.camera, s.geometry(), s.camera.width, s.camera.height);
  return s;
}

void compareWithGolden(const std::string& name, const RgbaImage& image,
                       const std::array<double, 3>& bg) {
  const fs::path actual = fs::current_path() / (name + "-actual.png");
  writePng(image, actual, bg);
  test::expectMatchesGolden(name, actual);
}

TEST(GoldenImages, NestedSpheresConicalMImP) {
  Renderer r(loadAnalytic("nested-spheres"));
  compareWithGolden("nested-spheres", r.render(), r.scene().background);
}

TEST(GoldenImages, BodyOrganImageSpaceAImC) {
  Renderer r(loadAnalytic("body-organ"));
  compareWithGolden("body-organ", r.render(), r.scene().background);
}

}  // namespace
}  // namespace idv::importance
