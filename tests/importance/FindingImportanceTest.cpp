// Importance from findings: importance rises with probability, context bands by distance to
// the nearest finding, findings below the threshold dropped, inconsistent parameters refused.
#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/importance/FindingImportance.h"
#include "idv/importance/SceneJson.h"

namespace idv::importance {
namespace {

Finding finding(const char* id, Vec3 c, double d, double p) {
  Finding f;
  f.id = id;
  f.center_lps = c;
  f.diameter_mm = d;
  f.probability = p;
  return f;
}

TEST(FindingImportance, ProbabilityToImportanceAndBandsByDistance) {
  const Geometry g({80, 40, 20}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0});
  FindingImportanceParams p;  // bands 10, 30 mm; importances 0.5, 0.25, 0.1; focus 1..4
  const std::vector<Finding> f = {finding("A", {10, 20, 10}, 6.0, 0.5),
                                  finding("B", {60, 20, 10}, 8.0, 1.0),
                                  finding("C", {40, 5, 5}, 4.0, 0.1)};
  const FindingObjects o = importanceFromFindings(f, g, p);
  ASSERT_EQ(o.used.size(), 2u);  // C is below min_probability 0.25
  EXPECT_EQ(o.used[0].id, "B");  // most probable first
  ASSERT_EQ(o.objects.size(), 2u + 3u);
  EXPECT_DOUBLE_EQ(o.objects[0].importance, 4.0);
  EXPECT_NEAR(o.objects[1].importance, 1.0 + 3.0 * (0.5 - 0.25) / 0.75, 1e-12);
  EXPECT_TRUE(o.objects[0].focus);
  EXPECT_FALSE(o.objects[2].focus);
  EXPECT_GT(o.objects[2].importance, o.objects[3].importance);
  EXPECT_GT(o.objects[3].importance, o.objects[4].importance);
  EXPECT_EQ(o.objects[4].source.kind, ObjectSource::Kind::Everything);
  const auto& l = o.labels->voxels();
  EXPECT_EQ(l.at(60, 20, 10), 1);                         // B's centre
  EXPECT_EQ(l.at(10, 20, 10), 2);                         // A's centre
  EXPECT_EQ(l.at(60 + 4 + 5, 20, 10), kBandLabel0);       // 5 mm from B's surface
  EXPECT_EQ(l.at(60 - 4 - 15, 20, 10), kBandLabel0 + 1);  // 15 mm from B's surface
  EXPECT_EQ(l.at(40, 5, 5), kBandLabel0 + 1);             // C is not a finding: 20+ mm context
  // Every voxel is either a finding, a band, or unlabelled (the far context).
  for (const auto v : l.voxels()) {
    EXPECT_TRUE(v <= 2 || v == kBandLabel0 || v == kBandLabel0 + 1);
  }
}

TEST(FindingImportance, NoFindingsLeaveOnlyContextAndBadParamsAreRefused) {
  const Geometry g({8, 8, 8}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0});
  const FindingObjects o = importanceFromFindings({}, g, {});
  ASSERT_EQ(o.objects.size(), 3u);
  for (const auto v : o.labels->voxels().voxels()) {
    ASSERT_EQ(v, 0);
  }
  FindingImportanceParams bad;
  bad.band_importance = {0.5};
  EXPECT_THROW(importanceFromFindings({}, g, bad), InputError);
  bad = {};
  bad.band_mm = {30.0, 10.0};
  EXPECT_THROW(importanceFromFindings({}, g, bad), InputError);
  bad = {};
  bad.focus_max = 0.5;  // below focus_min
  EXPECT_THROW(importanceFromFindings({}, g, bad), InputError);
  // A probability exactly at the threshold maps to focus_min; below it to 0.
  FindingImportanceParams q;
  EXPECT_DOUBLE_EQ(findingImportance(0.25, q), 1.0);
  EXPECT_DOUBLE_EQ(findingImportance(0.2499, q), 0.0);
  EXPECT_DOUBLE_EQ(findingImportance(std::nan(""), q), 0.0);
}

TEST(FindingImportance, SceneJsonFindingsBlock) {
  const std::string text = R"({"volumes": [{"phantom": "thorax"}],
    "findings": {"detect": true, "focus_importance": [2, 5], "min_probability": 0.4,
                 "context_bands_mm": [15], "context_importance": [0.3, 0.05]},
    "compositing": "mimp-conical"})";
  const SceneFile f = parseScene(text, "scene.json", IDV_SOURCE_DIR "/resources");
  EXPECT_TRUE(f.findings.value("detect", false));
  EXPECT_DOUBLE_EQ(f.finding_params.focus_min, 2.0);
  EXPECT_DOUBLE_EQ(f.finding_params.focus_max, 5.0);
  ASSERT_EQ(f.finding_params.band_mm.size(), 1u);
  EXPECT_THROW(parseScene(R"({"volumes": [{"phantom": "thorax"}], "findings": {"detect": true,
    "context_importance": [0.3]}})",
                          "s.json", IDV_SOURCE_DIR "/resources"),
               InputError);
  EXPECT_THROW(parseScene(R"({"volumes": [{"phantom": "thorax"}], "findings": {}})", "s.json",
                          IDV_SOURCE_DIR "/resources"),
               InputError);
}

}  // namespace
}  // namespace idv::importance
