// Detection on the real LIDC-IDRI-0001 chest CT in ../shared/data (skipped with a message when
// absent): runs to the end, both lungs segmented with plausible volumes, a plausible number of
// candidates, nothing outside the lungs, finite probabilities.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "idv/detection/NoduleDetector.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv::detection {
namespace {

namespace fs = std::filesystem;

TEST(SharedDataDetection, LidcChestCt) {
  const fs::path dir = fs::path(IDV_SHARED_DATA_DIR) / "lidc-idri-0001";
  if (!fs::exists(dir)) {
    GTEST_SKIP() << "shared data not found at " << dir << "; skipping the real-CT detection test";
  }
  dicom::LoadedSeries s = dicom::loadPath(dir);
  ASSERT_EQ(s.modality, "CT");
  DetectionOptions o;
  o.model =
      NoduleModel::readFile(std::string(IDV_SOURCE_DIR) + "/resources/detection/nodule-model.json");
  const CtVolume& ct = s.int16_phases.front();
  const DetectionResult r = detectNodules(ct, o);
  std::printf("LIDC-IDRI-0001: lungs %.0f + %.0f mL, %zu candidates, %zu findings\n",
              r.lungs.right_ml, r.lungs.left_ml, r.candidates.size(), r.findings.size());
  EXPECT_GT(r.lungs.right_ml, 800.0);
  EXPECT_GT(r.lungs.left_ml, 800.0);
  EXPECT_LT(r.lungs.right_ml + r.lungs.left_ml, 9000.0);
  EXPECT_GT(r.candidates.size(), 0u);
  EXPECT_LE(r.candidates.size(), o.max_candidates);
  EXPECT_LE(r.findings.size(), 50u);
  const Geometry& g = ct.geometry();
  for (const auto& c : r.candidates) {
    EXPECT_TRUE(std::isfinite(c.probability));
    Index3 v;
    ASSERT_TRUE(g.nearestVoxel(g.lpsToIndex(c.blob.center_lps), v));
    EXPECT_NE(r.lungs.labels.voxels().at(v), 0) << "candidate outside the lungs";
  }
  for (const auto& f : r.findings) {
    EXPECT_NE(f.side, BodySide::Unknown);
  }
}

}  // namespace
}  // namespace idv::detection
