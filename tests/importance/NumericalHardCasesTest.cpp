// Numerical hard cases in one place, each asserting the number: degenerate eigenvalues, a zero
// importance sum (Eq. 4.1), fully opaque and fully transparent transfer functions, rays that
// graze the volume's corner or start inside it, cameras on an axis, a 1-voxel-thick volume and
// float32 extremes (huge, infinite, NaN voxels). Outputs are finite and within [0, 1]. Related
// cases live next to their module: alpha_avg = 0 and unreachable VPImC targets in
// VisibilityTest, constant and single-slice CT in DetectionHardCases.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "RenderTestScenes.h"
#include "idv/core/Errors.h"
#include "idv/detection/BlobMeasure.h"
#include "idv/detection/SymmetricEigen.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"

namespace {

using namespace idv;
using namespace idv::importance;
using namespace idv::importance::test;

/// Every channel finite and in [0, 1]; returns the summed alpha, which every caller checks (a
/// renderer that turned every hard case into a blank image would pass the range checks alone).
[[nodiscard]] double checkImage(const RgbaImage& img) {
  double alpha = 0.0;
  for (const Rgba& p : img.pixels) {
    for (const float c : {p.r, p.g, p.b, p.a}) {
      EXPECT_TRUE(std::isfinite(c));
      EXPECT_GE(c, 0.0F);
      EXPECT_LE(c, 1.0F);
    }
    alpha += static_cast<double>(p.a);
  }
  return alpha;
}

Scene cube(float value, TransferFunction tf, int n = 24) {
  Scene s;
  s.volumes.emplace_back(field(n, n, n, 1.0, [value](const Vec3&) { return value; }));
  s.objects.push_back(object("all", everything(), 1.0, std::move(tf)));
  s.camera = orthoFront(32, 20);
  s.sample_distance_mm = 0.5;
  return s;
}

TEST(NumericalHardCases, DegenerateEigenvaluesAreExactAndBlobMeasuresFinite) {
  using detection::SymMat3;
  const auto triple = detection::eigenvaluesAscending(SymMat3{-2, 0, 0, -2, 0, -2});
  for (const double l : triple) {
    EXPECT_NEAR(l, -2.0, 1e-12);
  }
  const auto zero = detection::eigenvaluesAscending(SymMat3{});
  for (const double l : zero) {
    EXPECT_EQ(l, 0.0);
  }
  // A double root: the trigonometric closed form loses half the digits there (acos near 1), so
  // the bound is 1e-7 of the spectrum's scale -- far below what the blob measures resolve.
  const auto dbl = detection::eigenvaluesAscending(SymMat3{-1, 0, 0, -1, 0, -3});
  EXPECT_NEAR(dbl[0], -3.0, 3e-7);
  EXPECT_NEAR(dbl[1], -1.0, 3e-7);
  EXPECT_NEAR(dbl[2], -1.0, 3e-7);
  EXPECT_NEAR(dbl[0] + dbl[1] + dbl[2], -5.0, 1e-12);  // the trace holds exactly
  for (const SymMat3& m : {SymMat3{}, SymMat3{-2, 0, 0, -2, 0, -2}, SymMat3{1e-300, 0, 0, 0, 0, 0},
                           SymMat3{-1e150, 0, 0, -1e150, 0, -1e150}}) {
    const auto e = detection::eigenvaluesByMagnitude(m);
    for (const double v :
         {detection::dotMeasure(e), detection::lineMeasure(e), detection::planeMeasure(e)}) {
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_GE(v, 0.0);
    }
  }
}

TEST(NumericalHardCases, ZeroImportanceSumOnARayKeepsEveryObjectDense) {
  // A context sphere of importance 0 beside the focus: on its rays the sum of Eq. 4.1 is 0 and
  // the documented limit is S = 1, so those pixels equal plain DVR exactly.
  Scene s;
  s.volumes.emplace_back(field(48, 48, 48, 1.0, [](const Vec3&) { return 100.0f; }));
  s.objects.push_back(object("context", sphere({-12, 0, 0}, 8), 0.0, step(50, 1, 1, 1, 0.3)));
  s.objects.push_back(object("focus", sphere({12, 0, 0}, 6), 1.0, step(50, 1, 0, 0, 0.5)));
  s.camera = orthoFront(64, 24);
  s.sample_distance_mm = 0.5;
  Scene dvr = s;
  s.compositing = Compositing::AImCImage;
  Renderer aimc(s);
  Renderer plain(dvr);
  const RgbaImage a = aimc.render();
  const RgbaImage b = plain.render();
  EXPECT_GT(checkImage(a), 0.0);
  const auto c = s.camera.project({-12, 0, 0});
  const int x = static_cast<int>((*c)[0]);
  const int y = static_cast<int>((*c)[1]);
  EXPECT_GT(b.at(x, y).a, 0.5F);
  EXPECT_EQ(a.at(x, y).a, b.at(x, y).a);
  EXPECT_EQ(a.at(x, y).r, b.at(x, y).r);
}

TEST(NumericalHardCases, FullyOpaqueAndFullyTransparentTransferFunctions) {
  Renderer opaque(cube(100, TransferFunction({{-1e6, 1, 1, 1, 1.0}, {1e6, 1, 1, 1, 1.0}}, 1.0)));
  const RgbaImage o = opaque.render();
  // The centre ray meets 24 mm of fully opaque material: opaque within early termination; and
  // so is every pixel that sees the cube at all (no partly transparent ray through it).
  EXPECT_GE(o.at(16, 16).a, kEarlyTerminationOpacity);
  std::size_t seen = 0;
  for (const Rgba& p : o.pixels) {
    if (p.a > 0.0F) {
      ++seen;
      EXPECT_GE(p.a, kEarlyTerminationOpacity);
    }
  }
  EXPECT_GT(seen, o.pixels.size() / 4);
  EXPECT_GE(checkImage(o),
            static_cast<double>(seen) * static_cast<double>(kEarlyTerminationOpacity));
  Renderer clear(cube(100, TransferFunction({{-1e6, 1, 1, 1, 0.0}, {1e6, 1, 1, 1, 0.0}}, 1.0)));
  EXPECT_EQ(checkImage(clear.render()), 0.0);
}

TEST(NumericalHardCases, GrazingTheCornerAndStartingInsideTheVolume) {
  Scene s = cube(100, step(50, 1, 1, 1, 0.2));
  // A ray along the volume's edge: the camera looks along +y through x = z = -11.5 (the box of
  // the voxel centres' cells), exactly on the corner line.
  s.camera = orthoFront(32, 20);
  const double edge = -12.0;  // box edge: -(n/2) voxels of 1 mm
  s.camera.position = {edge, -300, edge};
  s.camera.focal_point = {edge, 0, edge};
  Renderer graze(s);
  const RgbaImage g = graze.render();
  EXPECT_GT(checkImage(g), 0.0);
  // Pixel (16, 15) looks along x = z = -11.375 mm, 0.625 mm inside both faces of the corner;
  // pixel (15, 16) along x = -12.625 mm, just outside; (0, 0) far outside.
  EXPECT_NEAR(g.at(16, 15).a, 1.0 - std::pow(0.8, 24.0), 0.02);
  EXPECT_EQ(g.at(15, 16).a, 0.0F);
  EXPECT_EQ(g.at(0, 0).a, 0.0F);
  // A perspective eye inside the volume: only what lies in front is composited.
  Scene in = cube(100, step(50, 1, 1, 1, 0.2));
  in.camera.parallel = false;
  in.camera.position = {0, 0, 0};
  in.camera.focal_point = {0, 10, 0};
  in.camera.view_angle_deg = 60;
  Renderer inside(in);
  const RgbaImage i = inside.render();
  EXPECT_GT(checkImage(i), 0.0);
  // 12 mm of material at 0.2 per mm in front of the eye: 1 - 0.8^12 = 0.93.
  EXPECT_NEAR(i.at(16, 16).a, 1.0 - std::pow(0.8, 12.0), 0.02);
}

TEST(NumericalHardCases, CamerasOnAnAxis) {
  Scene s = cube(100, step(50, 1, 1, 1, 0.2));
  const Geometry& g = s.geometry();
  // Looking straight down the superior axis with a view-up along it is refused, not NaN.
  Camera bad = s.camera;
  bad.position = {0, 0, 300};
  bad.focal_point = {0, 0, 0};
  bad.view_up = {0, 0, 1};
  EXPECT_THROW(bad.validate(), InputError);
  // The framing helpers pick a usable view-up for every axis direction.
  for (const char* from : {"superior", "inferior", "anterior", "posterior", "left", "right"}) {
    Camera c = cameraFromJson(nlohmann::json{{"from", from}}, g, 32, 32);
    EXPECT_NO_THROW(c.validate()) << from;
    Vec3 right;
    Vec3 up;
    c.basis(right, up);
    EXPECT_NEAR(norm(right), 1.0, 1e-9) << from;
    EXPECT_NEAR(norm(up), 1.0, 1e-9) << from;
    Renderer r(s);
    EXPECT_GT(checkImage(r.render(&c)), 0.0) << from;
  }
}

TEST(NumericalHardCases, OneVoxelThickVolume) {
  Scene s;
  s.volumes.emplace_back(field(16, 16, 1, 1.0, [](const Vec3&) { return 100.0f; }));
  s.objects.push_back(object("all", everything(), 1.0, step(50, 1, 1, 1, 0.5)));
  s.camera = orthoFront(16, 4);  // looking along y across the single slice, 0.5 mm pixels
  s.sample_distance_mm = 0.5;
  Renderer side(s);
  const RgbaImage a = side.render();
  // The slab is 1 mm thick in z: rays at z = 0 cross 16 mm of material, rays above miss.
  EXPECT_GT(a.at(8, 8).a, 0.9F);
  EXPECT_EQ(a.at(8, 0).a, 0.0F);
  EXPECT_GT(checkImage(a), 0.0);
  Camera top = Camera::framing(s.geometry(), {0, 0, 1}, {0, 1, 0}, 16, 16, true);
  const RgbaImage b = side.render(&top);  // straight through 1 mm of it: 0.5 per mm
  EXPECT_GT(checkImage(b), 0.0);
  EXPECT_NEAR(b.at(8, 8).a, 0.5F, 0.05F);
}

TEST(NumericalHardCases, Float32ExtremesInTheVolume) {
  const float big = std::numeric_limits<float>::max();
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Scene s;
  s.volumes.emplace_back(field(24, 24, 24, 1.0, [&](const Vec3& p) {
    const int k = static_cast<int>(std::lround(p[2])) % 6;
    switch ((k + 6) % 6) {
      case 0:
        return big;
      case 1:
        return -big;
      case 2:
        return inf;
      case 3:
        return -inf;
      case 4:
        return nan;
      default:
        return 100.0f;
    }
  }));
  s.objects.push_back(object("all", everything(), 1.0, step(50, 1, 1, 1, 0.2)));
  s.camera = orthoFront(32, 20);
  s.sample_distance_mm = 0.5;
  for (const bool shaded : {false, true}) {
    Scene v = s;
    v.objects[0].shaded = shaded;
    Renderer r(v);
    // A sixth of the slices hold 100 (above the step): the image is not blank, and what the
    // extremes contribute stays finite.
    EXPECT_GT(checkImage(r.render()), 0.0) << (shaded ? "shaded" : "unshaded");
  }
}

}  // namespace
