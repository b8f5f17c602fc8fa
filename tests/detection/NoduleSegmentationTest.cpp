// Segmenting a nodule from a point inside it (segmentNoduleAt) on thin slices: the smallest
// growth caps of a large nodule have their background shell inside the nodule, so their
// half-contrast threshold says nothing about it. Such caps are passed over: a 20 mm solid nodule
// on 0.7 x 0.7 x 0.625 mm voxels grew one voxel (its centre a few HU above the rest), and one
// with a calcified centre grew the calcification alone. A point of plain lung gives no region
// and a reader's click there is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "SyntheticLung.h"
#include "idv/core/Errors.h"
#include "idv/detection/NoduleMeasurements.h"

namespace idv::detection {
namespace {

const Vec3 kSpacing{0.7, 0.7, 0.625};
const Size3 kSize{64, 64, 64};

struct Ball : test::SyntheticLung {
  std::int64_t voxels = 0;  ///< of the nodule, as voxelised
};

/// -850 HU lung everywhere (one lung label) and a +40 HU nodule of diameter `diameter_mm`
/// (0: none) whose centre, out to `core_mm` in diameter, is `core_hu`.
Ball makeNodule(double diameter_mm, double core_mm = 0.0, std::int16_t core_hu = 40) {
  Ball b{test::syntheticLung(kSize, kSpacing, {31.0, 31.0, 31.0})};
  const Geometry& g = b.ct.geometry();
  for (std::int64_t k = 0; k < kSize.z; ++k) {
    for (std::int64_t j = 0; j < kSize.y; ++j) {
      for (std::int64_t i = 0; i < kSize.x; ++i) {
        const double d = norm(g.indexToLps(Index3{i, j, k}) - b.centre);
        if (d <= 0.5 * diameter_mm) {
          b.ct.at(i, j, k) = d <= 0.5 * core_mm ? core_hu : std::int16_t{40};
          ++b.voxels;
        }
      }
    }
  }
  return b;
}

void expectWhole(const Ball& b, double diameter_mm) {
  const CandidateFeatures region = segmentNoduleAt(b.ct, b.lungs, b.centre);
  EXPECT_EQ(static_cast<std::int64_t>(region.voxels.size()), b.voxels);
  const double truth = std::numbers::pi / 6.0 * diameter_mm * diameter_mm * diameter_mm;
  EXPECT_NEAR(region.volume_mm3, truth, 0.05 * truth);
  EXPECT_LE(region.background_hu, -800.0);  // the shell that set the threshold is lung
  const NoduleMeasurements m = measureNodule(b.ct, b.lungs, region);
  EXPECT_NEAR(m.axes.long_axis.length_mm, diameter_mm, 1.0);
  EXPECT_NEAR(m.axes.short_axis.length_mm, diameter_mm, 1.0);
}

TEST(NoduleSegmentation, ALargeSolidNoduleOnThinSlicesIsSegmentedWhole) {
  // Its centre voxel 1 HU above the rest: a cap inside it thresholds at the nodule's own +40.
  expectWhole(makeNodule(20.0, 0.1, 41), 20.0);
  // A calcified centre (4 mm, +300 HU): a cap inside thresholds between it and the nodule.
  expectWhole(makeNodule(20.0, 4.0, 300), 20.0);
  // A small nodule's first cap already holds it.
  expectWhole(makeNodule(5.0), 5.0);
}

TEST(NoduleSegmentation, PlainLungGivesNoRegionAndAClickThereIsRefused) {
  const Ball b = makeNodule(0.0);
  EXPECT_TRUE(segmentNoduleAt(b.ct, b.lungs, b.centre).voxels.empty());
  try {
    (void)measureMarkedNodule(b.ct, b.lungs, b.centre);
    FAIL() << "a click on plain lung was measured";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no nodule here"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace idv::detection
