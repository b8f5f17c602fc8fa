#include <cmath>
#include <set>

#include <gtest/gtest.h>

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
    EXPECT_EQ(std::string(toString(classifyCurve(times, curve))), l.kinetics) << l.name;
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
  const auto& a = cleanPhantom().dce;
  EXPECT_TRUE(std::equal(a.phase(0).volume.voxels().begin(), a.phase(0).volume.voxels().end(),
                         moved.dce.phase(0).volume.voxels().begin()));
  EXPECT_FALSE(std::equal(a.phase(3).volume.voxels().begin(), a.phase(3).volume.voxels().end(),
                          moved.dce.phase(3).volume.voxels().begin()));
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
