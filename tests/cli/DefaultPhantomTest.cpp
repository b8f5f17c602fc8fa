// The default thorax phantom at full size (512 x 512 x 160), as `idv phantom thorax` makes it:
// dcmdump and dciodvfy accept every file.
#include <gtest/gtest.h>

#include "TestSupport.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/importance/Image.h"

namespace idv {
namespace {

TEST(DefaultThoraxPhantom, EveryFilePassesDcmdumpAndDciodvfy) {
  if (!test::haveProgram("dciodvfy") || !test::haveProgram("dcmdump")) {
    GTEST_SKIP() << "dciodvfy/dcmdump not installed (scripts/install-deps.sh installs them)";
  }
  test::TempDir dir("default-thorax");
  std::string out;
  ASSERT_EQ(test::run(std::string(IDV_CLI) + " phantom thorax --out " + (dir / "d").string(), &out),
            0)
      << out;
  auto files = dicom::filesIn(dir / "d" / "CT");
  ASSERT_EQ(files.size(), 160u);
  files.push_back(dir / "d" / "SEG" / "nodules.dcm");
  // One validator run over all files; any "Error" line fails.
  std::string list;
  for (const auto& f : files) {
    list += " '" + f.string() + "'";
  }
  std::string report;
  test::run(
      "for f in" + list + "; do dciodvfy \"$f\" 2>&1 | grep '^Error' | sed \"s|^|$f: |\"; done",
      &report);
  EXPECT_TRUE(report.empty()) << report.substr(0, 2000);
  EXPECT_EQ(test::run("dcmdump -q" + list + " > /dev/null"), 0);
}

TEST(Demo, WritesThePhantomAndTheImportanceDrivenView) {
  test::TempDir dir("demo");
  std::string out;
  ASSERT_EQ(
      test::run(std::string(IDV_CLI) + " demo --headless --out " + (dir / "d").string(), &out), 0)
      << out;
  EXPECT_NE(out.find("14 nodules"), std::string::npos) << out;
  EXPECT_NE(out.find("(mimp-conical): prepare"), std::string::npos) << out;
  EXPECT_EQ(dicom::filesIn(dir / "d" / "thorax" / "CT").size(), 160u);
  for (const char* png : {"thorax-importance.png", "thorax-dvr.png"}) {
    const auto image = importance::readPng(dir / "d" / png);
    EXPECT_EQ(image.width, 512) << png;
    EXPECT_EQ(image.height, 512) << png;
  }
  // The three slice views through the first finding, its region overlaid (orange over grey).
  for (const char* png : {"thorax-axial.png", "thorax-coronal.png", "thorax-sagittal.png"}) {
    const auto image = importance::readPng(dir / "d" / png);
    EXPECT_GT(image.width, 100) << png;
    int overlay = 0;
    for (const auto& px : image.pixels) {
      overlay += px.r > px.b + 0.2f ? 1 : 0;
    }
    EXPECT_GT(overlay, 10) << png << ": the finding is not overlaid";
  }
  // The cut-away changes the picture: the two views differ where the nodules are revealed.
  const auto cut = importance::readPng(dir / "d" / "thorax-importance.png");
  const auto dvr = importance::readPng(dir / "d" / "thorax-dvr.png");
  int differing = 0;
  for (std::size_t i = 0; i < cut.pixels.size(); ++i) {
    differing += std::abs(cut.pixels[i].g - dvr.pixels[i].g) > 0.1f ? 1 : 0;
  }
  EXPECT_GT(differing, 5000);
}

}  // namespace
}  // namespace idv
