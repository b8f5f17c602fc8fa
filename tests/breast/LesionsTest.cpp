// Lesions of a tumour mask and their measurements on layouts whose answers are known: one label
// holding two tumours, stray voxels, 26-connectivity, touching labels, and a prone breast whose
// skin, chest wall and nipple distances follow from its geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "ProneBreast.h"
#include "idv/breast/BreastAnatomy.h"
#include "idv/breast/DceAnalysis.h"
#include "idv/breast/LesionMeasures.h"
#include "idv/breast/Lesions.h"
#include "idv/core/Errors.h"

namespace idv::breast {
namespace {

void paintSphere(LabelVolume& m, const Vec3& c, double r, std::uint16_t label) {
  const Geometry& g = m.geometry();
  for (std::int64_t k = 0; k < g.size().z; ++k) {
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        if (norm(g.indexToLps(Index3{i, j, k}) - c) <= r) {
          m.voxels().at(i, j, k) = label;
        }
      }
    }
  }
}

TEST(Lesions, OneLabelHoldingTwoTumoursIsTwoLesionsLargestFirst) {
  LabelVolume mask(Geometry({80, 60, 40}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}));
  mask.setLabel({1, "tumour", {255, 0, 0}});
  paintSphere(mask, {20, 30, 20}, 4.0, 1);
  paintSphere(mask, {60, 30, 20}, 8.0, 1);
  const LesionSet s = splitLesions(mask);
  ASSERT_EQ(s.lesions.size(), 2U);
  EXPECT_EQ(s.lesions[0].name, "tumour part 1");
  EXPECT_EQ(s.lesions[1].name, "tumour part 2");
  EXPECT_GT(s.lesions[0].voxels.size(), 7 * s.lesions[1].voxels.size());  // (8/4)^3 = 8
  EXPECT_EQ(s.lesions[0].mask_label, 1);
  EXPECT_EQ(s.labels.voxels().at(60, 30, 20), 1);
  EXPECT_EQ(s.labels.voxels().at(20, 30, 20), 2);
  EXPECT_EQ(static_cast<std::size_t>(s.labels.countVoxels(2)), s.lesions[1].voxels.size());
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Lesions, StrayVoxelsAreDroppedWithAWarningAndDiagonalsConnect) {
  LabelVolume mask(Geometry({30, 30, 30}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}));
  paintSphere(mask, {10, 10, 10}, 4.0, 3);
  mask.voxels().at(25, 25, 25) = 3;  // 1 mm^3: not a lesion
  // A diagonal chain of 30 voxels (only corners touch): one lesion under 26-connectivity.
  LabelVolume chain(Geometry({40, 40, 40}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}));
  for (int n = 0; n < 30; ++n) {
    chain.voxels().at(5 + n, 5 + n, 5 + n) = 1;
  }
  const LesionSet s = splitLesions(mask);
  ASSERT_EQ(s.lesions.size(), 1U);
  EXPECT_EQ(s.lesions[0].name, "label 3");
  ASSERT_EQ(s.warnings.size(), 1U);
  EXPECT_NE(s.warnings[0].find("mask label 3"), std::string::npos) << s.warnings[0];
  const LesionSet c = splitLesions(chain);
  ASSERT_EQ(c.lesions.size(), 1U);
  EXPECT_EQ(c.lesions[0].voxels.size(), 30U);
}

TEST(Lesions, TouchingLabelsStayTwoLesionsAndAnEmptyMaskHasNone) {
  LabelVolume mask(Geometry({30, 30, 30}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}));
  for (std::int64_t k = 10; k < 20; ++k) {
    for (std::int64_t j = 10; j < 20; ++j) {
      for (std::int64_t i = 5; i < 25; ++i) {
        mask.voxels().at(i, j, k) = i < 15 ? 1 : 2;
      }
    }
  }
  const LesionSet s = splitLesions(mask);
  ASSERT_EQ(s.lesions.size(), 2U);
  EXPECT_NE(s.lesions[0].mask_label, s.lesions[1].mask_label);
  EXPECT_EQ(s.lesions[0].voxels.size(), 1000U);
  EXPECT_TRUE(splitLesions(LabelVolume(mask.geometry())).lesions.empty());
}

// The prone breast layout (ProneBreast.h): nipple, skin and chest wall at known distances.
TEST(LesionMeasures, ProneBreastNippleSkinAndChestWall) {
  const test::ProneBreast l = test::proneBreast();
  const CtVolume& image = *l.image;
  std::vector<std::int64_t> tumour;
  for (std::size_t v = 0; v < l.mask->voxels().voxelCount(); ++v) {
    if (l.mask->voxels().data()[v] != 0) {
      tumour.push_back(static_cast<std::int64_t>(v));
    }
  }
  const BreastAnatomy a = findBreastAnatomy(image);
  ASSERT_TRUE(a.nipple_left.has_value());
  ASSERT_TRUE(a.nipple_right.has_value());
  // The apex voxel's anterior face.
  EXPECT_NEAR(norm(*a.nipple_left - Vec3{30.0, -15.5, 0.0}), 0.0, 1e-9);
  EXPECT_NEAR(norm(*a.nipple_right - Vec3{-30.0, -15.5, 0.0}), 0.0, 1e-9);
  EXPECT_NEAR(a.midline_x, 0.0, 0.6);
  const LesionMeasures m = measureLesion(a, tumour);
  EXPECT_EQ(m.side, BodySide::Left);
  // Nipple and skin both 5 mm from the tumour along -y (surface to surface, within a voxel).
  ASSERT_TRUE(m.distance_to_nipple_mm.has_value());
  EXPECT_NEAR(*m.distance_to_nipple_mm, 5.0, 1.0);
  ASSERT_TRUE(m.distance_to_skin_mm.has_value());
  EXPECT_NEAR(*m.distance_to_skin_mm, 5.0, 1.0);
  ASSERT_TRUE(m.distance_to_chest_wall_mm.has_value());
  EXPECT_NEAR(*m.distance_to_chest_wall_mm, 15.5, 1.0);
  // Extents: 10 mm plus up to a voxel along each axis (centres inside the sphere).
  EXPECT_NEAR(m.extent_mm[0], 11.0, 1.0);
  EXPECT_NEAR(m.extent_mm[1], 11.0, 1.0);
  EXPECT_NEAR(m.extent_mm[2], 11.0, 1.1);
  EXPECT_NEAR(m.largest_diameter_mm, 11.0, 1.0);
  EXPECT_NEAR(norm(m.diameter_to_lps - m.diameter_from_lps) + 1.0, m.largest_diameter_mm, 1.0);
  const double sphere = 4.0 / 3.0 * std::numbers::pi * 125.0;
  EXPECT_NEAR(m.volume_mm3, sphere, 0.12 * sphere);
  EXPECT_THROW((void)measureLesion(a, {}), InputError);
}

TEST(LesionMeasures, ObliqueGridLeavesTheChestWallOutWithANote) {
  const double c = std::cos(0.6);
  const double s = std::sin(0.6);
  const Geometry g({40, 40, 10}, {1, 1, 1}, {0, 0, 0}, {c, -s, 0, s, c, 0, 0, 0, 1});
  CtVolume img(g, 200);
  const BreastAnatomy a = findBreastAnatomy(img);
  EXPECT_NE(a.chest_wall_note.find("not along"), std::string::npos) << a.chest_wall_note;
  const LesionMeasures m = measureLesion(a, {static_cast<std::int64_t>(img.offset(20, 20, 5))});
  EXPECT_FALSE(m.distance_to_chest_wall_mm.has_value());
  ASSERT_FALSE(m.notes.empty());
  EXPECT_NE(
      std::find_if(m.notes.begin(), m.notes.end(),
                   [](const std::string& n) { return n.find("not along") != std::string::npos; }),
      m.notes.end());
  EXPECT_NEAR(m.volume_mm3, 1.0, 1e-9);
}

TEST(LesionMeasures, AFieldOfViewWithoutAirOrBreastsLeavesDistancesOutWithNotes) {
  // Tissue everywhere: no air around the body, no nipple, no chest wall.
  const Geometry g({20, 20, 10}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0});
  CtVolume image(g, 200);
  const BreastAnatomy a = findBreastAnatomy(image);
  const LesionMeasures m = measureLesion(a, {static_cast<std::int64_t>(image.offset(10, 10, 5))});
  EXPECT_FALSE(m.distance_to_skin_mm.has_value());
  EXPECT_FALSE(m.distance_to_chest_wall_mm.has_value());
  EXPECT_EQ(m.voxels, 1U);
  EXPECT_NEAR(m.largest_diameter_mm, 1.0, 1e-9);  // one voxel: its own width
  EXPECT_GE(m.notes.size(), 2U);
}

// A reader's nipple mark: the skin point nearest the click becomes that breast's nipple, the
// distances follow it, the other breast keeps its own, and a click off the skin is refused.
TEST(LesionMeasures, AMarkedNippleReplacesTheSkinTipAndTheDistancesFollowIt) {
  const test::ProneBreast l = test::proneBreast();
  DceSeries dce;
  dce.phases = {l.image, l.image, l.image};
  dce.times_s = {0.0, 90.0, 300.0};
  DceOptions o;
  o.motion_correction = false;
  DceAnalysis a = analyseDce(dce, l.mask.get(), o);
  ASSERT_EQ(a.lesions.size(), 1U);
  ASSERT_TRUE(a.lesions[0].measures.distance_to_nipple_mm.has_value());
  EXPECT_NEAR(*a.lesions[0].measures.distance_to_nipple_mm, 5.0, 1.0);
  const Vec3 right = *a.anatomy.nipple_right;

  // 40 degrees lateral on the left breast's skin (radius 25 mm about (30, 10, 0)), clicked 2 mm
  // inside it: the tumour (radius 5 mm about (30, -5, 0)) lies |(16.07, -4.15)| - 5 = 11.6 mm
  // from that skin point.
  const double t = 40.0 * std::numbers::pi / 180.0;
  const Vec3 skin{30.0 + 25.0 * std::sin(t), 10.0 - 25.0 * std::cos(t), 0.0};
  const Vec3 click = skin + (2.0 / 25.0) * (Vec3{30.0, 10.0, 0.0} - skin);
  EXPECT_EQ(markNipple(a, click), BodySide::Left);
  EXPECT_TRUE(a.anatomy.nipple_left_marked);
  EXPECT_FALSE(a.anatomy.nipple_right_marked);
  EXPECT_LT(norm(*a.anatomy.nipple_left - skin), 1.5);
  EXPECT_EQ(norm(*a.anatomy.nipple_right - right), 0.0);
  ASSERT_TRUE(a.lesions[0].measures.distance_to_nipple_mm.has_value());
  EXPECT_NEAR(*a.lesions[0].measures.distance_to_nipple_mm, 11.6, 1.0);
  EXPECT_NEAR(*a.lesions[0].measures.distance_to_skin_mm, 5.0, 1.0);  // the skin did not move
  const nlohmann::json j = lesionsJson(a);
  EXPECT_EQ(j.at("nipples_source").at("left"), "marked by the reader");
  EXPECT_EQ(j.at("nipples_source").at("right"), "most anterior skin point");
  EXPECT_NEAR(j.at("lesions")[0].at("distance_to_nipple_mm").get<double>(), 11.6, 1.0);

  // 30 mm deep in the torso: not on the skin; the analysis is left as it was.
  const Vec3 before = *a.anatomy.nipple_left;
  try {
    (void)markNipple(a, Vec3{30.0, 45.0, 0.0});
    ADD_FAILURE() << "a click off the skin was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mm from the skin of the left breast"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(norm(*a.anatomy.nipple_left - before), 0.0);
  EXPECT_NEAR(*a.lesions[0].measures.distance_to_nipple_mm, 11.6, 1.0);
}

}  // namespace
}  // namespace idv::breast
