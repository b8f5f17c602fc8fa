// The slice viewer widget offscreen (QT_QPA_PLATFORM=offscreen): wheel and Page Up/Down scroll
// one slice, a click moves the shared cursor within the view's plane and tells the others,
// window presets change the picture, labels are overlaid.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>

#include "idv/views/SliceViewer.h"

namespace idv::views {
namespace {

std::shared_ptr<CtVolume> phantom() {
  auto v = std::make_shared<CtVolume>(
      Geometry({64, 64, 16}, {0.8, 0.8, 2.0}, {-25.2, -25.2, -15.0}), -1000);
  for (std::int64_t k = 0; k < 16; ++k)
    for (std::int64_t j = 0; j < 64; ++j)
      for (std::int64_t i = 0; i < 64; ++i)
        v->at(i, j, k) =
            static_cast<std::int16_t>(i < 32 ? -850 : 40);  // lung left half, tissue right
  return v;
}

TEST(SliceViewer, WheelAndPageKeysScrollOneSlice) {
  auto cursor = std::make_shared<SliceCursor>(phantom()->geometry());
  SliceViewer axial(SliceOrientation::Axial);
  axial.resize(300, 300);
  axial.setVolume(phantom(), cursor);
  QSignalSpy moved(&axial, &SliceViewer::cursorMoved);
  const double z = cursor->position()[2];
  QWheelEvent wheel(QPointF(150, 150), axial.mapToGlobal(QPointF(150, 150)), QPoint(),
                    QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&axial, &wheel);
  EXPECT_NEAR(cursor->position()[2], z + 2.0, 1e-9);
  QTest::keyClick(&axial, Qt::Key_PageDown);
  QTest::keyClick(&axial, Qt::Key_PageDown);
  EXPECT_NEAR(cursor->position()[2], z - 2.0, 1e-9);
  EXPECT_EQ(moved.count(), 3);
}

TEST(SliceViewer, ClickMovesTheSharedCursorInTheViewPlane) {
  auto volume = phantom();
  auto cursor = std::make_shared<SliceCursor>(volume->geometry());
  SliceViewer axial(SliceOrientation::Axial);
  SliceViewer coronal(SliceOrientation::Coronal);
  axial.resize(320, 320);
  coronal.resize(320, 320);
  axial.setVolume(volume, cursor);
  coronal.setVolume(volume, cursor);
  QObject::connect(&axial, &SliceViewer::cursorMoved, &coronal, &SliceViewer::refresh);
  const double z = cursor->position()[2];
  // Click where LPS (10, -5) shows in the axial view.
  const SliceFrame f = cursor->frame(SliceOrientation::Axial, 0.8);
  const auto uv = SliceCursor::lpsToPixel(f, {10.0, -5.0, z});
  const QPointF w = axial.sliceToWidget({uv[0], uv[1]});
  QTest::mouseClick(&axial, Qt::LeftButton, Qt::NoModifier, w.toPoint());
  EXPECT_NEAR(cursor->position()[0], 10.0, 0.8);  // within a widget pixel's worth of mm
  EXPECT_NEAR(cursor->position()[1], -5.0, 0.8);
  EXPECT_DOUBLE_EQ(cursor->position()[2], z);
  EXPECT_NEAR(cursor->slicePositionMm(SliceOrientation::Coronal), cursor->position()[1], 1e-12);
  // Widget <-> slice mapping round trip.
  const QPointF back = axial.widgetToSlice(axial.sliceToWidget({12.0, 7.0}));
  EXPECT_NEAR(back.x(), 12.0, 1e-9);
  EXPECT_NEAR(back.y(), 7.0, 1e-9);
}

TEST(SliceViewer, WindowPresetsAndLabelsReachThePicture) {
  auto volume = phantom();
  auto cursor = std::make_shared<SliceCursor>(volume->geometry());
  SliceViewer axial(SliceOrientation::Axial);
  axial.resize(256, 256);
  axial.setVolume(volume, cursor);
  const auto presets = ctWindowPresets();
  axial.setWindow(presets[0]);  // lung: -850 HU is dark grey, 40 HU bright
  const QImage lung = axial.sliceImage();
  ASSERT_FALSE(lung.isNull());
  // Patient's right (-x, lung half) on the screen's left.
  const int left = qGray(lung.pixel(lung.width() / 4, lung.height() / 2));
  const int right = qGray(lung.pixel(3 * lung.width() / 4, lung.height() / 2));
  EXPECT_LT(left, right);
  EXPECT_NEAR(left, std::lround(255.0 * (-850.0 + 1350.0) / 1500.0), 2);
  axial.setWindow(presets[1]);  // mediastinum: lung black, tissue mid-grey
  EXPECT_EQ(qGray(axial.sliceImage().pixel(axial.sliceImage().width() / 4,
                                           axial.sliceImage().height() / 2)),
            0);
  auto labels = std::make_shared<LabelVolume>(volume->geometry());
  labels->setLabel({1, "mask", {0, 255, 0}});
  for (std::int64_t k = 0; k < 16; ++k)
    for (std::int64_t j = 0; j < 64; ++j)
      for (std::int64_t i = 0; i < 16; ++i)
        labels->voxels().at(i, j, k) = 1;
  axial.setLabels(labels, 0.5);
  const QColor c = axial.sliceImage().pixelColor(2, axial.sliceImage().height() / 2);
  EXPECT_GT(c.green(), c.red() + 60);
}

// Key S toggles the thin slab: a bright voxel two slices off the plane shows in the 10 mm MIP
// and not in the plain slice; the slab follows scrolling.
TEST(SliceViewer, KeySTogglesTheTenMillimetreMipSlab) {
  auto v = std::make_shared<CtVolume>(
      Geometry({64, 64, 16}, {0.8, 0.8, 2.0}, {-25.2, -25.2, -15.0}), -850);
  v->at(32, 32, 10) = 200;
  auto cursor = std::make_shared<SliceCursor>(v->geometry());
  cursor->setPosition(v->geometry().indexToLps(Index3{32, 32, 8}));
  SliceViewer axial(SliceOrientation::Axial);
  axial.resize(300, 300);
  axial.setVolume(v, cursor);
  axial.setWindow({"W", 0.0, 2000.0});
  const auto brightest = [&] {
    int best = 0;
    const QImage& img = axial.sliceImage();
    for (int y = 0; y < img.height(); ++y) {
      for (int x = 0; x < img.width(); ++x) {
        best = std::max(best, qRed(img.pixel(x, y)));
      }
    }
    return best;
  };
  const int lung = brightest();
  EXPECT_FALSE(axial.slabOn());
  EXPECT_DOUBLE_EQ(axial.slab().thickness_mm, 10.0);
  EXPECT_EQ(axial.slab().mode, SlabMode::Mip);
  QTest::keyClick(&axial, Qt::Key_S);
  EXPECT_TRUE(axial.slabOn());
  EXPECT_GT(brightest(), lung + 50) << "the voxel 4 mm off the plane is not in the MIP";
  QTest::keyClick(&axial, Qt::Key_PageUp);  // k = 9: the voxel still inside the slab
  EXPECT_GT(brightest(), lung + 50);
  QTest::keyClick(&axial, Qt::Key_S);
  EXPECT_FALSE(axial.slabOn());
  EXPECT_LE(brightest(), lung + 1) << "plain slice at k = 9 shows the voxel at k = 10";
}

}  // namespace
}  // namespace idv::views
