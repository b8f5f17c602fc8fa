// The lung mask on a thorax phantom (same field of view, 1.4 x 1.4 x 4 mm so it runs quickly
// under the sanitizers): both lungs found on the right sides, Dice against the phantom's own
// lungs, the trachea left out, every nodule (juxta-pleural ones too) inside.
#include <gtest/gtest.h>

#include "idv/detection/LungMask.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::detection {
namespace {

const phantoms::ThoraxPhantom& phantom() {
  static const phantoms::ThoraxPhantom p = [] {
    phantoms::ThoraxSpec spec;
    spec.size = {256, 256, 80};
    spec.spacing_mm = {1.4, 1.4, 4.0};
    spec.seed = 5;
    spec.effects = phantoms::EffectSpec::parse("noise,pve");
    return phantoms::makeThorax(spec);
  }();
  return p;
}

const LungMask& mask() {
  static const LungMask m = segmentLungs(phantom().hu);
  return m;
}

double dice(const LabelVolume& a, const LabelVolume& b, std::uint16_t label) {
  std::int64_t both = 0;
  std::int64_t na = 0;
  std::int64_t nb = 0;
  for (std::size_t v = 0; v < a.voxels().voxelCount(); ++v) {
    const bool x = a.voxels().data()[v] == label;
    const bool y = b.voxels().data()[v] == label;
    both += x && y ? 1 : 0;
    na += x ? 1 : 0;
    nb += y ? 1 : 0;
  }
  return na + nb > 0 ? 2.0 * static_cast<double>(both) / static_cast<double>(na + nb) : 0.0;
}

TEST(LungMask, BothLungsOnTheirSidesWithHighDice) {
  const LungMask& m = mask();
  EXPECT_TRUE(m.trachea_removed);
  EXPECT_GT(m.right_ml, 1000.0);
  EXPECT_GT(m.left_ml, 1000.0);
  // The phantom's lungs hold parenchyma, vessels and nodules: what the mask should cover.
  const double dr = dice(m.labels, phantom().lungs, 1);
  const double dl = dice(m.labels, phantom().lungs, 2);
  EXPECT_GT(dr, 0.93) << "right lung Dice";
  EXPECT_GT(dl, 0.93) << "left lung Dice";
  // Label 1 is the patient's right: LPS x < 0.
  const auto c = m.labels.centroidLps(1);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT((*c)[0], 0.0);
}

TEST(LungMask, EveryNoduleIsInsideIncludingJuxtaPleuralOnes) {
  const LungMask& m = mask();
  const Geometry& g = m.labels.geometry();
  for (const auto& l : phantom().truth.lesions) {
    Index3 v;
    ASSERT_TRUE(g.nearestVoxel(g.lpsToIndex(l.center_lps), v));
    EXPECT_NE(m.labels.voxels().at(v), 0)
        << l.name << " (" << l.context << ") outside the lung mask";
    EXPECT_TRUE(m.bbox.contains(v));
  }
}

TEST(LungMask, TheTracheaIsNotLung) {
  const LungMask& m = mask();
  const auto& hu = phantom().hu;
  const Geometry& g = hu.geometry();
  // Air inside the body near the midline at the top of the scan: the trachea.
  std::int64_t tracheaVoxels = 0;
  std::int64_t inMask = 0;
  const std::int64_t k = g.size().z - 2;
  for (std::int64_t j = 0; j < g.size().y; ++j) {
    for (std::int64_t i = 0; i < g.size().x; ++i) {
      const Vec3 p = g.indexToLps(Index3{i, j, k});
      if (std::abs(p[0]) < 15.0 && std::abs(p[1]) < 60.0 && hu.at(i, j, k) < -950 &&
          phantom().lungs.voxels().at(i, j, k) == 0) {
        ++tracheaVoxels;
        inMask += m.labels.voxels().at(i, j, k) != 0 ? 1 : 0;
      }
    }
  }
  ASSERT_GT(tracheaVoxels, 20);
  EXPECT_EQ(inMask, 0);
}

TEST(LungMask, AnEmptyScanGivesAnEmptyMaskWithAWarning) {
  const CtVolume air(Geometry({32, 32, 8}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}), -1000);
  const LungMask m = segmentLungs(air);
  EXPECT_TRUE(m.bbox.empty());
  EXPECT_EQ(m.right_ml + m.left_ml, 0.0);
  ASSERT_FALSE(m.warnings.empty());
}

}  // namespace
}  // namespace idv::detection
