// Detection on the real LIDC-IDRI-0001 chest CT in ../shared/data (skipped with a message when
// absent): runs to the end, both lungs segmented with plausible volumes, a plausible number of
// candidates, nothing outside the lungs, finite probabilities.
#include <gtest/gtest.h>

#include <algorithm>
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
  EXPECT_LE(r.candidates.size(), 2 * o.max_candidates);  // each path has its own cap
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

TEST(SharedDataDetection, TenMillimetreAndSingleSliceCutsOfARealChestSayWhatTheyCannotShow) {
  const fs::path dir = fs::path(IDV_SHARED_DATA_DIR) / "lidc-idri-0001";
  if (!fs::exists(dir)) {
    GTEST_SKIP() << "shared data not found at " << dir << "; skipping the thick-slice test";
  }
  // Every fourth 2.5 mm slice: the same chest at 10 mm, as an old or a scout-like series.
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<fs::path> every4;
  for (std::size_t n = 0; n < files.size(); n += 4) {
    every4.push_back(files[n]);
  }
  const dicom::LoadedSeries thick = dicom::loadFiles(every4);
  ASSERT_NEAR(thick.geometry.spacing()[2], 10.0, 1e-6);
  DetectionOptions o;
  o.model =
      NoduleModel::readFile(std::string(IDV_SOURCE_DIR) + "/resources/detection/nodule-model.json");
  const DetectionResult r = detectNodules(thick.int16_phases.front(), o);
  bool warned = false;
  for (const auto& w : r.warnings) {
    warned = warned || w.find("too thick for nodules under 20 mm") != std::string::npos;
  }
  EXPECT_TRUE(warned);
  for (const auto& f : r.findings) {
    EXPECT_GE(f.long_axis.length_mm, 20.0) << f.id;
  }
  const dicom::LoadedSeries one = dicom::loadFiles({files[66]});
  const DetectionResult none = detectNodules(one.int16_phases.front(), o);
  EXPECT_TRUE(none.findings.empty());
  ASSERT_FALSE(none.warnings.empty());
  EXPECT_NE(none.warnings.front().find("1 slice(s)"), std::string::npos) << none.warnings.front();
}

}  // namespace
}  // namespace idv::detection
