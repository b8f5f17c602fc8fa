// Thin slices: a thorax phantom at 1 mm slices is searched on a 2 mm working grid (the grid the
// model was fitted on; the default, 1.25 mm, would leave these slices nearly as they are) and on
// its native slices, its lung mask from blocks of three slices (2.5 mm, the default). The working
// grid is what the detector reports it searched; it finds the nodules the native search finds (at
// most one fewer of those >= 6 mm), measured on the CT's own grid as well; the lung mask, from
// blocks of three slices, still holds every nodule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "DetectionTestScenes.h"
#include "idv/detection/LungMask.h"

namespace idv::detection {
namespace {

/// The finding on a truth lesion (its centre within the lesion's radius), or null.
const Finding* findingOn(const DetectionResult& r, const phantoms::LesionTruth& t) {
  for (const Finding& f : r.findings) {
    if (norm(f.center_lps - t.center_lps) <= 0.5 * t.diameter_mm + 1.0) {
      return &f;
    }
  }
  return nullptr;
}

TEST(DetectionWorkingGrid, ThinSlicesAreSearchedOnTheWorkingGridAndFindWhatTheNativeSearchFinds) {
  const phantoms::ThoraxPhantom p = test::noisyThorax({256, 256, 200}, {1.4, 1.4, 1.0}, 5);

  DetectionOptions o = test::shippedModelOptions();
  o.working_slice_mm = 2.0;
  const DetectionResult working = detectNodules(p.hu, o);
  o.working_slice_mm = 0.0;
  const DetectionResult native = detectNodules(p.hu, o);

  // The plan: 2 mm slices over the lungs' box against the CT's 1 mm.
  EXPECT_DOUBLE_EQ(working.search_grid.spacing()[2], 2.0);
  EXPECT_DOUBLE_EQ(native.search_grid.spacing()[2], 1.0);
  EXPECT_NEAR(static_cast<double>(working.search_grid.size().z),
              0.5 * static_cast<double>(native.search_grid.size().z), 1.0);
  EXPECT_EQ(working.search_grid.size().x, native.search_grid.size().x);
  // Its smallest scale follows the 2 mm slices (half of them); the native one is the nodule
  // size floor (r = 1.5 mm: 1.5 / sqrt 3), above half the 1.4 mm pixels.
  EXPECT_NEAR(working.sigmas_mm.front(), 1.0, 1e-9);
  EXPECT_NEAR(native.sigmas_mm.front(), 1.5 / std::sqrt(3.0), 1e-9);

  // The lung mask (blocks of three 1 mm slices) holds every nodule, juxta-pleural ones too.
  const Geometry& g = p.hu.geometry();
  for (const auto& t : p.truth.lesions) {
    Index3 v;
    ASSERT_TRUE(g.nearestVoxel(g.lpsToIndex(t.center_lps), v));
    EXPECT_NE(working.lungs.labels.voxels().at(v), 0) << t.name << " outside the lung mask";
  }

  int nativeHits = 0;
  int workingHits = 0;
  for (const auto& t : p.truth.lesions) {
    if (t.diameter_mm < 6.0) {
      continue;
    }
    const Finding* n = findingOn(native, t);
    const Finding* w = findingOn(working, t);
    std::printf("%s %-12s %-14s %4.1f mm: native %s %5.1f mm, working %s %5.1f mm\n",
                t.name.c_str(), std::string(toString(t.type)).c_str(), t.context.c_str(),
                t.diameter_mm, n ? n->id.c_str() : "--", n ? n->long_axis.length_mm : 0.0,
                w ? w->id.c_str() : "--", w ? w->long_axis.length_mm : 0.0);
    nativeHits += n ? 1 : 0;
    workingHits += w ? 1 : 0;
    if (n && w && std::abs(n->long_axis.length_mm - t.diameter_mm) <= 0.25 * t.diameter_mm) {
      // Both measured on the CT's 1 mm grid, grown from the candidates' centres: where the
      // native search's finding measures right, so does the working grid's.
      EXPECT_NEAR(w->long_axis.length_mm, t.diameter_mm, 0.25 * t.diameter_mm + 1.0) << t.name;
    }
  }
  std::printf("nodules >= 6 mm found: native %d, working grid %d\n", nativeHits, workingHits);
  EXPECT_GE(nativeHits, 8);
  EXPECT_GE(workingHits, nativeHits - 1);
}

}  // namespace
}  // namespace idv::detection
