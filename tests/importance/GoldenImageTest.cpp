// Golden images of the example scenes (resources/scenes). Tolerance: each 8-bit channel within
// 6 levels, and at most 0.5% of pixels beyond that (threading never changes a pixel, but
// compilers may round differently). A failure writes <name>-actual.png and <name>-diff.png next
// to the test's working folder. Regenerate only on purpose: IDV_UPDATE_GOLDEN=1 ctest -R Golden.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/phantoms/AnalyticScenes.h"

namespace idv::importance {
namespace {

namespace fs = std::filesystem;
const fs::path kResources = IDV_SOURCE_DIR "/resources";
const fs::path kGolden = IDV_SOURCE_DIR "/tests/golden";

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
  const fs::path golden = kGolden / (name + ".png");
  const fs::path actual = fs::current_path() / (name + "-actual.png");
  writePng(image, actual, bg);
  if (std::getenv("IDV_UPDATE_GOLDEN") != nullptr) {
    fs::copy_file(actual, golden, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "golden image " << golden << " regenerated";
  }
  ASSERT_TRUE(fs::exists(golden)) << golden
                                  << " missing; run with IDV_UPDATE_GOLDEN=1 to create it";
  const RgbaImage a = readPng(actual);
  const RgbaImage g = readPng(golden);
  ASSERT_EQ(a.width, g.width);
  ASSERT_EQ(a.height, g.height);
  RgbaImage diff(a.width, a.height);
  int bad = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const float d =
        std::max({std::abs(a.pixels[i].r - g.pixels[i].r), std::abs(a.pixels[i].g - g.pixels[i].g),
                  std::abs(a.pixels[i].b - g.pixels[i].b)});
    diff.pixels[i] = {std::min(1.0f, 10 * d), 0, 0, 1};
    bad += d * 255.0f > 6.0f ? 1 : 0;
  }
  if (bad > 0) {
    writePng(diff, fs::current_path() / (name + "-diff.png"));
  }
  EXPECT_LE(bad, static_cast<int>(0.005 * static_cast<double>(a.pixels.size())))
      << name << ": " << bad << " pixels differ";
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
