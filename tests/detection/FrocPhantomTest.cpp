// FROC on noisy thorax phantoms of seeds not used to fit the model (training: 101-106 and their
// sub-solid sets 1101-1106): the default phantoms of seeds 201-204 and the sub-solid phantoms of
// seeds 1201-1204 (ThoraxSpec::subsolidNodules: ground-glass 6-30 mm, part-solid 8-25 mm), one
// operating point per FP rate over all eight scans and the sensitivity per class. Asserted at
// <= 2 FP/scan at the levels measured since a whole part-solid nodule's candidate replaces its
// solid core's (CandidateOverlap.h): solid >= 4 mm 42/44, part-solid 21/24, ground-glass 32/36
// (the targets of #16 are 0.95 / 0.85 / 0.85), median diameter error under 1 mm, and no
// candidate outside the lungs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "idv/detection/Froc.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::detection {
namespace {

TEST(DetectionFroc, NoisyPhantomsOfTestSeedsPerClass) {
  DetectionOptions o;
  o.model =
      NoduleModel::readFile(std::string(IDV_SOURCE_DIR) + "/resources/detection/nodule-model.json");
  o.probability_volume = false;
  std::vector<ScanOutcome> scans;
  for (const std::uint64_t seed : {201u, 202u, 203u, 204u}) {
    for (const bool subsolid : {false, true}) {
      phantoms::ThoraxSpec spec;
      spec.seed = subsolid ? seed + 1000 : seed;
      spec.effects = phantoms::EffectSpec::parse("noise,pve");
      if (subsolid) {
        spec.nodules = phantoms::ThoraxSpec::subsolidNodules();
      }
      const phantoms::ThoraxPhantom ph = phantoms::makeThorax(spec);
      const DetectionResult r = detectNodules(ph.hu, o);
      ScanOutcome s;
      for (const auto& l : ph.truth.lesions) {
        s.truth.push_back({l.name, l.center_lps, l.diameter_mm, l.type, l.context});
      }
      for (const auto& c : r.candidates) {
        s.candidates.push_back({c.center_lps, c.probability, c.diameter_mm});
        Index3 v;
        ASSERT_TRUE(
            ph.hu.geometry().nearestVoxel(ph.hu.geometry().lpsToIndex(c.blob.center_lps), v));
        EXPECT_NE(r.lungs.labels.voxels().at(v), 0) << "candidate outside the lungs";
      }
      scans.push_back(std::move(s));
    }
  }
  const auto solid = [](const TruthLesion& t) {
    return t.type == FindingType::Solid && t.diameter_mm >= 4.0;
  };
  const auto partSolid = [](const TruthLesion& t) { return t.type == FindingType::PartSolid; };
  const auto groundGlass = [](const TruthLesion& t) { return t.type == FindingType::GroundGlass; };
  std::printf("class          1 FP/scan      2 FP/scan      4 FP/scan\n");
  FrocPoint at2[3];
  int n = 0;
  for (const auto& [name, target] : {std::pair<const char*, LesionFilter>{"solid>=4mm", solid},
                                     {"part-solid", partSolid},
                                     {"ground-glass", groundGlass}}) {
    const auto curve = frocCurve(scans, target);
    std::printf("%-13s", name);
    for (const double fp : {1.0, 2.0, 4.0}) {
      const FrocPoint p = operatingPoint(curve, fp);
      std::printf("  %.3f (%2d/%2d)", p.sensitivity, p.hits, p.targets);
    }
    std::printf("\n");
    at2[n++] = operatingPoint(curve, 2.0);
  }
  EXPECT_EQ(at2[0].targets, 44);
  EXPECT_EQ(at2[1].targets, 24);
  EXPECT_EQ(at2[2].targets, 36);
  EXPECT_GE(at2[0].hits, 42);
  EXPECT_GE(at2[1].hits, 21);
  EXPECT_GE(at2[2].hits, 33);
  auto err = diameterErrors(scans, solid, at2[0].threshold);
  ASSERT_FALSE(err.empty());
  std::sort(err.begin(), err.end());
  const double median = err[err.size() / 2];
  std::printf("median diameter error %.2f mm over %zu solid nodules\n", median, err.size());
  EXPECT_LT(median, 1.0);
}

}  // namespace
}  // namespace idv::detection
