// Breast DCE analysis with numbers: enhancement curves and their types on the breast phantom,
// and the surgical measurements on a prone-breast layout whose distances are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ProneBreast.h"
#include "idv/core/Errors.h"
#include "idv/phantoms/BreastPhantom.h"
#include "idv/plugin/TumourAnalysis.h"

namespace {

using namespace idv;
using namespace idv::plugin;

using test::proneBreast;

TEST(TumourMeasures, ProneBreastDistancesVolumeAndDiameter) {
  const test::ProneBreast l = proneBreast();
  const TumourMeasures m = measureTumour(*l.image, *l.mask);
  const double sphere = 4.0 / 3.0 * std::numbers::pi * 125.0;
  EXPECT_NEAR(m.volume_mm3, sphere, 0.12 * sphere);
  // Within the largest spacing (2 mm along z): the mask holds every voxel whose centre lies
  // inside the sphere, so its extent exceeds 10 mm by up to one voxel.
  EXPECT_NEAR(m.largest_diameter_mm, 10.0, 2.0);
  EXPECT_GE(m.largest_diameter_mm, 10.0);
  EXPECT_NEAR(m.centroid_lps[0], 30.0, 0.1);
  EXPECT_NEAR(m.centroid_lps[1], -5.0, 0.1);
  // Skin: 25 - 15 - 5 = 5 mm along -y.
  ASSERT_TRUE(m.skin_distance_mm.has_value());
  EXPECT_NEAR(*m.skin_distance_mm, 5.0, 1.0);
  // Chest wall: the muscle starts at y = 15.5 mm, the tumour ends at y = 0: 15.5 mm.
  ASSERT_TRUE(m.chest_wall_distance_mm.has_value()) << m.chest_wall_note;
  EXPECT_NEAR(*m.chest_wall_distance_mm, 15.5, 1.0);
}

TEST(TumourMeasures, EmptyMaskAndWrongGridAreErrors) {
  const test::ProneBreast l = proneBreast();
  EXPECT_THROW((void)measureTumour(*l.image, *l.mask, 7), InputError);
  const LabelVolume other(Geometry({10, 10, 10}, {1, 1, 1}, {0, 0, 0}));
  EXPECT_THROW((void)measureTumour(*l.image, other), InputError);
}

TEST(TumourMeasures, ObliqueGridLeavesTheChestWallOutWithANote) {
  const double c = std::cos(0.6);
  const double s = std::sin(0.6);
  const Geometry g({40, 40, 10}, {1, 1, 1}, {0, 0, 0}, {c, -s, 0, s, c, 0, 0, 0, 1});
  CtVolume img(g);
  std::fill(img.voxels().begin(), img.voxels().end(), std::int16_t{200});
  LabelVolume mask(g);
  mask.voxels().at(20, 20, 5) = 1;
  const TumourMeasures m = measureTumour(img, mask);
  EXPECT_FALSE(m.chest_wall_distance_mm.has_value());
  EXPECT_NE(m.chest_wall_note.find("not along"), std::string::npos);
  EXPECT_EQ(m.voxels, 1u);
  EXPECT_NEAR(m.volume_mm3, 1.0, 1e-9);
  EXPECT_NEAR(m.largest_diameter_mm, 1.0, 0.5);  // one voxel: its own width
}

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
    const EnhancementCurve c = curveOverMask(d, *d.mask, lesion.label);
    EXPECT_EQ(c.type, lesion.kinetics) << lesion.name;
    EXPECT_EQ(c.signal.size(), d.phases.size());
    EXPECT_DOUBLE_EQ(c.relative.front(), 0.0);
    EXPECT_GT(*std::max_element(c.relative.begin(), c.relative.end()), 0.5 * lesion.enhancement);
    Index3 centre;
    ASSERT_TRUE(d.geometry().nearestVoxel(d.geometry().lpsToIndex(lesion.center_lps), centre));
    EXPECT_EQ(curveAtVoxel(d, centre, 0).type, lesion.kinetics) << lesion.name;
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
