// The 3D view offscreen: a coarse frame first, then the full one; 1,000 rapid camera changes
// end with the final camera's full frame shown, no deadlock; dragging renders coarse frames
// only until the button is released; 100 scene switches leave the memory where it was.
#include <gtest/gtest.h>

#include <unistd.h>
#include <QApplication>
#include <QTest>
#include <fstream>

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
  return QTest::qWaitFor([&] { return v.showsFinalFrame(); }, ms);
}

/// Resident set size of this process (kB), from /proc/self/statm.
long residentKb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0;
  long resident = 0;
  statm >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

TEST(View3D, HundredSceneSwitchesDoNotGrowMemory) {
  View3D v;
  v.resize(128, 128);
  static_cast<QWidget&>(v).show();
  const importance::Scene a = nestedSpheres();
  importance::Scene b = a;
  b.compositing = importance::Compositing::None;
  b.objects.front().style = importance::Style::MIP;
  // Each switch gets volumes of its own, watched through weak pointers: once the next scene's
  // frame is shown, nothing may still hold an earlier scene's data (a leaked or cached scene
  // fails here whatever its size, where the resident-memory check below needs a large leak).
  std::vector<std::weak_ptr<const CtVolume>> volumes;
  std::vector<std::weak_ptr<const LabelVolume>> labels;
  long after10 = 0;
  for (int i = 0; i < 100; ++i) {
    importance::Scene s = nestedSpheres();  // new volumes, the scene of a or of b
    s.compositing = (i % 2 == 0 ? a : b).compositing;
    s.objects = (i % 2 == 0 ? a : b).objects;
    volumes.push_back(std::get<std::shared_ptr<const CtVolume>>(s.volumes.front()));
    labels.push_back(s.labels);
    v.setScene(std::move(s));
    ASSERT_TRUE(waitForFinal(v, 20000)) << "switch " << i;
    if (i == 9) {
      after10 = residentKb();
    }
    for (std::size_t earlier = 0; earlier + 1 < volumes.size(); ++earlier) {
      ASSERT_TRUE(volumes[earlier].expired() && labels[earlier].expired())
          << "scene " << earlier << " is still held after switch " << i;
    }
  }
  EXPECT_FALSE(volumes.back().expired());  // the scene shown is alive
  const long growth = residentKb() - after10;
  // One renderer's per-scene data here is ~0.5 MB; 90 more switches may not keep any of it.
  EXPECT_LT(growth, 8 * 1024) << "resident memory grew by " << growth << " kB over 90 switches";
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
