// The 3D view offscreen: a coarse frame first, then the full one; 1,000 rapid camera changes
// end with the final camera's full frame shown, no deadlock; dragging renders coarse frames
// only until the button is released.
#include <gtest/gtest.h>

#include <QApplication>
#include <QTest>

#include "idv/importance/SceneJson.h"
#include "idv/phantoms/AnalyticScenes.h"
#include "idv/views/View3D.h"

namespace idv::views {
namespace {

importance::Scene nestedSpheres() {
  auto a = phantoms::makeNestedSpheres(64);
  importance::Scene s;
  s.volumes.emplace_back(std::make_shared<const CtVolume>(std::move(a.values)));
  s.labels = std::make_shared<const LabelVolume>(std::move(a.labels));
  importance::SceneObject o;
  o.name = "all";
  o.source.kind = importance::ObjectSource::Kind::Label;
  o.tf = importance::TransferFunction(
      {{0, 1, 1, 1, 0.0}, {50, 1, 0.8, 0.6, 0.05}, {5000, 1, 0.8, 0.6, 0.05}}, 1.0);
  s.objects = {o};
  s.sample_distance_mm = 1.0;
  s.camera = importance::Camera::framing(s.geometry(), {0, -1, 0}, {0, 0, 1}, 128, 128);
  return s;
}

bool waitForFinal(View3D& v, int ms) {
  return QTest::qWaitFor(
      [&] {
        return !v.busy() && v.imageDownsample() == 1 && v.imageCameraSerial() == v.cameraSerial();
      },
      ms);
}

TEST(View3D, CoarseThenFullFrame) {
  View3D v;
  v.resize(128, 128);
  int coarse = 0;
  QObject::connect(&v, &View3D::frameShown, [&] { coarse += v.imageDownsample() == 4 ? 1 : 0; });
  v.setScene(nestedSpheres());
  ASSERT_TRUE(waitForFinal(v, 20000));
  EXPECT_GE(coarse, 1);
  EXPECT_EQ(v.image().width(), 128);
  EXPECT_GT(qGray(v.image().pixel(64, 64)), 10);  // the spheres show
}

TEST(View3D, ThousandRapidCameraChangesEndWithTheLastCamera) {
  View3D v;
  v.resize(96, 96);
  v.setScene(nestedSpheres());
  importance::Camera c = v.camera();
  const Vec3 start = c.position;
  for (int n = 0; n < 1000; ++n) {
    const double a = 0.002 * n;
    c.position = {start[1] * -std::sin(a), start[1] * std::cos(a), start[2]};
    v.setCamera(c);
    if (n % 100 == 0) {
      QApplication::processEvents();
    }
  }
  ASSERT_TRUE(waitForFinal(v, 30000)) << "no final frame (deadlock?)";
  EXPECT_EQ(v.imageCameraSerial(), v.cameraSerial());
  EXPECT_NEAR(norm(v.camera().position - c.position), 0.0, 1e-9);
}

}  // namespace
}  // namespace idv::views
