#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/phantoms/Effects.h"

namespace idv::phantoms {
namespace {

FloatVolume constant(float value, Size3 size = {32, 32, 16}, Vec3 spacing = {0.7, 0.7, 2.0}) {
  return FloatVolume(Geometry(size, spacing, {0, 0, 0}), value);
}

double mean(const FloatVolume& v) {
  const auto d = v.voxels();
  return std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
}

double stddev(const FloatVolume& v) {
  const double m = mean(v);
  double s = 0.0;
  for (float x : v.voxels()) {
    s += (static_cast<double>(x) - m) * (static_cast<double>(x) - m);
  }
  return std::sqrt(s / static_cast<double>(v.voxelCount()));
}

TEST(EffectSpec, ParsesListsAndRejectsUnknownNames) {
  const EffectSpec e = EffectSpec::parse("noise, pve,slice-thickness");
  EXPECT_TRUE(e.noise && e.pve && e.slice_thickness);
  EXPECT_FALSE(e.motion || e.bias_field);
  EXPECT_EQ(e.enabled(), (std::vector<std::string>{"slice-thickness", "pve", "noise"}));
  EXPECT_FALSE(EffectSpec::parse("none").any());
  EXPECT_FALSE(EffectSpec::parse("").any());
  EXPECT_THROW(EffectSpec::parse("noise,sparkle"), InputError);
}

TEST(Effects, BlurAndSliceProfileKeepConstantsExactly) {
  FloatVolume v = constant(-850.0f);
  applyGaussianBlur(v, 1.2);
  applySliceProfile(v, 5.0);
  for (float x : v.voxels()) {
    ASSERT_NEAR(x, -850.0f, 1e-3f);
  }
}

TEST(Effects, BlurOfAStepIsSymmetricAndConservesMass) {
  FloatVolume v = constant(0.0f, {64, 4, 4}, {0.5, 0.5, 0.5});
  for (std::int64_t k = 0; k < 4; ++k) {
    for (std::int64_t j = 0; j < 4; ++j) {
      v.at(32, j, k) = 1000.0f;
    }
  }
  const double before = mean(v);
  applyGaussianBlur(v, 2.0);
  EXPECT_NEAR(mean(v), before, 1e-3);
  EXPECT_NEAR(v.at(30, 1, 1), v.at(34, 1, 1), 1e-3);
  EXPECT_LT(v.at(32, 1, 1), 1000.0f);
  // FWHM 2 mm = 4 voxels: the value 2 voxels out is half the peak.
  EXPECT_NEAR(v.at(34, 1, 1) / v.at(32, 1, 1), 0.5, 0.03);
}

TEST(Effects, SliceProfileAveragesOverItsWidth) {
  // 2.0 mm slices, 6.0 mm profile: three slices with full weight.
  FloatVolume v = constant(0.0f, {2, 2, 9}, {1, 1, 2.0});
  v.at(0, 0, 4) = 300.0f;
  applySliceProfile(v, 6.0);
  EXPECT_NEAR(v.at(0, 0, 3), 100.0f, 1e-3f);
  EXPECT_NEAR(v.at(0, 0, 4), 100.0f, 1e-3f);
  EXPECT_NEAR(v.at(0, 0, 5), 100.0f, 1e-3f);
  EXPECT_NEAR(v.at(0, 0, 6), 0.0f, 1e-6f);
}

TEST(Effects, GaussianNoiseHasTheRequestedSigmaAndIsDeterministic) {
  FloatVolume a = constant(40.0f, {64, 64, 32});
  FloatVolume b = constant(40.0f, {64, 64, 32});
  addGaussianNoise(a, 20.0, 42);
  addGaussianNoise(b, 20.0, 42);
  EXPECT_NEAR(mean(a), 40.0, 0.2);
  EXPECT_NEAR(stddev(a), 20.0, 0.2);
  EXPECT_TRUE(std::equal(a.voxels().begin(), a.voxels().end(), b.voxels().begin()));
  FloatVolume c = constant(40.0f, {64, 64, 32});
  addGaussianNoise(c, 20.0, 43);
  EXPECT_FALSE(std::equal(a.voxels().begin(), a.voxels().end(), c.voxels().begin()));
}

TEST(Effects, RicianNoiseOnZeroSignalIsRayleigh) {
  FloatVolume v = constant(0.0f, {64, 64, 32});
  addRicianNoise(v, 10.0, 7);
  // Rayleigh mean sigma * sqrt(pi / 2); never negative.
  EXPECT_NEAR(mean(v), 10.0 * std::sqrt(M_PI / 2.0), 0.1);
  for (float x : v.voxels()) {
    ASSERT_GE(x, 0.0f);
  }
}

TEST(Effects, BiasFieldStaysWithinItsAmplitude) {
  FloatVolume v = constant(100.0f);
  applyBiasField(v, 0.15, 3);
  float lo = 1e9f;
  float hi = -1e9f;
  for (float x : v.voxels()) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_GE(lo, 85.0f - 1e-3f);
  EXPECT_LE(hi, 115.0f + 1e-3f);
  EXPECT_GT(hi - lo, 1.0f);  // it does vary
}

}  // namespace
}  // namespace idv::phantoms
