// Measurements of real nodules against the radiologists who outlined them: LIDC-IDRI-0002's
// ground-glass nodule (../shared/data, the readers' outlines in lidc-idri-0002-readers.xml).
// Skipped, with a message, when the data are absent (a user's machine).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "LidcReadings.h"
#include "idv/detection/LungMask.h"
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

TEST(NoduleMeasurement, GroundGlassNoduleOfLidc0002MeasuresWithinItsReaders) {
  const fs::path data = IDV_SHARED_DATA_DIR;
  if (!fs::exists(data / "lidc-idri-0002-readers.xml")) {
    GTEST_SKIP() << "shared data not found at " << data << "; real-nodule measurement skipped";
  }
  const dicom::LoadedSeries s = dicom::loadPath(data / "lidc-idri-0002");
  const CtVolume& ct = s.int16_phases.front();
  const Geometry& g = ct.geometry();
  // The outlined nodules (3 mm and more) of every reader: here one nodule, outlined by two.
  std::vector<ReaderMeasure> readers;
  for (const test::LidcNodule& n : test::readLidcReadings(data / "lidc-idri-0002-readers.xml")) {
    if (!n.outlined()) {
      continue;
    }
    const std::vector<Index3> voxels = test::lidcVoxels(n, g);
    ASSERT_FALSE(voxels.empty()) << n.id;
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
  ASSERT_EQ(readers.size(), 2u);
  ASSERT_LT(norm(readers[0].centroid - readers[1].centroid), 10.0) << "not the same nodule";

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

  auto withinReaders = [&](double v, auto get) {
    double lo = 1e300;
    double hi = -1e300;
    double mean = 0.0;
    for (const ReaderMeasure& r : readers) {
      lo = std::min(lo, get(r));
      hi = std::max(hi, get(r));
      mean += get(r) / static_cast<double>(readers.size());
    }
    return (v >= lo && v <= hi) || std::abs(v - mean) <= 0.2 * mean;
  };
  EXPECT_TRUE(withinReaders(ours.axes.long_axis.length_mm,
                            [](const ReaderMeasure& r) { return r.axes.long_axis.length_mm; }));
  EXPECT_TRUE(withinReaders(ours.axes.short_axis.length_mm,
                            [](const ReaderMeasure& r) { return r.axes.short_axis.length_mm; }));
  EXPECT_TRUE(withinReaders(ours.volume_mm3, [](const ReaderMeasure& r) { return r.volume_mm3; }));
  EXPECT_NE(region.type, FindingType::Solid);
}

}  // namespace
}  // namespace idv::detection
