// Measurements of real nodules against the radiologists who outlined them: LIDC-IDRI-0002's
// ground-glass nodule (../shared/data, the readers' outlines in lidc-idri-0002-readers.xml).
// Skipped, with a message, when the data are absent (a user's machine).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "LidcReadings.h"
#include "idv/detection/LungMask.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/detection/NoduleMeasurements.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv::detection {
namespace {

namespace fs = std::filesystem;

struct ReaderMeasure {
  int reader = 0;
  double volume_mm3 = 0.0;
  PlanarAxes axes;
  Vec3 centroid{};
};

/// The outlined nodules (3 mm and more) of every reader: here one nodule, outlined by two.
std::vector<ReaderMeasure> readersOf(const fs::path& xml, const Geometry& g) {
  std::vector<ReaderMeasure> readers;
  for (const test::LidcNodule& n : test::readLidcReadings(xml)) {
    if (!n.outlined()) {
      continue;
    }
    const std::vector<Index3> voxels = test::lidcVoxels(n, g);
    EXPECT_FALSE(voxels.empty()) << n.id;
    ReaderMeasure m;
    m.reader = n.reader;
    m.volume_mm3 = static_cast<double>(voxels.size()) * g.voxelVolumeMm3();
    m.axes = planarAxes(g, voxels);
    for (const Index3& v : voxels) {
      m.centroid = m.centroid + (1.0 / static_cast<double>(voxels.size())) * g.indexToLps(v);
    }
    EXPECT_LE(n.texture, 3) << "reader " << n.reader << " did not rate it ground-glass";
    std::printf(
        "reader %d (%s): long %.1f, short %.1f mm, volume %.0f mm3, centre (%.1f, %.1f, "
        "%.1f)\n",
        m.reader, n.id.c_str(), m.axes.long_axis.length_mm, m.axes.short_axis.length_mm,
        m.volume_mm3, m.centroid[0], m.centroid[1], m.centroid[2]);
    readers.push_back(m);
  }
  return readers;
}

/// Within the readers' range, or within 20% of their mean.
template <typename Get>
bool withinReaders(const std::vector<ReaderMeasure>& readers, double v, Get get) {
  double lo = 1e300;
  double hi = -1e300;
  double mean = 0.0;
  for (const ReaderMeasure& r : readers) {
    lo = std::min(lo, get(r));
    hi = std::max(hi, get(r));
    mean += get(r) / static_cast<double>(readers.size());
  }
  return (v >= lo && v <= hi) || std::abs(v - mean) <= 0.2 * mean;
}

TEST(NoduleMeasurement, GroundGlassNoduleOfLidc0002MeasuresWithinItsReaders) {
  const fs::path data = IDV_SHARED_DATA_DIR;
  if (!fs::exists(data / "lidc-idri-0002-readers.xml")) {
    GTEST_SKIP() << "shared data not found at " << data << "; real-nodule measurement skipped";
  }
  const dicom::LoadedSeries s = dicom::loadPath(data / "lidc-idri-0002");
  const CtVolume& ct = s.int16_phases.front();
  const Geometry& g = ct.geometry();
  const std::vector<ReaderMeasure> readers = readersOf(data / "lidc-idri-0002-readers.xml", g);
  const LungMask lungs = segmentLungs(ct);
  const Vec3 seed = 0.5 * (readers[0].centroid + readers[1].centroid);
  const CandidateFeatures region = segmentNoduleAt(ct, lungs.labels, seed);
  ASSERT_FALSE(region.voxels.empty());
  const NoduleMeasurements ours = measureNodule(ct, lungs.labels, region);
  std::printf(
      "idv: long %.1f, short %.1f mm, volume %.0f mm3, type %s, %s, core %.0f HU in %.0f HU "
      "lung\n",
      ours.axes.long_axis.length_mm, ours.axes.short_axis.length_mm, ours.volume_mm3,
      std::string(toString(region.type)).c_str(), std::string(toString(ours.attachment)).c_str(),
      region.core_hu, region.background_hu);

  EXPECT_TRUE(withinReaders(readers, ours.axes.long_axis.length_mm,
                            [](const ReaderMeasure& r) { return r.axes.long_axis.length_mm; }));
  EXPECT_TRUE(withinReaders(readers, ours.axes.short_axis.length_mm,
                            [](const ReaderMeasure& r) { return r.axes.short_axis.length_mm; }));
  EXPECT_TRUE(
      withinReaders(readers, ours.volume_mm3, [](const ReaderMeasure& r) { return r.volume_mm3; }));
  EXPECT_NE(region.type, FindingType::Solid);
}

// Detection finds it: the ground-glass nodule of LIDC-IDRI-0002 is among the first three
// findings, with its long axis and volume within its readers'. (The model was fitted on phantoms
// only; no real scan trained it.)
/// Detection of LIDC-IDRI-0002 with `o`: its ground-glass nodule among the first three
/// findings, not solid, its long axis and volume within its readers'.
void expectGroundGlassNoduleFound(const DetectionOptions& o) {
  const fs::path data = IDV_SHARED_DATA_DIR;
  const dicom::LoadedSeries s = dicom::loadPath(data / "lidc-idri-0002");
  const CtVolume& ct = s.int16_phases.front();
  const std::vector<ReaderMeasure> readers =
      readersOf(data / "lidc-idri-0002-readers.xml", ct.geometry());
  ASSERT_EQ(readers.size(), 2u);
  const Vec3 centre = 0.5 * (readers[0].centroid + readers[1].centroid);
  const double radius =
      0.25 * (readers[0].axes.long_axis.length_mm + readers[1].axes.long_axis.length_mm);
  const DetectionResult r = detectNodules(ct, o);
  int rank = -1;
  for (std::size_t n = 0; n < r.findings.size(); ++n) {
    const Finding& f = r.findings[n];
    std::printf("%s p=%.3f %s %.1f x %.1f mm %.0f mm3 at (%.1f, %.1f, %.1f), %.1f mm from it\n",
                f.id.c_str(), f.probability, std::string(toString(f.type)).c_str(),
                f.long_axis.length_mm, f.short_axis.length_mm, f.volume_mm3, f.center_lps[0],
                f.center_lps[1], f.center_lps[2], norm(f.center_lps - centre));
    if (rank < 0 && norm(f.center_lps - centre) <= radius) {
      rank = static_cast<int>(n);
    }
  }
  ASSERT_GE(rank, 0) << "the ground-glass nodule is not among the " << r.findings.size()
                     << " findings";
  EXPECT_LT(rank, 3) << "found, but as finding " << rank + 1;
  const Finding& f = r.findings[static_cast<std::size_t>(rank)];
  EXPECT_NE(f.type, FindingType::Solid);
  EXPECT_TRUE(withinReaders(readers, f.long_axis.length_mm, [](const ReaderMeasure& m) {
    return m.axes.long_axis.length_mm;
  })) << f.long_axis.length_mm;
  EXPECT_TRUE(withinReaders(readers, f.volume_mm3, [](const ReaderMeasure& m) {
    return m.volume_mm3;
  })) << f.volume_mm3;
}

DetectionOptions withShippedModel() {
  DetectionOptions o;
  o.model =
      NoduleModel::readFile(std::string(IDV_SOURCE_DIR) + "/resources/detection/nodule-model.json");
  o.probability_volume = false;
  return o;
}

TEST(NoduleMeasurement, GroundGlassNoduleOfLidc0002IsAmongTheFirstThreeFindings) {
  if (!fs::exists(fs::path(IDV_SHARED_DATA_DIR) / "lidc-idri-0002-readers.xml")) {
    GTEST_SKIP() << "shared data not found at " << IDV_SHARED_DATA_DIR
                 << "; real-nodule detection skipped";
  }
  expectGroundGlassNoduleFound(withShippedModel());
}

// The finding's segmentation does not hang on which of its two centres the candidate reported
// or on the lung mask's blocks: under the default mask (2.5 mm blocks) its candidate fits its
// cap and reports its centroid, from which the nodule did not fit (3263 mm^3, 22.3 mm long), so
// the blob's centre is tried (6964 mm^3); under a mask of 1.25 mm blocks the candidate reports
// the blob's centre (6823 mm^3).
TEST(NoduleMeasurement, GroundGlassNoduleOfLidc0002MeasuresAlikeUnderAFinerLungMask) {
  if (!fs::exists(fs::path(IDV_SHARED_DATA_DIR) / "lidc-idri-0002-readers.xml")) {
    GTEST_SKIP() << "shared data not found at " << IDV_SHARED_DATA_DIR
                 << "; real-nodule detection skipped";
  }
  DetectionOptions o = withShippedModel();
  o.lung.working_slice_mm = 1.25;
  expectGroundGlassNoduleFound(o);
}

}  // namespace
}  // namespace idv::detection
