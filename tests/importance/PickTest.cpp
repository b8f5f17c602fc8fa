// Picking in the 3D view (Renderer::pick) and its inverse, Camera::project: a click returns the
// first visible sample of the most important object on the pixel's ray, in LPS mm.
#include <gtest/gtest.h>

#include "RenderTestScenes.h"
#include "idv/importance/Renderer.h"

namespace {

using namespace idv;
using namespace idv::importance;
using namespace idv::importance::test;

TEST(CameraProject, InvertsRayForPerspectiveAndOrthographic) {
  for (const bool parallel : {false, true}) {
    Camera c;
    c.position = {40, -250, 60};
    c.focal_point = {5, 0, -3};
    c.view_up = {0, 0, 1};
    c.parallel = parallel;
    c.width = 320;
    c.height = 200;
    for (const auto& [px, py] : {std::pair{0.0, 0.0}, std::pair{159.5, 99.5},
                                 std::pair{319.0, 12.0}, std::pair{37.25, 180.0}}) {
      const Ray r = c.ray(px, py);
      const auto back = c.project(r.origin + 123.0 * r.direction);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR((*back)[0], px, 1e-9);
      EXPECT_NEAR((*back)[1], py, 1e-9);
    }
  }
  Camera c;
  EXPECT_FALSE(c.project(c.position - c.viewDirection()).has_value());  // behind the eye
}

Scene twoSpheres() {
  // Value 100 everywhere inside the volume; a big sphere (context) in front of a small one
  // (focus) along the view direction +y.
  Scene s;
  s.volumes.emplace_back(field(48, 48, 48, 1.0, [](const Vec3&) { return 100.0f; }));
  s.objects.push_back(object("context", sphere({0, -10, 0}, 9), 0.2, step(50, 1, 1, 1, 0.2)));
  s.objects.push_back(object("focus", sphere({0, 10, 0}, 5), 1.0, step(50, 1, 0, 0, 0.5)));
  s.camera = orthoFront(64, 30);
  s.sample_distance_mm = 0.25;
  return s;
}

// An orbit's views turn the eye about the focal point around view_up: the distance to the
// focal point and the height along up stay, a quarter turn moves the eye a quarter circle
// (anterior to the patient's left for up = superior), a full turn comes back.
TEST(CameraOrbit, TurnsTheEyeAboutTheFocalPointAroundUp) {
  Camera c;
  c.position = {10, -300, 50};
  c.focal_point = {10, 0, 20};
  c.view_up = {0, 0, 2};  // not unit: orbited normalises it
  const Camera q = c.orbited(0.5 * 3.14159265358979);
  EXPECT_NEAR(norm(q.position - q.focal_point), norm(c.position - c.focal_point), 1e-9);
  EXPECT_NEAR(q.position[2], 50.0, 1e-9);
  EXPECT_NEAR(q.position[0], 10.0 + 300.0, 1e-9);  // -y turned about +z: +x
  EXPECT_NEAR(q.position[1], 0.0, 1e-9);
  const Camera full = c.orbited(2.0 * 3.14159265358979);
  EXPECT_NEAR(norm(full.position - c.position), 0.0, 1e-6);
  EXPECT_EQ(q.focal_point, c.focal_point);
}

TEST(RendererPick, MostImportantObjectBehindALessImportantOne) {
  Renderer r(twoSpheres());
  const Camera cam = r.scene().camera;
  const auto centre = cam.project({0, 10, 0});
  ASSERT_TRUE(centre.has_value());
  const auto hit = r.pick(cam, (*centre)[0], (*centre)[1]);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->object, 1);
  // The focus sphere's near surface: y = 10 - 5 along the ray through its centre.
  EXPECT_NEAR(hit->lps[1], 5.0, 0.5);
  EXPECT_NEAR(hit->lps[0], 0.0, 0.6);
  EXPECT_NEAR(hit->lps[2], 0.0, 0.6);
}

TEST(RendererPick, OnlyContextGivesItsFirstSampleAndEmptyRaysMiss) {
  Renderer r(twoSpheres());
  const Camera cam = r.scene().camera;
  // Through the context only (above the focus, inside the context's silhouette).
  const auto p = cam.project({0, -10, 7});
  const auto hit = r.pick(cam, (*p)[0], (*p)[1]);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->object, 0);
  EXPECT_NEAR(norm(hit->lps - Vec3{0, -10, 0}), 9.0, 0.6);
  EXPECT_LT(hit->lps[1], -10.0);  // the near half
  // A corner pixel misses both spheres; a ray outside the volume misses the box.
  EXPECT_FALSE(r.pick(cam, 0, 0).has_value());
  Camera away = cam;
  away.focal_point = {0, -300, 500};
  away.position = {0, -300, 400};
  away.view_up = {0, 1, 0};
  EXPECT_FALSE(r.pick(away, 32, 32).has_value());
}

TEST(RendererPick, TransparentObjectsAreNotPicked) {
  Scene s = twoSpheres();
  s.objects[1].tf = step(5000, 1, 0, 0, 0.5);  // the focus is fully transparent
  Renderer r(std::move(s));
  const Camera cam = r.scene().camera;
  const auto c = cam.project({0, 10, 0});
  const auto hit = r.pick(cam, (*c)[0], (*c)[1]);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->object, 0);  // only the context is visible there
}

}  // namespace
