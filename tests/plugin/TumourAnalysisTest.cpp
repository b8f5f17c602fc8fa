// The DCE panel's curve at the cursor, with numbers: the phantom's tumours keep their kinetic
// types, and no baseline or too few phases give no type (the lesions' own curves and
// measurements are breast/'s, tested in tests/breast).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "idv/core/Errors.h"
#include "idv/phantoms/BreastPhantom.h"
#include "idv/plugin/TumourAnalysis.h"

namespace {

using namespace idv;
using namespace idv::plugin;

Dataset breastDataset(phantoms::BreastPhantom& p) {
  Dataset d;
  d.modality = "MR";
  for (std::size_t t = 0; t < p.dce.phaseCount(); ++t) {
    const MrVolume& mr = p.dce.phase(t).volume;
    auto v = std::make_shared<CtVolume>(mr.geometry());
    std::transform(mr.voxels().begin(), mr.voxels().end(), v->voxels().begin(),
                   [](std::uint16_t x) { return static_cast<std::int16_t>(x); });
    d.phases.push_back(v);
  }
  d.phase_times_s = p.dce.times();
  d.mask = std::make_shared<LabelVolume>(std::move(p.tumours));
  return d;
}

TEST(EnhancementCurves, PhantomTumoursKeepTheirKineticType) {
  phantoms::BreastDceSpec spec;
  spec.size = {128, 128, 32};
  spec.spacing_mm = {2.8, 2.8, 5.0};
  phantoms::BreastPhantom p = phantoms::makeBreastDce(spec);
  const Dataset d = breastDataset(p);
  ASSERT_EQ(p.truth.lesions.size(), 2u);
  for (const auto& lesion : p.truth.lesions) {
    Index3 centre;
    ASSERT_TRUE(d.geometry().nearestVoxel(d.geometry().lpsToIndex(lesion.center_lps), centre));
    const EnhancementCurve c = curveAtVoxel(d, centre, 0);
    EXPECT_EQ(c.type, lesion.kinetics) << lesion.name;
    EXPECT_EQ(c.signal.size(), d.phases.size());
    EXPECT_DOUBLE_EQ(c.relative.front(), 0.0);
    EXPECT_GT(*std::max_element(c.relative.begin(), c.relative.end()), 0.5 * lesion.enhancement);
  }
}

TEST(EnhancementCurves, NoBaselineOrTooFewPhasesGiveNoType) {
  Dataset d;
  d.modality = "MR";
  const Geometry g({4, 4, 4}, {1, 1, 1}, {0, 0, 0});
  auto zero = std::make_shared<CtVolume>(g);
  std::fill(zero->voxels().begin(), zero->voxels().end(), std::int16_t{0});
  auto bright = std::make_shared<CtVolume>(g);
  std::fill(bright->voxels().begin(), bright->voxels().end(), std::int16_t{500});
  d.phases = {zero, bright, bright};
  d.phase_times_s = {0, 60, 120};
  const EnhancementCurve c = curveAtVoxel(d, {1, 1, 1});
  EXPECT_EQ(c.type, "");  // S0 = 0: relative enhancement undefined, reported as 0
  for (const double r : c.relative) {
    EXPECT_EQ(r, 0.0);
  }
  EXPECT_EQ(c.voxels, 27u);
  d.phases = {bright, bright};
  d.phase_times_s = {0, 60};
  EXPECT_EQ(curveAtVoxel(d, {0, 0, 0}).type, "");
  EXPECT_EQ(curveAtVoxel(d, {0, 0, 0}).voxels, 8u);  // clipped at the corner
}

}  // namespace
