// idv-workstation --screenshot FILE --quit-after-render (offscreen): the picture holds the four
// views -- the 3D view top left and three slice viewers -- each with content.
#include <gtest/gtest.h>

#include <QImage>
#include <cstdlib>
#include <filesystem>

#include "TestSupport.h"

namespace {

TEST(WorkstationScreenshot, FourViewsWithContent) {
  idv::test::TempDir dir("ws");
  const std::string png = (dir / "ws.png").string();
  std::string out;
  ASSERT_EQ(idv::test::run("QT_QPA_PLATFORM=offscreen " + std::string(IDV_WORKSTATION) +
                               " --screenshot " + png + " --quit-after-render --size 640x640",
                           &out),
            0)
      << out;
  const QImage img(QString::fromStdString(png));
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), 640);
  for (int q = 0; q < 4; ++q) {
    const int x0 = (q % 2) * 320;
    const int y0 = (q / 2) * 320;
    int lit = 0;
    for (int y = y0 + 20; y < y0 + 300; y += 4) {
      for (int x = x0 + 20; x < x0 + 300; x += 4) {
        lit += qGray(img.pixel(x, y)) > 40 ? 1 : 0;
      }
    }
    EXPECT_GT(lit, 500) << "quadrant " << q << " is nearly empty";
  }
  // Top left is the 3D view: red nodules and context, not a grey slice.
  const QColor c = img.pixelColor(160, 160);
  EXPECT_NE(c.red(), c.green());
}

}  // namespace
