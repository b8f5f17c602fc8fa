// `idv render` on the phantom example scenes: stats JSON, orbit frames, golden images
// (compared as tests/support/GoldenImage.h says; IDV_UPDATE_GOLDEN=1 regenerates).
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "GoldenImage.h"
#include "TestSupport.h"
#include "idv/importance/Image.h"

namespace idv {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = IDV_SOURCE_DIR "/resources/scenes";

TEST(RenderCli, ThoraxNodulesSceneWritesImageStatsAndMatchesItsGolden) {
  test::TempDir dir("render");
  std::string out;
  ASSERT_EQ(
      test::run(std::string(IDV_CLI) + " render " + (kScenes / "thorax-nodules.json").string() +
                    " --out " + (dir / "t.png").string() + " --stats " + (dir / "t.json").string(),
                &out),
      0)
      << out;
  std::ifstream in(dir / "t.json");
  const auto j = nlohmann::json::parse(in);
  std::vector<std::string> passes;
  for (const auto& p : j["plan"])
    passes.push_back(p["pass"]);
  EXPECT_EQ(passes,
            (std::vector<std::string>{"prepare", "footprint", "cutout", "main_cast", "halo"}));
  for (const char* k : {"samples", "rays_terminated_early", "bricks_skipped",
                        "gradient_evaluations", "samples_cut"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_GT(j["samples_cut"].get<long>(), 0);
  test::expectMatchesGolden("thorax-nodules", dir / "t.png");
}

// effects.labels: the nested spheres' focus (the cube) labelled, the labels pass last in the
// plan and in the stats; the same scene without it has no such pass and differs in the picture.
TEST(RenderCli, SceneLabelsAreAPassOfThePlanAndDrawTheFocusLabel) {
  test::TempDir dir("render-labels");
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(kScenes / "nested-spheres.json"));
  scene["effects"]["labels"] = true;
  scene["objects"][2]["annotation"] = "focus: cube";
  std::ofstream(dir / "labelled.json") << scene.dump();
  std::string out;
  for (const char* name : {"nested-spheres", "labelled"}) {
    const fs::path json =
        std::string(name) == "labelled" ? dir / "labelled.json" : kScenes / "nested-spheres.json";
    ASSERT_EQ(test::run(std::string(IDV_CLI) + " render " + json.string() + " --out " +
                            (dir / (std::string(name) + ".png")).string() + " --stats " +
                            (dir / (std::string(name) + ".stats.json")).string(),
                        &out),
              0)
        << out;
  }
  const auto plain = nlohmann::json::parse(std::ifstream(dir / "nested-spheres.stats.json"));
  const auto with = nlohmann::json::parse(std::ifstream(dir / "labelled.stats.json"));
  EXPECT_EQ(plain["labels"], 0);
  EXPECT_EQ(with["labels"], 1);
  EXPECT_EQ(with["plan"].back()["pass"], "labels");
  EXPECT_NE(plain["plan"].back()["pass"], "labels");
  EXPECT_EQ(with["cut_tiers"].size(), 2U);  // the nested cut-aways stay
  const importance::RgbaImage a = importance::readPng(dir / "nested-spheres.png");
  const importance::RgbaImage b = importance::readPng(dir / "labelled.png");
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  int white = 0;
  for (std::size_t p = 0; p < a.pixels.size(); ++p) {
    white +=
        b.pixels[p].r > 0.8F && b.pixels[p].g > 0.8F && b.pixels[p].b > 0.8F && a.pixels[p].r < 0.3F
            ? 1
            : 0;
  }
  EXPECT_GT(white, 30);  // the text's glyphs where the plain picture is dark
}

TEST(RenderCli, BreastTumourSceneMatchesItsGoldenAndOrbitWritesFrames) {
  test::TempDir dir("render");
  std::string out;
  ASSERT_EQ(
      test::run(std::string(IDV_CLI) + " render " + (kScenes / "breast-tumour.json").string() +
                    " --out " + (dir / "b.png").string(),
                &out),
      0)
      << out;
  test::expectMatchesGolden("breast-tumour", dir / "b.png");
  ASSERT_EQ(test::run(std::string(IDV_CLI) + " render " + (kScenes / "body-organ.json").string() +
                          " --width 64 --height 64 --orbit 3 --out " + (dir / "o.png").string(),
                      &out),
            0)
      << out;
  for (const char* f : {"o-000.png", "o-001.png", "o-002.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
}

TEST(RenderCli, ABadSceneFailsWithTheFileNamedAndWritesNoImage) {
  test::TempDir dir("render");
  std::ofstream(dir / "bad.json")
      << R"({"volumes": [{"analytic": "nested-spheres"}], "objects": [{"name": "x", "source": {"everything": true}, "style": "cubist", "tf": {"preset": "ct-lung"}}]})";
  std::string out;
  EXPECT_NE(test::run(std::string(IDV_CLI) + " render " + (dir / "bad.json").string() + " --out " +
                          (dir / "x.png").string(),
                      &out),
            0);
  EXPECT_NE(out.find("bad.json: object 'x': unknown style 'cubist'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(RenderCli, VisibilityBestViewAndGlobalVpimcReachTheStats) {
  test::TempDir dir("render-vis");
  std::string out;
  ASSERT_EQ(
      test::run(std::string(IDV_CLI) + " render " + (kScenes / "nested-spheres.json").string() +
                    " --out " + (dir / "n.png").string() + " --stats " + (dir / "n.json").string() +
                    " --best-view --visibility-overlay " + (dir / "v.png").string(),
                &out),
      0)
      << out;
  std::ifstream in(dir / "n.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["objects"].size(), 3u);
  for (const auto& o : j["objects"]) {
    for (const char* k :
         {"name", "importance", "visibility", "projected_area", "normalised_visibility"}) {
      EXPECT_TRUE(o.contains(k)) << k;
    }
  }
  EXPECT_EQ(j["objects"][2]["name"], "cube");
  EXPECT_GT(j["objects"][2]["normalised_visibility"].get<double>(), 0.5);  // the focus shows
  EXPECT_EQ(j["best_view"]["candidates"].get<int>(), 26 + 16);
  EXPECT_TRUE(fs::exists(dir / "v.png"));

  ASSERT_EQ(
      test::run(std::string(IDV_CLI) + " render " + (kScenes / "body-organ-vpimc.json").string() +
                    " --out " + (dir / "b.png").string() + " --stats " + (dir / "b.json").string(),
                &out),
      0)
      << out;
  std::ifstream bin(dir / "b.json");
  const auto b = nlohmann::json::parse(bin);
  EXPECT_TRUE(b["vpimc"]["converged"].get<bool>()) << b["vpimc"].dump();
  EXPECT_LE(b["vpimc"]["residual"].get<double>(), b["vpimc"]["epsilon"].get<double>());
  EXPECT_NEAR(b["vpimc"]["objects"][0]["share"].get<double>(), 0.5, 0.0101);
}

}  // namespace
}  // namespace idv
