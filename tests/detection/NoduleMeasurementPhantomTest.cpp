// Measurements of the thorax phantom's nodules, grown from their true centres, against their
// truth: nominal diameter, volume, solid core and context (isolated, juxta-vascular,
// juxta-pleural), with noise and partial-volume blur as a scan has them.
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/detection/LungMask.h"
#include "idv/detection/NoduleMeasurements.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::detection {
namespace {

// One noisy phantom (1 x 1 x 2.5 mm) and its lung mask for every test of the suite.
class NoduleMeasurementPhantom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    phantoms::ThoraxSpec spec;
    spec.size = {360, 360, 128};
    spec.spacing_mm = {1.0, 1.0, 2.5};
    spec.seed = 7;
    spec.effects = phantoms::EffectSpec::parse("noise,pve");
    phantom_ = std::make_unique<phantoms::ThoraxPhantom>(phantoms::makeThorax(spec));
    lungs_ = std::make_unique<LungMask>(segmentLungs(phantom_->hu));
  }
  static void TearDownTestSuite() {
    phantom_.reset();
    lungs_.reset();
  }
  static std::unique_ptr<phantoms::ThoraxPhantom> phantom_;
  static std::unique_ptr<LungMask> lungs_;
};
std::unique_ptr<phantoms::ThoraxPhantom> NoduleMeasurementPhantom::phantom_;
std::unique_ptr<LungMask> NoduleMeasurementPhantom::lungs_;

// One test, so one process builds the phantom and its lung mask (ctest runs a process per test).
TEST_F(NoduleMeasurementPhantom, AxesVolumeAttachmentAndAReadersClickFollowTheTruth) {
  const phantoms::ThoraxPhantom& p = *phantom_;
  const LungMask& lungs = *lungs_;
  int measured = 0;
  for (const auto& t : p.truth.lesions) {
    if (t.diameter_mm < 6.0) {
      continue;  // under 3 voxels across at this spacing
    }
    const CandidateFeatures region = segmentNoduleAt(p.hu, lungs.labels, t.center_lps);
    const NoduleMeasurements m = measureNodule(p.hu, lungs.labels, region);
    std::printf(
        "%s %-12s %-9s %-14s d %5.1f  long %5.1f short %5.1f  vol %7.0f / %7.0f (in lung %7.0f)"
        "  %-14s solid long %4.1f (core %4.1f)\n",
        t.name.c_str(), std::string(toString(t.type)).c_str(), t.shape.c_str(), t.context.c_str(),
        t.diameter_mm, m.axes.long_axis.length_mm, m.axes.short_axis.length_mm, m.volume_mm3,
        t.volume_mm3, t.lung_volume_mm3, std::string(toString(m.attachment)).c_str(),
        m.solid_axes.long_axis.length_mm, t.core_diameter_mm);
    ++measured;
    const double longMm = m.axes.long_axis.length_mm;
    EXPECT_LE(m.axes.short_axis.length_mm, longMm + 1e-9) << t.name;
    EXPECT_NEAR(norm(m.axes.long_axis.to_lps - m.axes.long_axis.from_lps), longMm, 1e-9);
    if (t.type == FindingType::PartSolid) {
      // Measured whole (ground-glass rim included), its solid core apart.
      EXPECT_EQ(m.type, FindingType::PartSolid) << t.name;
      EXPECT_NEAR(longMm, t.diameter_mm, 0.2 * t.diameter_mm) << t.name;
      EXPECT_NEAR(m.solid_axes.long_axis.length_mm, t.core_diameter_mm, 0.2 * t.core_diameter_mm)
          << t.name;
    } else if (t.context == "isolated") {
      EXPECT_NEAR(longMm, t.diameter_mm, 0.15 * t.diameter_mm) << t.name;
      EXPECT_NEAR(m.volume_mm3, t.volume_mm3, 0.10 * t.volume_mm3) << t.name;
      EXPECT_NE(m.attachment, Attachment::JuxtaPleural) << t.name;
      if (t.shape == "sphere") {
        EXPECT_EQ(m.attachment, Attachment::Isolated) << t.name;
        EXPECT_NEAR(m.axes.short_axis.length_mm, longMm, 0.1 * longMm) << t.name;
      }
    } else if (t.context == "juxta-vascular") {
      // The vessel's stub thicker than the opening stays in the volume, not in the long axis.
      EXPECT_NEAR(longMm, t.diameter_mm, 0.2 * t.diameter_mm) << t.name;
      EXPECT_EQ(m.attachment, Attachment::JuxtaVascular) << t.name;
    } else if (t.context == "juxta-pleural") {
      // The lung mask's border cuts off what lies against the wall: of the part inside the
      // lungs (what a reader outlines) 71% and 83% here (N13 120 of 170, N14 760 of 915 mm^3);
      // and nothing of the chest wall is grown into.
      EXPECT_NEAR(longMm, t.diameter_mm, 0.25 * t.diameter_mm) << t.name;
      EXPECT_EQ(m.attachment, Attachment::JuxtaPleural) << t.name;
      EXPECT_LE(m.volume_mm3, 1.1 * t.lung_volume_mm3) << t.name;
      EXPECT_GE(m.volume_mm3, 0.6 * t.lung_volume_mm3) << t.name;
    }
  }
  EXPECT_EQ(measured, 11);

  // A reader's click: on a nodule it gives the nodule measured as detection measures it, the
  // click as centre and no probability; off a nodule (chest wall, plain lung) a clear refusal.
  int marked = 0;
  for (const auto& t : p.truth.lesions) {
    if (t.diameter_mm < 6.0 || t.context != "isolated" || t.type == FindingType::PartSolid) {
      continue;
    }
    const MarkedNodule m = measureMarkedNodule(p.hu, lungs.labels, t.center_lps);
    EXPECT_EQ(m.finding.center_lps, t.center_lps) << t.name;
    EXPECT_EQ(m.finding.probability, 0.0) << t.name;
    EXPECT_EQ(m.finding.side, sideOf(t.center_lps)) << t.name;
    EXPECT_NEAR(m.finding.long_axis.length_mm, t.diameter_mm, 0.15 * t.diameter_mm) << t.name;
    EXPECT_NEAR(m.finding.volume_mm3, t.volume_mm3, 0.15 * t.volume_mm3) << t.name;
    EXPECT_EQ(m.finding.type, t.type) << t.name;
    EXPECT_FALSE(m.voxels.empty());
    // The same region as a segmentation from the same point (what the report's SEG holds).
    const CandidateFeatures again = segmentNoduleAt(p.hu, lungs.labels, t.center_lps);
    EXPECT_EQ(again.voxels.size(), m.voxels.size()) << t.name;
    ++marked;
  }
  EXPECT_GE(marked, 3);
  // The body's centre (mediastinum) is outside the lungs; a point of plain lung far from every
  // nodule has no contrast to its surroundings (its region, grown in noise, reached 31 mm).
  const Geometry& g = p.hu.geometry();
  const Vec3 centre = g.indexToLps(Vec3{179.5, 179.5, 63.5});
  EXPECT_THROW(measureMarkedNodule(p.hu, lungs.labels, centre), InputError);
  Vec3 plainLung{};
  bool found = false;
  for (int i = 40; i < 180 && !found; i += 4) {
    const Vec3 q = g.indexToLps(Vec3{static_cast<double>(i), 180.0, 64.0});
    Index3 v;
    if (!g.nearestVoxel(g.lpsToIndex(q), v) || lungs.labels.voxels().at(v) == 0) {
      continue;
    }
    bool farFromAll = true;
    for (const auto& t : p.truth.lesions) {
      farFromAll = farFromAll && norm(q - t.center_lps) > t.diameter_mm + 15.0;
    }
    if (farFromAll && p.hu.at(v) < -700) {
      plainLung = q;
      found = true;
    }
  }
  ASSERT_TRUE(found);
  try {
    const MarkedNodule m = measureMarkedNodule(p.hu, lungs.labels, plainLung);
    ADD_FAILURE() << "plain lung measured as a " << m.finding.long_axis.length_mm << " mm nodule";
  } catch (const InputError& e) {
    // Noise grown wide is refused by its contrast, not measured.
    EXPECT_NE(std::string(e.what()).find("no nodule here"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace idv::detection
