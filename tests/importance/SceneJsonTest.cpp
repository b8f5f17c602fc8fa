#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/importance/SceneJson.h"

namespace idv::importance {
namespace {

const std::filesystem::path kResources = IDV_SOURCE_DIR "/resources";

std::string scene(const std::string& objects, const std::string& extra = "") {
  return R"({"volumes": [{"analytic": "nested-spheres"}], "objects": [)" + objects + "]" + extra +
         "}";
}

TEST(SceneJson, ParsesObjectsModesAndPresets) {
  const SceneFile f =
      parseScene(scene(R"({"name": "a", "source": {"everything": true}, "importance": 0.1,
      "tf": {"preset": "ct-lung"}, "style": "contour", "sparseness": "screen-door", "shaded": true},
      {"name": "b", "source": {"sphere": {"center": [1, 2, 3], "radius": 4}}, "importance": 1,
      "tf": {"points": [[0, 1, 0, 0, 0], [100, 1, 0, 0, 1]]}})",
                       R"(, "compositing": "mimp-conical",
      "effects": {"cutout_slope": 2.5, "halo": true}, "image": {"width": 64, "height": 32})"),
                 "s.json", kResources);
  ASSERT_EQ(f.scene.objects.size(), 2u);
  EXPECT_EQ(f.scene.objects[0].style, Style::Contour);
  EXPECT_EQ(f.scene.objects[0].sparseness, Sparseness::ScreenDoor);
  EXPECT_FALSE(f.scene.objects[0].tf.points().empty());
  EXPECT_EQ(f.scene.objects[1].source.kind, ObjectSource::Kind::Sphere);
  EXPECT_DOUBLE_EQ(f.scene.objects[1].source.radius_mm, 4.0);
  EXPECT_EQ(f.scene.compositing, Compositing::MImPConical);
  EXPECT_DOUBLE_EQ(f.scene.effects.cutout_slope, 2.5);
  EXPECT_EQ(f.scene.camera.width, 64);
  EXPECT_EQ(f.volumes.size(), 1u);
}

TEST(SceneJson, EveryExampleSceneParses) {
  for (const char* name : {"nested-spheres", "body-organ", "thorax-nodules", "breast-tumour"}) {
    EXPECT_NO_THROW(
        readSceneFile(kResources / "scenes" / (std::string(name) + ".json"), kResources))
        << name;
  }
}

TEST(SceneJson, BadScenesNameTheFileAndTheProblem) {
  struct Case {
    std::string text;
    std::string message;
  };
  const std::string tf = R"("tf": {"preset": "ct-lung"})";
  const Case cases[] = {
      {"{", "s.json: not valid JSON"},
      {R"({"objects": []})", "'volumes' must list"},
      {scene(""), "'objects' must list"},
      {scene(R"({"name": "x", )" + tf + "}"), "object 'x' has no 'source'"},
      {scene(R"({"name": "x", "source": {"everything": true}, "style": "cubist", )" + tf + "}"),
       "unknown style 'cubist'"},
      {scene(R"({"name": "x", "source": {"everything": true}, "importance": -2, )" + tf + "}"),
       "importance -2.000000 is negative"},
      {scene(R"({"name": "x", "source": {"everything": true}, "importance": "high", )" + tf + "}"),
       "importance must be a number"},
      {scene(
           R"({"name": "x", "source": {"everything": true}, "tf": {"points": [[0, 2, 0, 0, 1]]}})"),
       "colour and opacity must lie in [0, 1]"},
      {scene(R"({"name": "x", "source": {"everything": true}, "tf": {"preset": "nope"}})"),
       "unknown transfer-function preset 'nope'"},
      {scene(R"({"name": "x", "source": {"everything": true}, "tf": {"preset": "../etc"}})"),
       "not a plain name"},
      {scene(R"({"name": "x", "source": {"sphere": {"center": [0, 0, 0], "radius": 0}}, )" + tf +
             "}"),
       "radius must be positive"},
      {scene(R"({"name": "x", "source": {"everything": true}, )" + tf + "}",
             R"(, "compositing": "magic")"),
       "unknown compositing 'magic'"},
  };
  for (const Case& c : cases) {
    try {
      parseScene(c.text, "s.json", kResources);
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("s.json"), std::string::npos) << e.what();
    }
  }
}

TEST(SceneValidation, SampleDistanceBelowAHundredthOfAVoxelIsRefused) {
  Scene s;
  const Geometry g({8, 8, 8}, {0.5, 0.5, 2.0}, {0, 0, 0});
  s.volumes.emplace_back(std::make_shared<const Volume<float>>(g, 0.0f));
  SceneObject o;
  o.name = "all";
  s.objects.push_back(o);
  s.camera = Camera::framing(g, {0, -1, 0}, {0, 0, 1}, 16, 16);
  s.sample_distance_mm = 0.005;  // exactly 1/100 of 0.5 mm: allowed
  EXPECT_NO_THROW(s.validate());
  for (const double bad : {0.004, 1e-30, 0.0, -1.0}) {
    s.sample_distance_mm = bad;
    EXPECT_THROW(s.validate(), InputError) << bad;  // a float ray would stop advancing
  }
}

}  // namespace
}  // namespace idv::importance
