// Labels of the focus objects (LabelLayout.h, LabelDrawing.h): over an orbit of new views every
// label whose object is in the picture is placed, outside the volume's projection where there is
// room, inside the image, no two boxes overlapping and no two leaders crossing; objects behind
// the eye are left out; the renderer's labels pass draws them on full-size frames only and
// only when the scene asks for it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "idv/importance/LabelDrawing.h"
#include "idv/importance/LabelLayout.h"
#include "idv/importance/Renderer.h"

namespace idv::importance {
namespace {

const Geometry kGrid({100, 100, 60}, {1.0, 1.0, 2.0}, {-50.0, -50.0, -60.0});

std::array<double, 2> fixedSize(const std::string& text) {
  return {7.0 * static_cast<double>(text.size()) + 6.0, 20.0};
}

bool overlap(const PlacedLabel& a, const PlacedLabel& b) {
  return a.box_x < b.box_x + b.box_w && b.box_x < a.box_x + a.box_w &&
         a.box_y < b.box_y + b.box_h && b.box_y < a.box_y + a.box_h;
}

TEST(LabelLayout, SegmentsCrossOnlyThroughEachOther) {
  EXPECT_TRUE(segmentsCross({0, 0}, {10, 10}, {0, 10}, {10, 0}));
  EXPECT_FALSE(segmentsCross({0, 0}, {10, 0}, {0, 1}, {10, 1}));     // parallel
  EXPECT_FALSE(segmentsCross({0, 0}, {10, 10}, {10, 10}, {20, 0}));  // sharing an end
  EXPECT_FALSE(segmentsCross({0, 0}, {4, 4}, {6, 6}, {10, 0}));
}

TEST(LabelLayout, AnOrbitOfViewsNeverOverlapsOrCrosses) {
  // Eight findings spread through the chest-sized box, several at nearly the same height.
  const std::vector<LabelRequest> requests = {
      {"F01  12.4 mm  p 0.97", {30, 10, -20}}, {"F02  6.1 mm  p 0.81", {-25, -20, -30}},
      {"F03  8.0 mm  p 0.66", {28, -15, -22}}, {"F04  21.7 mm  p 0.52", {-5, 35, 10}},
      {"F05  5.2 mm  p 0.47", {10, 5, -21}},   {"F06  9.9 mm  p 0.33", {-40, 0, 20}},
      {"F07  4.8 mm  p 0.30", {0, -40, -50}},  {"F08  7.5 mm  p 0.26", {35, 30, 40}}};
  int views = 0;
  for (int a = 0; a < 12; ++a) {
    for (const double elevation : {0.0, 35.0}) {
      const double t = a * 30.0 * std::numbers::pi / 180.0;
      const double e = elevation * std::numbers::pi / 180.0;
      const Vec3 from{std::sin(t) * std::cos(e), -std::cos(t) * std::cos(e), std::sin(e)};
      const Camera c = Camera::framing(kGrid, from, {0, 0, 1}, 640, 400);
      const std::vector<PlacedLabel> placed =
          layoutLabels(requests, c, projectedBox(c, kGrid), fixedSize);
      ASSERT_EQ(placed.size(), requests.size()) << "view " << a;
      for (std::size_t i = 0; i < placed.size(); ++i) {
        const PlacedLabel& p = placed[i];
        EXPECT_GE(p.box_x, 0.0);
        EXPECT_GE(p.box_y, 0.0);
        EXPECT_LE(p.box_x + p.box_w, c.width);
        EXPECT_LE(p.box_y + p.box_h, c.height);
        // The leader ends on the box's inner edge, and the box's side is its object's.
        EXPECT_DOUBLE_EQ(p.leader_x, p.left ? p.box_x + p.box_w : p.box_x);
        EXPECT_GE(p.leader_y, p.box_y);
        EXPECT_LE(p.leader_y, p.box_y + p.box_h);
        EXPECT_EQ(p.left, p.box_x + p.box_w <= p.anchor_x);
        for (std::size_t j = i + 1; j < placed.size(); ++j) {
          const PlacedLabel& q = placed[j];
          EXPECT_FALSE(overlap(p, q)) << p.text << " / " << q.text << ", view " << a;
          EXPECT_FALSE(segmentsCross({p.anchor_x, p.anchor_y}, {p.leader_x, p.leader_y},
                                     {q.anchor_x, q.anchor_y}, {q.leader_x, q.leader_y}))
              << p.text << " / " << q.text << ", view " << a;
        }
      }
      ++views;
    }
  }
  EXPECT_EQ(views, 24);
}

TEST(LabelLayout, BoxesStayOutsideTheVolumesProjectionWhereThereIsRoom) {
  const Camera c = Camera::framing(kGrid, {0, -1, 0}, {0, 0, 1}, 800, 400);
  // The grid's projection: x within [l, r] (corners at voxel faces).
  double l = 1e9;
  double r = -1e9;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p =
        kGrid.indexToLps(Vec3{(k & 1) ? 99.5 : -0.5, (k & 2) ? 99.5 : -0.5, (k & 4) ? 59.5 : -0.5});
    const auto q = c.project(p);
    ASSERT_TRUE(q.has_value());
    l = std::min(l, (*q)[0]);
    r = std::max(r, (*q)[0]);
  }
  ASSERT_GT(l, 160.0) << "the test needs room beside the volume";
  const std::vector<PlacedLabel> placed = layoutLabels(
      {{"left one", {-30, 0, 0}}, {"right one", {30, 0, 0}}}, c, projectedBox(c, kGrid), fixedSize);
  ASSERT_EQ(placed.size(), 2U);
  for (const PlacedLabel& p : placed) {
    EXPECT_TRUE(p.box_x + p.box_w <= l - 11.9 || p.box_x >= r + 11.9) << p.text;
  }
  EXPECT_TRUE(placed[0].left);
  EXPECT_FALSE(placed[1].left);
}

TEST(LabelLayout, ContentBoxIsWhereThePictureIsOpaque) {
  RgbaImage img(40, 30);
  EXPECT_FALSE(contentBox(img).has_value());
  img.at(5, 7) = {0.5F, 0.5F, 0.5F, 0.5F};
  img.at(20, 12) = {0.0F, 0.0F, 0.0F, 0.02F};  // below min_alpha
  img.at(31, 25) = {1.0F, 1.0F, 1.0F, 1.0F};
  const auto b = contentBox(img);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(*b, (PixelBox{5, 7, 32, 26}));
}

TEST(LabelLayout, ObjectsBehindTheEyeOrOutsideThePictureAreLeftOut) {
  Camera c = Camera::framing(kGrid, {0, -1, 0}, {0, 0, 1}, 400, 400);
  const Vec3 behind = c.position + 50.0 * (c.position - c.focal_point);
  const std::vector<PlacedLabel> placed =
      layoutLabels({{"behind", behind}, {"far out", {0, 0, 5000}}, {"in", {0, 0, 0}}}, c,
                   projectedBox(c, kGrid), fixedSize);
  ASSERT_EQ(placed.size(), 1U);
  EXPECT_EQ(placed[0].text, "in");
  EXPECT_TRUE(layoutLabels({}, c, projectedBox(c, kGrid), fixedSize).empty());
}

Scene sphereScene(bool labels) {
  Scene s;
  auto v = std::make_shared<Volume<std::int16_t>>(kGrid);
  const Geometry& g = v->geometry();
  for (std::int64_t k = 0; k < g.size().z; ++k) {
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        v->at(i, j, k) = norm(p - Vec3{15, 0, -20}) < 8.0 ? 1000 : norm(p) < 45.0 ? 200 : 0;
      }
    }
  }
  s.volumes.emplace_back(v);
  SceneObject context;
  context.name = "context";
  context.importance = 0.2;
  context.tf = TransferFunction({{0, 1, 1, 1, 0}, {200, 0.8, 0.8, 0.8, 0.02}}, 1.0);
  SceneObject focus;
  focus.name = "nodule";
  focus.annotation = "F01  16.0 mm  p 0.90";
  focus.source.kind = ObjectSource::Kind::Sphere;
  focus.source.a = {15, 0, -20};
  focus.source.radius_mm = 9.0;
  focus.importance = 1.0;
  focus.focus = true;
  focus.tf = TransferFunction({{500, 1, 0.2, 0.1, 0.0}, {1000, 1, 0.2, 0.1, 0.8}}, 1.0);
  s.objects = {context, focus};
  s.compositing = Compositing::MImPConical;
  s.effects.labels = labels;
  s.camera = Camera::framing(kGrid, {0, -1, 0}, {0, 0, 1}, 480, 320);
  s.sample_distance_mm = 1.0;
  return s;
}

TEST(LabelLayout, TheLabelsPassDrawsTheFocusLabelOnFullFramesOnly) {
  const std::vector<LabelRequest> requests = focusLabels(sphereScene(true));
  ASSERT_EQ(requests.size(), 1U);
  EXPECT_EQ(requests[0].text, "F01  16.0 mm  p 0.90");
  EXPECT_EQ(norm(requests[0].anchor_lps - Vec3{15, 0, -20}), 0.0);

  Renderer plain(sphereScene(false));
  Renderer labelled(sphereScene(true));
  EXPECT_FALSE(plain.plan().has(Pass::Labels));
  ASSERT_TRUE(labelled.plan().has(Pass::Labels));
  RenderStats a;
  RenderStats b;
  const RgbaImage without = plain.render(nullptr, &a);
  const RgbaImage with = labelled.render(nullptr, &b);
  EXPECT_EQ(a.labels, 0);
  EXPECT_EQ(b.labels, 1);
  // The label lies right of the volume (the sphere is right of centre): its box is dark with a
  // bright edge and white text where the plain image is black background.
  const std::vector<PlacedLabel> placed =
      layoutLabels(requests, labelled.scene().camera, *contentBox(without), labelTextSize());
  ASSERT_EQ(placed.size(), 1U);
  const PlacedLabel& l = placed[0];
  EXPECT_FALSE(l.left);
  EXPECT_GE(l.box_x, (*contentBox(without))[2]);  // right of what the picture shows
  int white = 0;
  int changed = 0;
  for (int y = static_cast<int>(l.box_y); y < static_cast<int>(l.box_y + l.box_h); ++y) {
    for (int x = static_cast<int>(l.box_x); x < static_cast<int>(l.box_x + l.box_w); ++x) {
      const Rgba& p = with.at(x, y);
      white += p.r > 0.9F && p.g > 0.9F && p.b > 0.9F ? 1 : 0;
      changed += std::abs(p.r - without.at(x, y).r) > 0.05F ? 1 : 0;
    }
  }
  EXPECT_GT(white, 40);  // the glyphs of 20 characters
  EXPECT_GT(changed, 80);
  // Outside the box and leader the two images are the same.
  EXPECT_EQ(with.at(2, 2).r, without.at(2, 2).r);
  // A preview (downsampled frame) has no labels.
  RenderOptions preview;
  preview.downsample = 2;
  RenderStats c;
  (void)labelled.render(nullptr, &c, preview);
  EXPECT_EQ(c.labels, 0);
}

}  // namespace
}  // namespace idv::importance
