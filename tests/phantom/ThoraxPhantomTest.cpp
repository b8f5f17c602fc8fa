#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::phantoms {
namespace {

/// A quarter-resolution thorax (same field of view as the default scan) for fast tests.
ThoraxSpec smallSpec(std::uint64_t seed = 3) {
  ThoraxSpec s;
  s.size = {256, 256, 80};
  s.spacing_mm = {1.4, 1.4, 4.0};
  s.seed = seed;
  return s;
}

const ThoraxPhantom& cleanPhantom() {
  static const ThoraxPhantom p = makeThorax(smallSpec());
  return p;
}

TEST(ThoraxPhantom, WithoutEffectsValuesArePiecewiseConstant) {
  const ThoraxPhantom& p = cleanPhantom();
  std::set<std::int16_t> values(p.hu.voxels().begin(), p.hu.voxels().end());
  std::set<std::int16_t> expected{-1000, -850, -100, 10, 15, 35, 40, 45, 220, 400, 700};
  for (const LesionTruth& l : p.truth.lesions) {
    expected.insert(static_cast<std::int16_t>(l.value));
    if (l.type == FindingType::PartSolid) {
      expected.insert(static_cast<std::int16_t>(l.core_value));
    }
  }
  // Every voxel carries one of the material values and nothing in between.
  for (std::int16_t v : values) {
    EXPECT_TRUE(expected.count(v)) << "unexpected HU " << v;
  }
  EXPECT_TRUE(p.truth.effects.enabled().empty());
}

TEST(ThoraxPhantom, NoduleVoxelsInsideTheirRadiusHaveThePrescribedValue) {
  const ThoraxPhantom& p = cleanPhantom();
  ASSERT_EQ(p.truth.lesions.size(), ThoraxSpec::defaultNodules().size());
  const Geometry& g = p.hu.geometry();
  for (const LesionTruth& l : p.truth.lesions) {
    if (l.shape != "sphere") {
      continue;
    }
    const double r = 0.5 * l.diameter_mm;
    const double coreR = 0.5 * l.core_diameter_mm;
    const Vec3 c = g.lpsToIndex(l.center_lps);
    int inside = 0;
    for (auto k = static_cast<std::int64_t>(c[2] - r / 4.0) - 1;
         k <= static_cast<std::int64_t>(c[2] + r / 4.0) + 1; ++k) {
      for (auto j = static_cast<std::int64_t>(c[1] - r / 1.4) - 1;
           j <= static_cast<std::int64_t>(c[1] + r / 1.4) + 1; ++j) {
        for (auto i = static_cast<std::int64_t>(c[0] - r / 1.4) - 1;
             i <= static_cast<std::int64_t>(c[0] + r / 1.4) + 1; ++i) {
          if (!g.contains(Index3{i, j, k})) {
            continue;
          }
          const double d = norm(g.indexToLps(Index3{i, j, k}) - l.center_lps);
          if (d > r) {
            continue;
          }
          ++inside;
          const double expected =
              (l.type == FindingType::PartSolid && d <= coreR) ? l.core_value : l.value;
          ASSERT_EQ(p.hu.at(i, j, k), static_cast<std::int16_t>(expected)) << l.name;
          ASSERT_EQ(p.nodules.voxels().at(i, j, k), l.label) << l.name;
        }
      }
    }
    EXPECT_GT(inside, 0) << l.name << " has no voxel centre inside its radius";
    // The centre sits on a voxel centre.
    const Vec3 ijk = g.lpsToIndex(l.center_lps);
    for (double x : ijk) {
      EXPECT_NEAR(x, std::round(x), 1e-6) << l.name;
    }
  }
}

TEST(ThoraxPhantom, NoduleVolumesMatchTheirVoxelsAndTheAnalyticVolume) {
  const ThoraxPhantom& p = cleanPhantom();
  const Vec3 s = p.hu.geometry().spacing();
  const double halfDiagonal = 0.5 * std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (const LesionTruth& l : p.truth.lesions) {
    EXPECT_DOUBLE_EQ(l.volume_mm3, p.nodules.volumeMm3(l.label));
    if (l.shape == "sphere") {
      const double r = 0.5 * l.diameter_mm;
      EXPECT_LE(std::abs(l.volume_mm3 - l.analytic_volume_mm3),
                4.0 * std::numbers::pi * r * r * halfDiagonal)
          << l.name;
    }
  }
}

// What a reader outlines is the part of a nodule inside the lungs: all of an isolated or a
// juxta-vascular nodule, a juxta-pleural one less the cap of its sphere inside the chest wall
// (its centre 0.8 r inside the lung, along a ray that may meet the wall obliquely: at most
// about a fifth). Counted on the voxels against the anatomy's lungs, and kept in truth.json.
TEST(ThoraxPhantom, LungSideVolumesLeaveOutOnlyWhatLiesInTheChestWall) {
  const ThoraxPhantom& p = cleanPhantom();
  const auto& nodules = p.nodules.voxels();
  const auto& lungs = p.lungs.voxels();
  int pleural = 0;
  for (const LesionTruth& l : p.truth.lesions) {
    std::int64_t inLung = 0;
    for (std::size_t v = 0; v < nodules.voxelCount(); ++v) {
      inLung += nodules.data()[v] == l.label && lungs.data()[v] != 0 ? 1 : 0;
    }
    EXPECT_DOUBLE_EQ(l.lung_volume_mm3,
                     static_cast<double>(inLung) * p.hu.geometry().voxelVolumeMm3())
        << l.name;
    if (l.context == "juxta-pleural") {
      ++pleural;
      EXPECT_LT(l.lung_volume_mm3, l.volume_mm3) << l.name;
      EXPECT_GT(l.lung_volume_mm3, 0.8 * l.volume_mm3) << l.name;
    } else {
      EXPECT_DOUBLE_EQ(l.lung_volume_mm3, l.volume_mm3) << l.name;
    }
  }
  EXPECT_GE(pleural, 2);
  const PhantomTruth back = PhantomTruth::fromJson(p.truth.toJson());
  ASSERT_EQ(back.lesions.size(), p.truth.lesions.size());
  for (std::size_t n = 0; n < back.lesions.size(); ++n) {
    EXPECT_EQ(back.lesions[n].lung_volume_mm3, p.truth.lesions[n].lung_volume_mm3);
  }
}

TEST(ThoraxPhantom, NodulesCoverEveryTypeContextAndSize) {
  const ThoraxPhantom& p = cleanPhantom();
  std::map<std::string, int> contexts;
  std::map<FindingType, int> types;
  double dmin = 1e9;
  double dmax = 0.0;
  for (const LesionTruth& l : p.truth.lesions) {
    contexts[l.context]++;
    types[l.type]++;
    dmin = std::min(dmin, l.diameter_mm);
    dmax = std::max(dmax, l.diameter_mm);
    EXPECT_EQ(l.side, sideOf(l.center_lps));
  }
  EXPECT_GE(contexts["juxta-pleural"], 1);
  EXPECT_GE(contexts["juxta-vascular"], 1);
  EXPECT_GE(types[FindingType::GroundGlass], 1);
  EXPECT_GE(types[FindingType::PartSolid], 1);
  EXPECT_DOUBLE_EQ(dmin, 3.0);
  EXPECT_DOUBLE_EQ(dmax, 30.0);
}

TEST(ThoraxPhantom, NodulesLieInTheLungsAndJuxtaPleuralOnesTouchTheWall) {
  const ThoraxPhantom& p = cleanPhantom();
  const auto labels = p.nodules.voxels().voxels();
  const auto lungs = p.lungs.voxels().voxels();
  for (const LesionTruth& l : p.truth.lesions) {
    std::int64_t total = 0;
    std::int64_t outside = 0;
    for (std::size_t v = 0; v < labels.size(); ++v) {
      if (labels[v] == l.label) {
        ++total;
        outside += lungs[v] == 0 ? 1 : 0;
      }
    }
    ASSERT_GT(total, 0) << l.name;
    const double fraction = static_cast<double>(outside) / static_cast<double>(total);
    if (l.context == "juxta-pleural") {
      EXPECT_GT(fraction, 0.02) << l.name << " does not reach the chest wall";
      EXPECT_LT(fraction, 0.5) << l.name;
    } else {
      EXPECT_EQ(outside, 0) << l.name << " leaves the lung";
    }
  }
}

TEST(ThoraxPhantom, JuxtaVascularNodulesTouchAVesselAndIsolatedOnesDoNot) {
  const ThoraxPhantom& p = cleanPhantom();
  const Geometry& g = p.hu.geometry();
  for (const LesionTruth& l : p.truth.lesions) {
    if (l.context == "juxta-pleural") {
      continue;
    }
    // Soft-tissue voxels (vessels) within 1.4 mm (one voxel) of the nodule: placement keeps
    // isolated nodules 1.5 mm from every vessel surface.
    const double r = 0.5 * l.diameter_mm;
    int soft = 0;
    const Vec3 c = g.lpsToIndex(l.center_lps);
    const double reach = r + 1.4;
    for (auto k = static_cast<std::int64_t>(c[2] - reach / 4.0) - 1;
         k <= static_cast<std::int64_t>(c[2] + reach / 4.0) + 1; ++k) {
      for (auto j = static_cast<std::int64_t>(c[1] - reach / 1.4) - 1;
           j <= static_cast<std::int64_t>(c[1] + reach / 1.4) + 1; ++j) {
        for (auto i = static_cast<std::int64_t>(c[0] - reach / 1.4) - 1;
             i <= static_cast<std::int64_t>(c[0] + reach / 1.4) + 1; ++i) {
          if (!g.contains(Index3{i, j, k}) || p.nodules.voxels().at(i, j, k) != 0) {
            continue;
          }
          const double d = norm(g.indexToLps(Index3{i, j, k}) - l.center_lps);
          if (d <= reach && p.hu.at(i, j, k) == 40) {
            ++soft;
          }
        }
      }
    }
    if (l.context == "juxta-vascular") {
      EXPECT_GT(soft, 0) << l.name << " touches no vessel";
    } else {
      EXPECT_EQ(soft, 0) << l.name << " is not isolated";
    }
  }
}

TEST(ThoraxPhantom, SameSeedSameVoxelsOtherSeedOtherPhantom) {
  const ThoraxPhantom again = makeThorax(smallSpec());
  EXPECT_TRUE(std::equal(again.hu.voxels().begin(), again.hu.voxels().end(),
                         cleanPhantom().hu.voxels().begin()));
  const ThoraxPhantom other = makeThorax(smallSpec(4));
  EXPECT_FALSE(std::equal(other.hu.voxels().begin(), other.hu.voxels().end(),
                          cleanPhantom().hu.voxels().begin()));
}

TEST(ThoraxPhantom, EffectsRunOnlyWhenAskedAndNoiseHasItsSigma) {
  ThoraxSpec spec = smallSpec();
  spec.effects = EffectSpec::parse("noise");
  const ThoraxPhantom noisy = makeThorax(spec);
  // Same anatomy, noise added: the difference in the lung parenchyma is N(0, 20 HU).
  double sum = 0.0;
  double sum2 = 0.0;
  std::int64_t n = 0;
  const auto clean = cleanPhantom().hu.voxels();
  const auto hu = noisy.hu.voxels();
  for (std::size_t v = 0; v < clean.size(); ++v) {
    if (clean[v] == -850) {
      const double d = hu[v] - clean[v];
      sum += d;
      sum2 += d * d;
      ++n;
    }
  }
  ASSERT_GT(n, 100000);
  const double meanDiff = sum / static_cast<double>(n);
  EXPECT_NEAR(meanDiff, 0.0, 0.3);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(n) - meanDiff * meanDiff), 20.0, 0.3);
  EXPECT_EQ(noisy.truth.effects.enabled(), std::vector<std::string>{"noise"});
}

TEST(ThoraxPhantom, PartialVolumeBlurSoftensNoduleEdgesOnly) {
  ThoraxSpec spec = smallSpec();
  spec.effects = EffectSpec::parse("pve");
  spec.effects.psf_fwhm_mm = 3.0;
  const ThoraxPhantom blurred = makeThorax(spec);
  const LesionTruth& big = cleanPhantom().truth.lesions.at(7);  // the 30 mm nodule
  ASSERT_DOUBLE_EQ(big.diameter_mm, 30.0);
  Index3 c;
  ASSERT_TRUE(
      blurred.hu.geometry().nearestVoxel(blurred.hu.geometry().lpsToIndex(big.center_lps), c));
  EXPECT_NEAR(blurred.hu.at(c), big.value, 1.0);  // deep inside: unchanged
  // Intermediate values appear (partial volume), which the clean phantom never has.
  std::set<std::int16_t> values(blurred.hu.voxels().begin(), blurred.hu.voxels().end());
  EXPECT_GT(values.size(), 1000u);
}

TEST(ThoraxPhantom, RejectsMrOnlyEffects) {
  ThoraxSpec spec = smallSpec();
  spec.effects = EffectSpec::parse("bias");
  EXPECT_THROW(makeThorax(spec), InputError);
}

}  // namespace
}  // namespace idv::phantoms
