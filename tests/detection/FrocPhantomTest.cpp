// FROC on default noisy thorax phantoms of seeds not used to fit the model (training: 101-106):
// at most 2 false positives per scan, at least 95% of the solid nodules >= 4 mm found
// (juxta-vascular and juxta-pleural included), median diameter error under 1 mm; ground-glass
// reported separately; no candidate outside the lungs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "idv/detection/Froc.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::detection {
namespace {

TEST(DetectionFroc, DefaultNoisyPhantomsOfTestSeeds) {
  DetectionOptions o;
  o.model =
      NoduleModel::readFile(std::string(IDV_SOURCE_DIR) + "/resources/detection/nodule-model.json");
  std::vector<ScanOutcome> scans;
  for (const std::uint64_t seed : {201u, 202u, 203u, 204u}) {
    phantoms::ThoraxSpec spec;
    spec.seed = seed;
    spec.effects = phantoms::EffectSpec::parse("noise,pve");
    const phantoms::ThoraxPhantom ph = phantoms::makeThorax(spec);
    const DetectionResult r = detectNodules(ph.hu, o);
    ScanOutcome s;
    for (const auto& l : ph.truth.lesions) {
      s.truth.push_back({l.name, l.center_lps, l.diameter_mm, l.type, l.context});
    }
    for (const auto& c : r.candidates) {
      s.candidates.push_back({c.center_lps, c.probability, c.diameter_mm});
      Index3 v;
      ASSERT_TRUE(ph.hu.geometry().nearestVoxel(ph.hu.geometry().lpsToIndex(c.blob.center_lps), v));
      EXPECT_NE(r.lungs.labels.voxels().at(v), 0) << "candidate outside the lungs";
    }
    scans.push_back(std::move(s));
  }
  const auto solid = [](const TruthLesion& t) {
    return t.type == FindingType::Solid && t.diameter_mm >= 4.0;
  };
  const auto groundGlass = [](const TruthLesion& t) { return t.type == FindingType::GroundGlass; };
  const auto curve = frocCurve(scans, solid);
  const FrocPoint p = operatingPoint(curve, 2.0);
  std::printf("solid >= 4 mm at <= 2 FP/scan: %d/%d (threshold %.3f, %.2f FP/scan)\n", p.hits,
              p.targets, p.threshold, p.fp_per_scan);
  EXPECT_EQ(p.targets, 44);
  EXPECT_GE(p.sensitivity, 0.95);
  const FrocPoint gg = operatingPoint(frocCurve(scans, groundGlass), 2.0);
  std::printf("ground-glass at <= 2 FP/scan: %d/%d\n", gg.hits, gg.targets);
  auto err = diameterErrors(scans, solid, p.threshold);
  ASSERT_FALSE(err.empty());
  std::sort(err.begin(), err.end());
  const double median = err[err.size() / 2];
  std::printf("median diameter error %.2f mm over %zu nodules\n", median, err.size());
  EXPECT_LT(median, 1.0);
}

}  // namespace
}  // namespace idv::detection
