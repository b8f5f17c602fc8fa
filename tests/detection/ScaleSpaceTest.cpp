// The scale-normalised blob response: a sphere peaks near sigma = r / sqrt(3); the same sphere
// on an isotropic and on a 0.7 x 0.7 x 2.0 mm grid gives the same peak within 10%; scales
// below the grid's resolution are clamped with a warning; hard inputs give finite output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "idv/core/Errors.h"
#include "idv/detection/BlobCandidates.h"
#include "idv/detection/BlobMeasure.h"
#include "idv/detection/HessianScaleSpace.h"
#include "idv/detection/NoduleDetector.h"

namespace idv::detection {
namespace {

/// A sphere of radius r mm (+40 HU in -850 HU) with each voxel's value its covered fraction
/// (8^3 subsamples), so the object is the same whatever the grid.
FloatVolume sphereVolume(Size3 n, Vec3 spacing, double r) {
  const Geometry g(n, spacing, {0.0, 0.0, 0.0});
  FloatVolume v(g, -850.0F);
  const Vec3 c =
      g.indexToLps(Vec3{0.5 * static_cast<double>(n.x - 1), 0.5 * static_cast<double>(n.y - 1),
                        0.5 * static_cast<double>(n.z - 1)});
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        if (norm(p - c) > r + norm(spacing)) {
          continue;
        }
        int inside = 0;
        for (int s = 0; s < 512; ++s) {
          const Vec3 q{p[0] + spacing[0] * ((s % 8 + 0.5) / 8.0 - 0.5),
                       p[1] + spacing[1] * ((s / 8 % 8 + 0.5) / 8.0 - 0.5),
                       p[2] + spacing[2] * ((s / 64 + 0.5) / 8.0 - 0.5)};
          inside += norm(q - c) <= r ? 1 : 0;
        }
        v.at(i, j, k) = static_cast<float>(-850.0 + 890.0 * inside / 512.0);
      }
    }
  }
  return v;
}

double peakResponse(const FloatVolume& v, double sigma) {
  const Volume<std::uint8_t> mask(v.geometry(), 1);
  const ScaleLevel level = blobResponse(v, mask, sigma, 0.0);
  const auto r = level.response.voxels();
  return static_cast<double>(*std::max_element(r.begin(), r.end()));
}

TEST(ScaleSpace, SpherePeaksNearRadiusOverRootThree) {
  const double r = 4.0;
  const FloatVolume v = sphereVolume({40, 40, 40}, {0.7, 0.7, 0.7}, r);
  double best = 0.0;
  double bestSigma = 0.0;
  for (double s = 1.0; s <= 5.0; s *= 1.1) {
    const double p = peakResponse(v, s);
    ASSERT_TRUE(std::isfinite(p));
    if (p > best) {
      best = p;
      bestSigma = s;
    }
  }
  EXPECT_NEAR(bestSigma, r / std::sqrt(3.0), 0.25 * r / std::sqrt(3.0));
  EXPECT_GT(best, 100.0);  // HU: a clear response for a 890 HU contrast
}

TEST(ScaleSpace, AnisotropicGridGivesTheSamePeakWithinTenPercent) {
  const double r = 5.0;
  const double sigma = r / std::sqrt(3.0);
  const double iso = peakResponse(sphereVolume({40, 40, 40}, {0.7, 0.7, 0.7}, r), sigma);
  const double aniso = peakResponse(sphereVolume({40, 40, 14}, {0.7, 0.7, 2.0}, r), sigma);
  EXPECT_NEAR(aniso / iso, 1.0, 0.10) << "iso " << iso << " HU, aniso " << aniso << " HU";
}

TEST(ScaleSpace, FastPathKeepsThePeakWithinTenPercent) {
  const double r = 8.0;
  const double sigma = r / std::sqrt(3.0);
  const FloatVolume v = sphereVolume({64, 64, 64}, {0.7, 0.7, 0.7}, r);
  const Volume<std::uint8_t> mask(v.geometry(), 1);
  const ScaleLevel fast = blobResponse(v, mask, sigma, 1.5);
  EXPECT_GT(fast.factor.i, 1);
  const auto rf = fast.response.voxels();
  const double pf = static_cast<double>(*std::max_element(rf.begin(), rf.end()));
  EXPECT_NEAR(pf / peakResponse(v, sigma), 1.0, 0.10);
}

// The response is computed a plane at a time and the maxima's Hessian at a point; both from
// the same in-plane smoothed volume, so they must give the same number, with derivative kernels
// (sigma above a slice) and with central differences along k (below), on the native and on a
// subsampled level; and a level computed into reused buffers equals one that owns its volumes.
TEST(ScaleSpace, PointHessianReproducesThePlaneResponseAndBuffersChangeNothing) {
  const FloatVolume v = sphereVolume({48, 44, 20}, {0.7, 0.7, 2.0}, 5.0);
  const Volume<std::uint8_t> mask(v.geometry(), 1);
  ScaleSpaceBuffers buffers;
  // A larger level first, so the buffers hold stale numbers from it when the others reuse them.
  (void)blobResponse(v, mask, 4.0, 0.0, &buffers);
  for (const auto& [sigma, minLevel] :
       std::vector<std::pair<double, double>>{{1.5, 0.0}, {2.9, 0.0}, {4.0, 1.5}, {1.2, 0.0}}) {
    const ScaleLevel own = blobResponse(v, mask, sigma, minLevel);
    const ScaleLevel reused = blobResponse(v, mask, sigma, minLevel, &buffers);
    EXPECT_EQ(own.z.derivative, sigma >= 2.0) << "sigma " << sigma;
    ASSERT_EQ(own.response.size(), reused.response.size());
    const Size3 m = own.response.size();
    int positive = 0;
    double worst = 0.0;
    for (std::int64_t k = 0; k < m.z; ++k) {
      for (std::int64_t j = 0; j < m.y; ++j) {
        for (std::int64_t i = 0; i < m.x; ++i) {
          const float r = own.response.at(i, j, k);
          ASSERT_EQ(r, reused.response.at(i, j, k))
              << "sigma " << sigma << " at " << i << "," << j << "," << k;
          const bool border =
              i == 0 || j == 0 || k == 0 || i == m.x - 1 || j == m.y - 1 || k == m.z - 1;
          if (border) {
            ASSERT_EQ(r, 0.0F);
            continue;
          }
          const SymMat3 h = hessianAt(own, i, j, k);
          const double point =
              negativeDefinite(h) ? sigma * sigma * dotMeasure(eigenvaluesByMagnitude(h)) : 0.0;
          worst = std::max(worst, std::abs(point - static_cast<double>(r)));
          positive += r > 0.0F ? 1 : 0;
        }
      }
    }
    EXPECT_GT(positive, 10) << "sigma " << sigma;
    EXPECT_LT(worst, 1e-3) << "sigma " << sigma << ": point and plane Hessians differ";
  }
}

// The detector takes each level's maxima from three response slices at a time (levelMaxima);
// they must be the maxima of the stored response, every field the same number, whatever the
// level (derivative kernels, central differences, subsampled) and however the slices are split
// between threads: blobs of several sizes in noisy lung, part of the crop outside the mask.
TEST(ScaleSpace, MaximaFromRollingSlicesAreTheStoredResponsesMaxima) {
  const Geometry g({56, 52, 40}, {0.7, 0.7, 1.25}, {0.0, 0.0, 0.0});
  FloatVolume v(g, -850.0F);
  Volume<std::uint8_t> mask(g, 1);
  const std::vector<std::pair<Vec3, double>> blobs = {
      {{10.0, 12.0, 14.0}, 2.0}, {{26.0, 20.0, 30.0}, 4.0}, {{20.0, 28.0, 22.0}, 3.0}};
  std::uint32_t state = 12345U;
  for (std::int64_t k = 0; k < g.size().z; ++k) {
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        state = state * 1664525U + 1013904223U;  // noise of +-20 HU
        float hu = -850.0F + 40.0F * (static_cast<float>(state >> 8) / 16777216.0F - 0.5F);
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        for (const auto& [c, r] : blobs) {
          hu += 800.0F * static_cast<float>(std::exp(-0.5 * dot(p - c, p - c) / (r * r)));
        }
        v.at(i, j, k) = hu;
        mask.at(i, j, k) = i < 50 ? 1 : 0;
      }
    }
  }
  for (const auto& [sigma, minLevel] : std::vector<std::pair<double, double>>{
           {0.9, 1.5}, {1.7, 1.5}, {2.6, 1.5}, {4.0, 1.5}, {2.6, 0.0}}) {
    const std::vector<BlobMaximum> stored =
        localMaxima(blobResponse(v, mask, sigma, minLevel), 3, 1.0, 100000);
    ScaleSpaceBuffers buffers;
    const ScaleLevel level = smoothedLevel(v, sigma, minLevel, &buffers);
    EXPECT_TRUE(level.response.empty());
    const std::vector<BlobMaximum> rolled = levelMaxima(level, mask, 3, 1.0, 100000);
    EXPECT_GE(stored.size(), 3U) << "sigma " << sigma;
    ASSERT_EQ(rolled.size(), stored.size()) << "sigma " << sigma;
    for (std::size_t n = 0; n < stored.size(); ++n) {
      EXPECT_EQ(rolled[n].center_lps, stored[n].center_lps) << "sigma " << sigma << " #" << n;
      EXPECT_EQ(rolled[n].response, stored[n].response) << "sigma " << sigma << " #" << n;
      EXPECT_EQ(rolled[n].eigen.l1, stored[n].eigen.l1) << "sigma " << sigma << " #" << n;
      EXPECT_EQ(rolled[n].eigen.l3, stored[n].eigen.l3) << "sigma " << sigma << " #" << n;
      EXPECT_EQ(rolled[n].scale, 3);
    }
    // At most max_count, the strongest.
    const std::vector<BlobMaximum> two = levelMaxima(level, mask, 3, 1.0, 2);
    ASSERT_EQ(two.size(), 2U);
    EXPECT_EQ(two[1].response, stored[1].response);
  }
  // A level too thin for a 26-neighbourhood has no maxima.
  const FloatVolume flat(Geometry({20, 20, 2}, {0.7, 0.7, 1.25}, {0.0, 0.0, 0.0}), -850.0F);
  const Volume<std::uint8_t> all(flat.geometry(), 1);
  EXPECT_TRUE(levelMaxima(smoothedLevel(flat, 1.0, 1.5), all, 0, 1.0, 10).empty());
}

TEST(ScaleSpace, SigmaBelowTheVoxelSizeIsClampedWithAWarning) {
  const Geometry g({10, 10, 10}, {0.7, 0.7, 2.0}, {0.0, 0.0, 0.0});
  std::vector<std::string> warnings;
  const auto s = clampSigmas({0.3, 1.5, 0.6}, g, warnings);
  ASSERT_EQ(s.size(), 2u);  // 0.3 and 0.6 both clamp to 1.0 and merge
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  EXPECT_DOUBLE_EQ(s[1], 1.5);
  EXPECT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("clamped"), std::string::npos);
  EXPECT_THROW(clampSigmas({-1.0}, g, warnings), InputError);
  EXPECT_THROW(clampSigmas({std::nan("")}, g, warnings), InputError);
}

void expectFinite(const DetectionResult& r) {
  for (const float p : r.probability.voxels()) {
    ASSERT_TRUE(std::isfinite(p));
    ASSERT_GE(p, 0.0F);
    ASSERT_LE(p, 1.0F);
  }
  for (const auto& c : r.candidates) {
    EXPECT_TRUE(std::isfinite(c.probability));
    EXPECT_TRUE(std::isfinite(c.diameter_mm));
  }
}

DetectionOptions optionsWithModel() {
  DetectionOptions o;
  o.model =
      NoduleModel::readFile(std::string(IDV_SOURCE_DIR) + "/resources/detection/nodule-model.json");
  return o;
}

TEST(DetectionHardCases, ConstantVolumesHaveNoLungsAndNoFindings) {
  for (const std::int16_t value : {std::int16_t{-1000}, std::int16_t{0}, std::int16_t{3071}}) {
    // 16 slices of 2 mm: enough chest (30 mm) to be searched, so the lung mask runs.
    const CtVolume ct(Geometry({48, 48, 16}, {0.7, 0.7, 2.0}, {0.0, 0.0, 0.0}), value);
    const DetectionResult r = detectNodules(ct, optionsWithModel());
    EXPECT_TRUE(r.findings.empty());
    EXPECT_TRUE(r.lungs.bbox.empty());
    EXPECT_FALSE(r.warnings.empty());
    expectFinite(r);
  }
}

TEST(DetectionHardCases, ExtremeHuAndASingleSliceGiveFiniteOutput) {
  // A body of water with a lung of -850 holding a +3071 blob, outside padding -3024 (stored
  // as int16 by scanners with a -3024 padding value); then the same as a single slice.
  for (const std::int64_t nz : {std::int64_t{20}, std::int64_t{1}}) {
    const Geometry g({64, 64, nz}, {0.8, 0.8, 2.0}, {0.0, 0.0, 0.0});
    CtVolume ct(g, -3024);
    for (std::int64_t k = 0; k < nz; ++k) {
      for (std::int64_t j = 4; j < 60; ++j) {
        for (std::int64_t i = 4; i < 60; ++i) {
          const double dx = static_cast<double>(i) - 32.0;
          const double dy = static_cast<double>(j) - 32.0;
          const double d = std::sqrt(dx * dx + dy * dy);
          ct.at(i, j, k) = d < 4.0 ? 3071 : d < 20.0 ? -850 : 0;
        }
      }
    }
    const DetectionResult r = detectNodules(ct, optionsWithModel());
    expectFinite(r);
  }
}

}  // namespace
}  // namespace idv::detection

namespace idv::detection {
namespace {

TEST(DetectionProgress, ReportsProgressAndCancelsThroughTheDelegate) {
  const Geometry g({64, 64, 16}, {0.8, 0.8, 2.0}, {0.0, 0.0, 0.0});  // 32 mm: searched
  CtVolume ct(g, 0);
  for (std::int64_t k = 0; k < 16; ++k) {
    for (std::int64_t j = 8; j < 56; ++j) {
      for (std::int64_t i = 8; i < 56; ++i) {
        ct.at(i, j, k) = -850;
      }
    }
  }
  CancelFlag progress;
  (void)detectNodules(ct, optionsWithModel(), &progress);
  EXPECT_GE(progress.last(), 0.9);  // the job reported its way to the end
  CancelFlag cancel;
  cancel.cancel();
  EXPECT_THROW(detectNodules(ct, optionsWithModel(), &cancel), Cancelled);
}

}  // namespace
}  // namespace idv::detection
