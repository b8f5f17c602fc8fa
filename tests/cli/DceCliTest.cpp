// `idv dce` as a surgeon's assistant runs it on a PACS export: a breast DCE phantom written as
// DICOM with its tumour SEG, analysed into lesions.json, subtraction and kinetic-map volumes,
// an STL per lesion and key images; a CT or a 2-phase study is refused naming the problem, and
// nothing is left behind.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestSupport.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

std::string cli() {
  return IDV_CLI;
}

TEST(DceCli, PhantomStudyGivesEachTumourItsLesionWithMeasuresKineticsAndFiles) {
  test::TempDir dir("cli-dce");
  std::string out;
  ASSERT_EQ(test::run(cli() + " phantom breast-dce --seed 301 --effects noise,pve --out " +
                          (dir / "study").string(),
                      &out),
            0)
      << out;
  const auto truth = nlohmann::json::parse(std::ifstream(dir / "study" / "truth.json"));
  ASSERT_EQ(test::run(cli() + " dce " + (dir / "study").string() +
                          " --no-motion-correction --out " + (dir / "dce").string(),
                      &out),
            0)
      << out;
  EXPECT_NE(out.find("tumour mask: the SEG"), std::string::npos) << out;
  EXPECT_NE(out.find("motion correction off"), std::string::npos) << out;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "dce" / "lesions.json"));
  ASSERT_EQ(j["lesions"].size(), truth["tumours"].size());
  for (const auto& t : truth["tumours"]) {
    const std::vector<double> c = t["center_lps"].get<std::vector<double>>();
    const nlohmann::json* hit = nullptr;
    for (const auto& l : j["lesions"]) {
      const auto p = l["center_lps"].get<std::vector<double>>();
      if (std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) < 3.0) {
        hit = &l;
      }
    }
    ASSERT_NE(hit, nullptr) << t["id"];
    const auto& l = *hit;
    EXPECT_EQ(l["kinetics"]["type"], t["kinetics"]) << t["id"];
    EXPECT_NEAR(l["volume_mm3"].get<double>(), t["analytic_volume_mm3"].get<double>(),
                0.15 * t["analytic_volume_mm3"].get<double>());
    EXPECT_NEAR(l["largest_diameter_mm"].get<double>(), t["diameter_mm"].get<double>(),
                0.25 * t["diameter_mm"].get<double>());
    EXPECT_NEAR(l["distance_to_skin_mm"].get<double>(), t["distance_to_skin_mm"].get<double>(),
                2.0);
    EXPECT_NEAR(l["distance_to_chest_wall_mm"].get<double>(),
                t["distance_to_chest_wall_mm"].get<double>(), 2.0);
    EXPECT_NEAR(l["distance_to_nipple_mm"].get<double>(), t["distance_to_nipple_mm"].get<double>(),
                2.0);
    for (const char* key : {"id", "extent_mm", "curve", "side"}) {
      EXPECT_TRUE(l.contains(key)) << key;
    }
    EXPECT_EQ(l["curve"]["relative_enhancement"].size(), 6U);
    EXPECT_TRUE(
        fs::exists(dir / "dce" / ("lesion-" + std::to_string(l["id"].get<int>()) + ".stl")));
  }
  for (const char* f : {"kinetic-map.nrrd", "lesions.nrrd", "subtraction-1.nrrd",
                        "subtraction-5.nrrd", "mip-subtraction-1.png", "kinetic-map.png"}) {
    EXPECT_TRUE(fs::exists(dir / "dce" / f)) << f;
  }
  EXPECT_FALSE(j["motion_correction"]["applied"].get<bool>());
}

// The reader marks both nipples where the phantom put them: both are taken as marked, the
// distances stay the truth's; a mark with two numbers or one 40 mm off the skin is refused and
// leaves no folder.
TEST(DceCli, NippleMarksAreTakenSnappedToTheSkinAndBadMarksRefused) {
  test::TempDir dir("cli-dce-nipple");
  std::string out;
  ASSERT_EQ(
      test::run(cli() + " phantom breast-dce --seed 302 --out " + (dir / "study").string(), &out),
      0)
      << out;
  const auto truth = nlohmann::json::parse(std::ifstream(dir / "study" / "truth.json"));
  ASSERT_EQ(truth["nipples_lps"].size(), 2U);
  std::string marks;
  for (const auto& n : truth["nipples_lps"]) {
    marks += " --nipple " + std::to_string(n[0].get<double>()) + "," +
             std::to_string(n[1].get<double>()) + "," + std::to_string(n[2].get<double>());
  }
  ASSERT_EQ(test::run(cli() + " dce " + (dir / "study").string() + " --no-motion-correction" +
                          marks + " --out " + (dir / "dce").string(),
                      &out),
            0)
      << out;
  EXPECT_NE(out.find("nipple of the left breast marked"), std::string::npos) << out;
  EXPECT_NE(out.find("nipple of the right breast marked"), std::string::npos) << out;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "dce" / "lesions.json"));
  EXPECT_EQ(j["nipples_source"]["left"], "marked by the reader");
  EXPECT_EQ(j["nipples_source"]["right"], "marked by the reader");
  ASSERT_EQ(j["lesions"].size(), truth["tumours"].size());
  for (const auto& t : truth["tumours"]) {
    const std::vector<double> c = t["center_lps"].get<std::vector<double>>();
    for (const auto& l : j["lesions"]) {
      const auto p = l["center_lps"].get<std::vector<double>>();
      if (std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) < 3.0) {
        EXPECT_NEAR(l["distance_to_nipple_mm"].get<double>(),
                    t["distance_to_nipple_mm"].get<double>(), 2.0)
            << t["id"];
      }
    }
  }
  const std::string target = (dir / "bad").string();
  EXPECT_NE(
      test::run(cli() + " dce " + (dir / "study").string() + " --nipple 1,2 --out " + target, &out),
      0);
  EXPECT_NE(out.find("--nipple: expected 3 comma-separated numbers"), std::string::npos) << out;
  const auto& n0 = truth["nipples_lps"][0];
  const std::string far = std::to_string(n0[0].get<double>()) + "," +
                          std::to_string(n0[1].get<double>() - 40.0) + "," +
                          std::to_string(n0[2].get<double>());
  EXPECT_NE(test::run(cli() + " dce " + (dir / "study").string() +
                          " --no-motion-correction --nipple " + far + " --out " + target,
                      &out),
            0);
  EXPECT_NE(out.find("mm from the skin"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(target));
}

TEST(DceCli, CtOrTooFewPhasesAreRefusedAndLeaveNothing) {
  test::TempDir dir("cli-dce-bad");
  std::string out;
  ASSERT_EQ(
      test::run(cli() + " phantom thorax --size 32x32x8 --out " + (dir / "ct").string(), &out), 0);
  ASSERT_EQ(test::run(cli() + " phantom breast-dce --size 32x32x8 --phases 2 --out " +
                          (dir / "two").string(),
                      &out),
            0);
  const std::string target = (dir / "result").string();
  EXPECT_NE(test::run(cli() + " dce " + (dir / "ct").string() + " --out " + target, &out), 0);
  EXPECT_NE(out.find("needs an MR series"), std::string::npos) << out;
  EXPECT_NE(test::run(cli() + " dce " + (dir / "two").string() + " --out " + target, &out), 0);
  EXPECT_NE(out.find("2 phase(s)"), std::string::npos) << out;
  EXPECT_NE(test::run(cli() + " dce " + (dir / "two").string() + " --mask " +
                          (dir / "missing.nrrd").string() + " --out " + target,
                      &out),
            0);
  EXPECT_FALSE(fs::exists(target));
  // A non-empty output folder is refused before any work, and left as it was.
  fs::create_directories(dir / "full");
  std::ofstream(dir / "full" / "keep.txt") << "mine";
  EXPECT_NE(test::run(std::string(IDV_CLI) + " dce " + (dir / "two").string() + " --out " +
                          (dir / "full").string(),
                      &out),
            0);
  EXPECT_NE(out.find("exists and is not empty"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "full" / "keep.txt"));
}

}  // namespace
}  // namespace idv
