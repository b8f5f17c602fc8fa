// Findings on thin slices measured as the truth has them: the default thorax phantom of test
// seed 201 on 512 slices of 0.625 mm (0.7 mm pixels, as the slice bench's chest; about 11 s and
// 1.4 GB, hence slow): every nodule found has its truth's attachment; the isolated solid ones
// keep their volume (15%) and type.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "DetectionTestScenes.h"

namespace idv::detection {
namespace {

TEST(ThinSliceMeasurement, FindingsKeepTheirAttachmentAndIsolatedSolidOnesTheirVolume) {
  // The default phantom of test seed 201 on 512 slices of 0.625 mm, 0.7 mm pixels (the slice
  // bench's chest): its 30 mm nodule's blob sat 7 mm off its centre; segmented from there it
  // measured 8476 of 14137 mm^3, typed part-solid; lobes that reached a fitting segmentation's
  // cap made isolated nodules juxta-vascular.
  const phantoms::ThoraxPhantom p = test::noisyThorax({512, 512, 512}, {0.7, 0.7, 0.625}, 201);
  const DetectionOptions o = test::shippedModelOptions();
  const DetectionResult r = detectNodules(p.hu, o);
  // Every nodule found: its attachment as the truth's context. Isolated solid nodules of 6 mm
  // and up: their volume within 15% and their type.
  int found = 0;
  int measured = 0;
  for (const auto& t : p.truth.lesions) {
    const auto on = std::find_if(r.findings.begin(), r.findings.end(), [&](const Finding& f) {
      return norm(f.center_lps - t.center_lps) <= 0.5 * t.diameter_mm + 1.0;
    });
    if (on == r.findings.end()) {
      std::printf("%s %-12s %4.1f mm: not found\n", t.name.c_str(), t.context.c_str(),
                  t.diameter_mm);
      continue;
    }
    const Finding& f = *on;
    std::printf("%s %-12s %-9s %-14s %4.1f mm: %s %5.1f x %5.1f mm, %7.0f / %7.0f mm3 %s %s\n",
                t.name.c_str(), std::string(toString(t.type)).c_str(), t.shape.c_str(),
                t.context.c_str(), t.diameter_mm, f.id.c_str(), f.long_axis.length_mm,
                f.short_axis.length_mm, f.volume_mm3, t.volume_mm3,
                std::string(toString(f.type)).c_str(), std::string(toString(f.attachment)).c_str());
    ++found;
    EXPECT_EQ(std::string(toString(f.attachment)), t.context) << t.name;
    if (t.diameter_mm >= 6.0 && t.type == FindingType::Solid && t.context == "isolated") {
      ++measured;
      EXPECT_NEAR(f.volume_mm3, t.volume_mm3, 0.15 * t.volume_mm3) << t.name;
      EXPECT_EQ(f.type, FindingType::Solid) << t.name;
    }
  }
  EXPECT_GE(found, 12);
  EXPECT_GE(measured, 4);
}

}  // namespace
}  // namespace idv::detection
