// Findings on thin slices measured as the truth has them: the default thorax phantom of test
// seed 201 on 512 slices of 0.625 mm (0.7 mm pixels, as the slice bench's chest; about 11 s and
// 1.4 GB, hence slow): its isolated solid nodules keep their volume (15%), their type and, the
// spheres, their attachment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "DetectionTestScenes.h"

namespace idv::detection {
namespace {

TEST(ThinSliceMeasurement, IsolatedSolidNodulesMeasureTheirTruth) {
  // The default phantom of test seed 201 on 512 slices of 0.625 mm, 0.7 mm pixels (the slice
  // bench's chest): its 30 mm nodule's blob sat 7 mm off its centre; segmented from there it
  // measured 8476 of 14137 mm^3, typed part-solid.
  const phantoms::ThoraxPhantom p = test::noisyThorax({512, 512, 512}, {0.7, 0.7, 0.625}, 201);
  const DetectionOptions o = test::shippedModelOptions();
  const DetectionResult r = detectNodules(p.hu, o);
  int measured = 0;
  for (const auto& t : p.truth.lesions) {
    if (t.diameter_mm < 6.0 || t.type != FindingType::Solid || t.context != "isolated") {
      continue;
    }
    const auto on = std::find_if(r.findings.begin(), r.findings.end(), [&](const Finding& f) {
      return norm(f.center_lps - t.center_lps) <= 0.5 * t.diameter_mm + 1.0;
    });
    const Finding* f = on == r.findings.end() ? nullptr : &*on;
    std::printf("%s %-9s %4.1f mm: %s %5.1f x %5.1f mm, %7.0f / %7.0f mm3 %s %s\n", t.name.c_str(),
                t.shape.c_str(), t.diameter_mm, f ? f->id.c_str() : "--",
                f ? f->long_axis.length_mm : 0.0, f ? f->short_axis.length_mm : 0.0,
                f ? f->volume_mm3 : 0.0, t.volume_mm3,
                f ? std::string(toString(f->type)).c_str() : "",
                f ? std::string(toString(f->attachment)).c_str() : "");
    if (f == nullptr) {
      continue;
    }
    ++measured;
    EXPECT_NEAR(f->volume_mm3, t.volume_mm3, 0.15 * t.volume_mm3) << t.name;
    EXPECT_EQ(f->type, FindingType::Solid) << t.name;
    if (t.shape == "sphere") {  // a lobulated nodule's lobes may read as vessel stubs
      EXPECT_EQ(f->attachment, Attachment::Isolated) << t.name;
    }
  }
  EXPECT_GE(measured, 4);
}

}  // namespace
}  // namespace idv::detection
