// idv-workstation --screenshot FILE --quit-after-render: the window with the importance-driven
// plugin's four views (3D top left, axial, coronal, sagittal) and its docks, after detection
// and "go to finding". Offscreen: every view has content and the 3D view shows the red focus.
// Under xvfb-run (an X server, as a user's display), opening the same thorax phantom written as
// DICOM (--open DIR): compared with tests/golden/workstation.png,
// tolerance: mean absolute difference <= 2 grey levels and at most 2% of the pixels differing
// by more than 40 (fonts and anti-aliasing may differ between machines; the pictures must not).
// Regenerate on purpose only: IDV_UPDATE_GOLDEN=1.
#include <gtest/gtest.h>

#include <QImage>
#include <cstdlib>
#include <filesystem>

#include "TestSupport.h"

namespace {

const char* kSize = "1000x750";

int litPixels(const QImage& img, QRect r, int minGrey) {
  int lit = 0;
  for (int y = r.top(); y <= r.bottom(); y += 3) {
    for (int x = r.left(); x <= r.right(); x += 3) {
      lit += qGray(img.pixel(x, y)) > minGrey ? 1 : 0;
    }
  }
  return lit;
}

TEST(WorkstationScreenshot, FourViewsWithContentOffscreen) {
  idv::test::TempDir dir("ws");
  const std::string png = (dir / "ws.png").string();
  std::string out;
  ASSERT_EQ(idv::test::run("QT_QPA_PLATFORM=offscreen " + std::string(IDV_WORKSTATION) +
                               " --screenshot " + png + " --quit-after-render --size " + kSize,
                           &out),
            0)
      << out;
  const QImage img(QString::fromStdString(png));
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), 1000);
  EXPECT_GE(img.height(), 750);  // the docks may ask for a little more
  // The views fill the left two thirds below the menu and tab bars.
  const int w = 660;
  const int top = 60;
  const int h = 690;
  for (int q = 0; q < 4; ++q) {
    const QRect r((q % 2) * w / 2 + 10, top + (q / 2) * h / 2 + 10, w / 2 - 20, h / 2 - 30);
    EXPECT_GT(litPixels(img, r, 40), 1000) << "view " << q << " is nearly empty";
  }
  // Top left is the 3D view: reddish context and focus, not a grey slice.
  int red = 0;
  for (int y = top; y < top + h / 2; y += 2) {
    for (int x = 0; x < w / 2; x += 2) {
      const QColor c = img.pixelColor(x, y);
      red += c.red() > c.green() + 40 ? 1 : 0;
    }
  }
  EXPECT_GT(red, 500);
}

TEST(WorkstationScreenshot, MatchesTheGoldenImageUnderXvfb) {
  if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "xvfb-run is not installed: golden screenshot not compared";
  }
  idv::test::TempDir dir("ws-x");
  const std::string png = (dir / "ws.png").string();
  std::string out;
  // The workstation's demo thorax, written as DICOM and opened as a PACS export would be.
  ASSERT_EQ(
      idv::test::run(std::string(IDV_CLI) + " phantom thorax --out " + (dir / "thorax").string() +
                         " --size 256x256x80 --spacing 1.4,1.4,4.0 --effects noise,pve",
                     &out),
      0)
      << out;
  ASSERT_EQ(idv::test::run("env -u QT_QPA_PLATFORM xvfb-run -a -s '-screen 0 1280x1024x24' " +
                               std::string(IDV_WORKSTATION) + " --open " +
                               (dir / "thorax" / "CT").string() + " --screenshot " + png +
                               " --quit-after-render --size " + kSize,
                           &out),
            0)
      << out;
  const QImage img = QImage(QString::fromStdString(png)).convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(img.isNull());
  const std::filesystem::path golden =
      std::filesystem::path(IDV_SOURCE_DIR) / "tests" / "golden" / "workstation.png";
  if (std::getenv("IDV_UPDATE_GOLDEN") != nullptr) {
    ASSERT_TRUE(img.save(QString::fromStdString(golden.string())));
    GTEST_SKIP() << "golden image written: " << golden;
  }
  const QImage ref =
      QImage(QString::fromStdString(golden.string())).convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(ref.isNull()) << golden << " missing; run with IDV_UPDATE_GOLDEN=1 to create it";
  ASSERT_EQ(img.size(), ref.size());
  double sum = 0.0;
  long far = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const int d = std::abs(qGray(img.pixel(x, y)) - qGray(ref.pixel(x, y)));
      sum += d;
      far += d > 40 ? 1 : 0;
    }
  }
  const double n = static_cast<double>(img.width()) * img.height();
  // Measured against its own golden on this machine: mean 0.079 grey levels, 0.05% of the
  // pixels more than 40 apart (the same in repeated runs). The bounds leave 6x and 10x of that;
  // a blank 3D view or a missing overlay moves several percent of the window.
  constexpr double kMeanGrey = 0.5;
  constexpr double kFarFraction = 0.005;
  EXPECT_LE(sum / n, kMeanGrey);
  EXPECT_LE(static_cast<double>(far) / n, kFarFraction);
  if (sum / n > kMeanGrey || static_cast<double>(far) / n > kFarFraction) {
    img.save(QString::fromStdString(
        (std::filesystem::current_path() / "workstation-actual.png").string()));
  }
}

}  // namespace
