// Scans that are no chest CT for nodule detection: no lungs (a water phantom, a head), one
// slice or a scout, slices 10 mm apart. Each gives a clear warning and an empty (or limited),
// valid report, never a crash.
#include <gtest/gtest.h>

#include "idv/core/FindingsJson.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/detection/ScanSuitability.h"

#include <nlohmann/json.hpp>

namespace idv::detection {
namespace {

std::string joined(const std::vector<std::string>& w) {
  std::string s;
  for (const auto& x : w) {
    s += x + " | ";
  }
  return s;
}

/// A water cylinder (0 HU, radius 80 mm) in air: a body without lungs.
CtVolume waterPhantom(Size3 size, Vec3 spacing) {
  CtVolume ct(Geometry::axialCentered(size, spacing, -100.0), -1000);
  const Geometry& g = ct.geometry();
  for (std::int64_t k = 0; k < size.z; ++k) {
    for (std::int64_t j = 0; j < size.y; ++j) {
      for (std::int64_t i = 0; i < size.x; ++i) {
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        if (p[0] * p[0] + p[1] * p[1] <= 80.0 * 80.0) {
          ct.at(i, j, k) = 0;
        }
      }
    }
  }
  return ct;
}

TEST(ScanSuitability, AWaterPhantomHasNoLungsAndGivesAnEmptyValidReport) {
  const CtVolume ct = waterPhantom({128, 128, 24}, {1.5, 1.5, 2.5});
  const DetectionResult r = detectNodules(ct);
  EXPECT_TRUE(r.findings.empty());
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_NE(joined(r.warnings).find("no lungs found"), std::string::npos) << joined(r.warnings);
  const nlohmann::json j = findingsToJson("1.2.3", r.findings, r.warnings);
  EXPECT_TRUE(j["findings"].empty());
  EXPECT_TRUE(findingsFromJson(j, "report").empty());  // valid: it reads back
  EXPECT_NE(j["warnings"].dump().find("no lungs found"), std::string::npos);
}

TEST(ScanSuitability, OneSliceOrAScoutIsTooFewSlicesAndNotSearched) {
  for (const Size3 size : {Size3{256, 256, 1}, Size3{256, 256, 4}}) {
    const CtVolume ct = waterPhantom(size, {1.0, 1.0, 5.0});
    const DetectionResult r = detectNodules(ct);
    EXPECT_TRUE(r.findings.empty());
    ASSERT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
    EXPECT_NE(r.warnings[0].find(std::to_string(size.z) + " slice(s)"), std::string::npos)
        << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("too few for nodule detection"), std::string::npos);
    EXPECT_TRUE(r.regions.geometry().sameGrid(ct.geometry()));  // outputs on the CT's grid
  }
}

TEST(ScanSuitability, ThickSlicesNameTheSmallestNoduleTheyCanShow) {
  const ScanSuitability thin = assessScan(Geometry({512, 512, 261}, {0.68, 0.68, 1.25}, {}));
  EXPECT_TRUE(thin.usable);
  EXPECT_EQ(thin.smallest_nodule_mm, 0.0);
  EXPECT_TRUE(thin.warnings.empty());
  const ScanSuitability thick = assessScan(Geometry({512, 512, 34}, {0.7, 0.7, 10.0}, {}));
  EXPECT_TRUE(thick.usable);
  EXPECT_DOUBLE_EQ(thick.smallest_nodule_mm, 20.0);
  ASSERT_EQ(thick.warnings.size(), 1u);
  EXPECT_NE(thick.warnings[0].find("slices of 10 mm are too thick for nodules under 20 mm"),
            std::string::npos)
      << thick.warnings[0];
  // 5 mm is still a (thick) diagnostic CT: no limit.
  EXPECT_EQ(assessScan(Geometry({512, 512, 60}, {0.7, 0.7, 5.0}, {})).smallest_nodule_mm, 0.0);
  EXPECT_FALSE(assessScan(Geometry({512, 512, 5}, {0.7, 0.7, 5.0}, {})).usable);  // 25 mm
}

}  // namespace
}  // namespace idv::detection
