// Measurements of the thorax phantom's nodules, grown from their true centres, against their
// truth: nominal diameter, volume, solid core and context (isolated, juxta-vascular,
// juxta-pleural), with noise and partial-volume blur as a scan has them.
#include <cstdio>

#include <gtest/gtest.h>

#include "idv/detection/LungMask.h"
#include "idv/detection/NoduleMeasurements.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::detection {
namespace {

TEST(NoduleMeasurementPhantom, AxesVolumeAndAttachmentFollowTheTruth) {
  phantoms::ThoraxSpec spec;
  spec.size = {360, 360, 128};
  spec.spacing_mm = {1.0, 1.0, 2.5};
  spec.seed = 7;
  spec.effects = phantoms::EffectSpec::parse("noise,pve");
  const phantoms::ThoraxPhantom p = phantoms::makeThorax(spec);
  const LungMask lungs = segmentLungs(p.hu);
  int measured = 0;
  for (const auto& t : p.truth.lesions) {
    if (t.diameter_mm < 6.0) {
      continue;  // under 3 voxels across at this spacing
    }
    const CandidateFeatures region = segmentNoduleAt(p.hu, lungs.labels, t.center_lps);
    const NoduleMeasurements m = measureNodule(p.hu, lungs.labels, region);
    std::printf(
        "%s %-12s %-9s %-14s d %5.1f  long %5.1f short %5.1f  vol %7.0f / %7.0f  %-14s"
        " solid long %4.1f (core %4.1f)\n",
        t.name.c_str(), std::string(toString(t.type)).c_str(), t.shape.c_str(), t.context.c_str(),
        t.diameter_mm, m.axes.long_axis.length_mm, m.axes.short_axis.length_mm, m.volume_mm3,
        t.volume_mm3, std::string(toString(m.attachment)).c_str(), m.solid_axes.long_axis.length_mm,
        t.core_diameter_mm);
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
      // The lung mask's border cuts off what lies against the wall.
      EXPECT_NEAR(longMm, t.diameter_mm, 0.25 * t.diameter_mm) << t.name;
      EXPECT_EQ(m.attachment, Attachment::JuxtaPleural) << t.name;
    }
  }
  EXPECT_EQ(measured, 11);
}

}  // namespace
}  // namespace idv::detection
