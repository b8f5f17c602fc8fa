#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "idv/breast/Kinetics.h"

#include "idv/core/Errors.h"
#include "idv/phantoms/BreastPhantom.h"

namespace idv::phantoms {
namespace {

BreastDceSpec smallSpec() {
  BreastDceSpec s;
  s.size = {128, 128, 32};
  s.spacing_mm = {2.8, 2.8, 5.0};
  return s;
}

const BreastPhantom& cleanPhantom() {
  static const BreastPhantom p = makeBreastDce(smallSpec());
  return p;
}

std::vector<double> meanCurve(const BreastPhantom& p, std::uint16_t label) {
  std::vector<double> curve;
  const auto mask = p.tumours.voxels().voxels();
  for (const auto& phase : p.dce.phases()) {
    double sum = 0.0;
    std::int64_t n = 0;
    const auto v = phase.volume.voxels();
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (mask[i] == label) {
        sum += v[i];
        ++n;
      }
    }
    curve.push_back(sum / static_cast<double>(n));
  }
  return curve;
}

TEST(BreastPhantom, PhasesHaveTheirTimesAndOneGrid) {
  const BreastPhantom& p = cleanPhantom();
  ASSERT_EQ(p.dce.phaseCount(), 6u);
  EXPECT_EQ(p.dce.times(), (std::vector<double>{0, 75, 150, 225, 300, 375}));
  EXPECT_EQ(p.truth.phase_times_s, p.dce.times());
  for (const auto& ph : p.dce.phases()) {
    EXPECT_TRUE(ph.volume.geometry().sameGrid(p.tumours.geometry()));
  }
}

TEST(BreastPhantom, TumourSignalFollowsItsKineticCurveExactlyWithoutEffects) {
  const BreastPhantom& p = cleanPhantom();
  ASSERT_EQ(p.truth.lesions.size(), 2u);
  const auto times = p.dce.times();
  for (const LesionTruth& l : p.truth.lesions) {
    ASSERT_GT(l.volume_mm3, 0.0);
    const auto curve = meanCurve(p, l.label);
    KineticCurve k;
    k.enhancement = l.enhancement;
    k.uptake_tau_s = l.uptake_tau_s;
    k.late_slope = l.wash_slope;
    for (std::size_t n = 0; n < times.size(); ++n) {
      EXPECT_NEAR(curve[n], std::round(l.value * (1.0 + k.relative(times[n]))), 1e-9) << l.name;
    }
    const auto kinetics = breast::assessKinetics(times, curve);
    ASSERT_TRUE(kinetics.has_value()) << l.name;
    EXPECT_EQ(std::string(breast::toString(kinetics->type)), l.kinetics) << l.name;
  }
}

TEST(BreastPhantom, PreContrastPhaseIsPiecewiseConstant) {
  const BreastPhantom& p = cleanPhantom();
  const auto v = p.dce.phase(0).volume.voxels();
  const std::set<std::uint16_t> values(v.begin(), v.end());
  EXPECT_EQ(values, (std::set<std::uint16_t>{0, 30, 160, 260, 300, 330, 350}));
}

TEST(BreastPhantom, MotionShiftsLaterPhasesAndKeepsTheFirst) {
  BreastDceSpec spec = smallSpec();
  spec.effects = EffectSpec::parse("motion");
  spec.effects.motion_mm = 4.0;
  const BreastPhantom moved = makeBreastDce(spec);
  spec.effects.motion_mm = 0.0;  // the same sampling, no movement
  const BreastPhantom still = makeBreastDce(spec);
  const auto& a = still.dce;
  EXPECT_TRUE(std::equal(a.phase(0).volume.voxels().begin(), a.phase(0).volume.voxels().end(),
                         moved.dce.phase(0).volume.voxels().begin()));
  EXPECT_FALSE(std::equal(a.phase(3).volume.voxels().begin(), a.phase(3).volume.voxels().end(),
                          moved.dce.phase(3).volume.voxels().begin()));
  // The truth records each phase's shift: none for phase 0, about 4 mm RMS for the others.
  ASSERT_EQ(moved.truth.phase_shifts_mm.size(), static_cast<std::size_t>(spec.phases));
  EXPECT_EQ(norm(moved.truth.phase_shifts_mm[0]), 0.0);
  double sum2 = 0.0;
  for (std::size_t p = 1; p < moved.truth.phase_shifts_mm.size(); ++p) {
    sum2 += dot(moved.truth.phase_shifts_mm[p], moved.truth.phase_shifts_mm[p]);
    EXPECT_EQ(norm(still.truth.phase_shifts_mm[p]), 0.0);
  }
  EXPECT_GT(std::sqrt(sum2 / static_cast<double>(spec.phases - 1)), 1.0);
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(spec.phases - 1)), 10.0);
}

// The anatomy a surgeon measures against: a nipple at each breast's apex (most anterior body
// point, as the truth records it) and the breasts' base on the pectoral muscle.
TEST(BreastPhantom, NipplesAndChestWallAreWhereTheTruthSaysAndDistancesArePositive) {
  const BreastPhantom& p = cleanPhantom();
  ASSERT_EQ(p.truth.nipples_lps.size(), 2U);
  const Geometry& g = p.dce.geometry();
  const auto& pre = p.dce.phase(0).volume;
  for (const Vec3& tip : p.truth.nipples_lps) {
    Index3 v;
    ASSERT_TRUE(g.nearestVoxel(g.lpsToIndex(tip + Vec3{0.0, 2.0, 0.0}), v));
    EXPECT_GT(pre.at(v.i, v.j, v.k), 300) << "nipple tissue just behind the tip";
    ASSERT_TRUE(g.nearestVoxel(g.lpsToIndex(tip - Vec3{0.0, 3.0, 0.0}), v));
    EXPECT_EQ(pre.at(v.i, v.j, v.k), 0) << "air in front of the tip";
  }
  for (const LesionTruth& l : p.truth.lesions) {
    EXPECT_GT(l.distance_to_skin_mm, 0.0) << l.name;
    EXPECT_GT(l.distance_to_chest_wall_mm, 8.0 - 1e-9) << l.name;  // placement keeps 8 mm
    EXPECT_GT(l.distance_to_nipple_mm, l.distance_to_skin_mm - 1e-9) << l.name;
  }
}

TEST(BreastPhantom, RicianNoiseNeverGoesNegativeAndRaisesTheAirFloor) {
  BreastDceSpec spec = smallSpec();
  spec.effects = EffectSpec::parse("noise");
  spec.effects.noise_sigma = 15.0;
  const BreastPhantom noisy = makeBreastDce(spec);
  const auto clean = cleanPhantom().dce.phase(0).volume.voxels();
  const auto v = noisy.dce.phase(0).volume.voxels();
  double air = 0.0;
  std::int64_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (clean[i] == 0) {
      air += v[i];
      ++n;
    }
  }
  // Rayleigh floor: mean sigma * sqrt(pi / 2) = 18.8 (to the rounding of stored integers).
  EXPECT_NEAR(air / static_cast<double>(n), 15.0 * std::sqrt(M_PI / 2.0), 0.5);
}

TEST(BreastPhantom, RejectsZeroPhases) {
  BreastDceSpec spec = smallSpec();
  spec.phases = 0;
  EXPECT_THROW(makeBreastDce(spec), InputError);
}

}  // namespace
}  // namespace idv::phantoms
