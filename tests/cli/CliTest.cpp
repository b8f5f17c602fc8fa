// The idv command line as a user meets it: help, version, phantoms, and clear errors.
#include <fstream>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestSupport.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

std::string cli() {
  return IDV_CLI;
}

TEST(Cli, PrintsVersionAndHelpForEachSubcommand) {
  std::string out;
  EXPECT_EQ(test::run(cli() + " --version", &out), 0);
  EXPECT_NE(out.find("idv 0."), std::string::npos) << out;
  EXPECT_EQ(test::run(cli() + " phantom --help", &out), 0);
  EXPECT_NE(out.find("--effects"), std::string::npos) << out;
  EXPECT_EQ(test::run(cli() + " demo --help", &out), 0);
  EXPECT_NE(out.find("--out"), std::string::npos) << out;
  EXPECT_NE(test::run(cli(), &out), 0);  // a subcommand is required
}

TEST(Cli, PhantomWritesASeriesAndPrintsItsNodules) {
  test::TempDir dir("cli");
  std::string out;
  ASSERT_EQ(
      test::run(cli() + " phantom thorax --size 96x96x24 --seed 2 --out " + (dir / "t").string(),
                &out),
      0)
      << out;
  EXPECT_NE(out.find("14 nodules"), std::string::npos) << out;
  EXPECT_NE(out.find("juxta-pleural"), std::string::npos) << out;
  EXPECT_EQ(dicom::filesIn(dir / "t" / "CT").size(), 24u);
  ASSERT_EQ(
      test::run(cli() +
                    " phantom breast-dce --size 64x64x16 --phases 4 --effects noise,motion --out " +
                    (dir / "b").string(),
                &out),
      0)
      << out;
  EXPECT_NE(out.find("4 phases"), std::string::npos) << out;
  EXPECT_NE(out.find("effects: motion, noise"), std::string::npos) << out;
}

TEST(Cli, InfoPrintsTheSeriesTreeAsJsonWithoutPhiUnlessAsked) {
  test::TempDir dir("cli-info");
  std::string out;
  ASSERT_EQ(test::run(cli() + " phantom breast-dce --size 32x32x8 --phases 3 --out " +
                          (dir / "b").string(),
                      &out),
            0)
      << out;
  ASSERT_EQ(test::run(cli() + " info " + (dir / "b").string() + " --json 2>/dev/null", &out), 0)
      << out;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["series"].size(), 4u);  // 3 phases + SEG
  const auto& s = j["series"][0];
  for (const char* key :
       {"series_uid", "modality", "size", "spacing", "origin", "direction", "warnings"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["modality"], "MR");
  EXPECT_EQ(s["size"], (nlohmann::json{32, 32, 8}));
  EXPECT_EQ(j["dce_phase_series"].size(), 1u);
  EXPECT_EQ(j["dce_phase_series"][0].size(), 3u);
  EXPECT_EQ(out.find("PHANTOM^BREAST"), std::string::npos);  // no patient name by default
  ASSERT_EQ(test::run(cli() + " info " + (dir / "b").string() + " --keep-phi 2>/dev/null", &out),
            0);
  EXPECT_NE(out.find("PHANTOM^BREAST"), std::string::npos) << out;
}

TEST(Cli, ConvertWritesHuOrTheMaskAndNothingOnFailure) {
  test::TempDir dir("cli-convert");
  std::string out;
  ASSERT_EQ(
      test::run(cli() + " phantom thorax --size 64x64x16 --out " + (dir / "t").string(), &out), 0)
      << out;
  ASSERT_EQ(test::run(cli() + " convert " + (dir / "t").string() + " --out " +
                          (dir / "ct.nii.gz").string(),
                      &out),
            0)
      << out;
  EXPECT_NE(out.find("(HU)"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "ct.nii.gz"));
  ASSERT_EQ(test::run(cli() + " convert " + (dir / "t").string() + " --mask --out " +
                          (dir / "mask.nrrd").string(),
                      &out),
            0)
      << out;
  EXPECT_NE(out.find("14 labels"), std::string::npos) << out;
  // Failures leave no output file behind.
  EXPECT_NE(test::run(cli() + " convert " + (dir / "t").string() + " --series 9.9.9 --out " +
                          (dir / "x.nrrd").string(),
                      &out),
            0);
  EXPECT_NE(out.find("no series 9.9.9"), std::string::npos) << out;
  EXPECT_NE(
      test::run(cli() + " convert " + (dir / "t").string() + " --out " + (dir / "x.png").string(),
                &out),
      0);
  EXPECT_NE(out.find("unknown output format"), std::string::npos) << out;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find("x."), std::string::npos) << e.path();
    EXPECT_EQ(e.path().filename().string().find(".idv-part"), std::string::npos) << e.path();
  }
}

TEST(Cli, RefusesToOverwriteAFolderThatHoldsSomething) {
  test::TempDir dir("cli");
  std::ofstream(dir / "keep.txt") << "precious";
  std::string out;
  EXPECT_EQ(test::run(cli() + " phantom thorax --size 64x64x16 --out " + dir.path().string(), &out),
            1);
  EXPECT_NE(out.find(dir.path().string() + ": exists and is not empty"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
}

TEST(Cli, BadOptionsGiveAClearErrorAndWriteNothing) {
  test::TempDir dir("cli");
  const std::string target = (dir / "x").string();
  struct Case {
    std::string args;
    std::string message;
  };
  const Case cases[] = {
      {"phantom thorax --effects noise,sparkle", "unknown phantom effect 'sparkle'"},
      {"phantom thorax --size 12x12", "--size '12x12': expected NXxNYxNZ"},
      {"phantom thorax --spacing 0,1,1", "--spacing '0,1,1'"},
      {"phantom thorax --effects bias", "apply to the breast DCE-MRI phantom, not to CT"},
      {"phantom breast-dce --phases 0", "needs 1 to 64 phases"},
      {"phantom liver", "liver"},
  };
  for (const Case& c : cases) {
    std::string out;
    EXPECT_NE(test::run(cli() + " " + c.args + " --out " + target, &out), 0) << c.args;
    EXPECT_NE(out.find(c.message), std::string::npos) << c.args << " -> " << out;
    EXPECT_FALSE(fs::exists(target)) << c.args;
  }
  // And no temporary leftovers in the parent folder.
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace idv
