// A candidate's inscribed radius (the largest ball inside its grown region) on an anisotropic
// 0.7 x 0.7 x 2.5 mm grid: a solid ball gives its radius within one slice spacing, a vessel
// alone at most its own radius, and a vessel running out of the ball leaves the ball's radius
// unchanged while its sphericity drops (what tells a juxta-vascular nodule from a vessel);
// the distance map itself on a known box; a one-voxel region gives a finite 0; a region that
// leaks (its reported centre is the blob's) reads its shape about its own centroid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "SyntheticLung.h"
#include "idv/detection/CandidateFeatures.h"
#include "idv/detection/DistanceMap.h"
#include "idv/detection/SymmetricEigen.h"

namespace idv::detection {
namespace {

const Vec3 kSpacing{0.7, 0.7, 2.5};
const Size3 kSize{64, 64, 24};

using Scene = test::SyntheticLung;

/// -850 HU lung everywhere (one lung label), a +40 HU ball of radius `ball_mm` (0: none) at
/// the centre and, when `vessel_mm` > 0, a +40 HU cylinder of that radius along x through the
/// centre, offset by `vessel_offset_mm` in y.
Scene makeScene(double ball_mm, double vessel_mm, double vessel_offset_mm = 0.0) {
  Scene s = test::syntheticLung(kSize, kSpacing, {31.5, 31.5, 11.0});
  const Geometry& g = s.ct.geometry();
  for (std::int64_t k = 0; k < kSize.z; ++k) {
    for (std::int64_t j = 0; j < kSize.y; ++j) {
      for (std::int64_t i = 0; i < kSize.x; ++i) {
        const Vec3 d = g.indexToLps(Index3{i, j, k}) - s.centre;
        const bool inBall = norm(d) <= ball_mm;
        const double dy = d[1] - vessel_offset_mm;
        const bool inVessel = vessel_mm > 0.0 && std::sqrt(dy * dy + d[2] * d[2]) <= vessel_mm;
        if (inBall || inVessel) {
          s.ct.at(i, j, k) = 40;
        }
      }
    }
  }
  return s;
}

/// LPS of a voxel given by its offset in the grid (x fastest).
Vec3 lpsOf(const Geometry& g, std::int64_t offset) {
  const std::int64_t nx = g.size().x;
  const std::int64_t ny = g.size().y;
  return g.indexToLps(Index3{offset % nx, (offset / nx) % ny, offset / (nx * ny)});
}

CandidateFeatures measureAt(const Scene& s, double sigma_mm) {
  BlobCandidate b;
  b.center_lps = s.centre;
  b.sigma_mm = sigma_mm;
  b.eigen = {-1.0, -1.0, -1.0};
  return measureCandidate(s.ct, s.lungs, b);
}

TEST(DistanceMap, BorderVoxelsAreZeroAndDepthFollowsTheSpacing) {
  // A 9 x 9 x 5 block of object in a grid one voxel larger on every side.
  Volume<std::uint8_t> m(Geometry({11, 11, 7}, kSpacing, {0.0, 0.0, 0.0}), 0);
  for (std::int64_t k = 1; k <= 5; ++k) {
    for (std::int64_t j = 1; j <= 9; ++j) {
      for (std::int64_t i = 1; i <= 9; ++i) {
        m.at(i, j, k) = 1;
      }
    }
  }
  const FloatVolume d = signedDistanceMm(m);
  EXPECT_LE(d.at(0, 5, 3), 0.7F + 1e-4F);  // background next to the border: one voxel out
  EXPECT_GT(d.at(0, 5, 3), 0.0F);
  EXPECT_LE(d.at(1, 5, 3), 0.0F);  // the object's border voxel
  // The centre (5, 5, 3): 2 slices (5 mm) to the top and bottom border voxels, 4 columns
  // (2.8 mm) to the side ones: the in-plane border is the nearer.
  EXPECT_NEAR(-d.at(5, 5, 3), 2.8, 0.7 + 1e-3);
  EXPECT_LT(d.at(5, 5, 3), d.at(2, 5, 3));  // deeper inside is more negative
}

TEST(CandidateFeatures, InscribedRadiusOfABallAVesselAndABallWithAVessel) {
  const double ball = 4.0;
  const CandidateFeatures alone = measureAt(makeScene(ball, 0.0), ball / std::sqrt(3.0));
  ASSERT_GT(alone.volume_mm3, 0.0);
  // Three slices of 2.5 mm hold the ball: its border (26-connected) is at most a slice away.
  EXPECT_GE(alone.inscribed_radius_mm, ball - kSpacing[2]);
  EXPECT_LE(alone.inscribed_radius_mm, ball);
  EXPECT_GT(alone.sphericity, 0.6);

  const CandidateFeatures vessel = measureAt(makeScene(0.0, 1.5), 1.5 / std::sqrt(3.0));
  ASSERT_GT(vessel.volume_mm3, 0.0);
  EXPECT_LE(vessel.inscribed_radius_mm, 1.5 + 0.5 * kSpacing[0]);
  EXPECT_GT(vessel.exits, 1);

  // The vessel along x beside the ball's centre runs out of the cap on both sides: the region
  // is longer, its sphericity lower, its inscribed ball the same.
  const CandidateFeatures attached = measureAt(makeScene(ball, 1.5, 1.0), ball / std::sqrt(3.0));
  EXPECT_GT(attached.volume_mm3, alone.volume_mm3);
  EXPECT_GT(attached.exits, 0);
  EXPECT_LT(attached.sphericity, alone.sphericity);
  EXPECT_NEAR(attached.inscribed_radius_mm, alone.inscribed_radius_mm, 0.5 * kSpacing[0]);
  EXPECT_GT(attached.inscribed_radius_mm, vessel.inscribed_radius_mm + 1.5);
}

TEST(CandidateFeatures, AOneVoxelRegionHasAFiniteZeroInscribedRadius) {
  Scene s = makeScene(0.0, 0.0);
  const Index3 c{31, 31, 11};
  s.ct.at(c) = 40;
  s.centre = s.ct.geometry().indexToLps(c);
  const CandidateFeatures f = measureAt(s, 0.5);
  ASSERT_EQ(f.voxels.size(), 1U);
  EXPECT_TRUE(std::isfinite(f.inscribed_radius_mm));
  EXPECT_EQ(f.inscribed_radius_mm, 0.0);
}

TEST(CandidateFeatures, ALeakingRegionsSphericityIsAboutItsOwnCentroid) {
  // A vessel runs out of the ball on one side only (+x): the region leaks through the cap, so
  // its reported centre stays the blob's, while its centroid moves along the vessel.
  const double ball = 3.0;
  Scene s = makeScene(ball, 0.0);
  const Geometry& g = s.ct.geometry();
  for (std::int64_t k = 0; k < kSize.z; ++k) {
    for (std::int64_t j = 0; j < kSize.y; ++j) {
      for (std::int64_t i = 0; i < kSize.x; ++i) {
        const Vec3 d = g.indexToLps(Index3{i, j, k}) - s.centre;
        if (d[0] > 0.0 && std::sqrt(d[1] * d[1] + d[2] * d[2]) <= 2.5) {
          s.ct.at(i, j, k) = 40;
        }
      }
    }
  }
  const CandidateFeatures f = measureAt(s, ball / std::sqrt(3.0));
  ASSERT_GT(f.leak_fraction, 0.05);
  EXPECT_EQ(f.center_lps, s.centre);
  // Central second moments of the region's voxels from its raw ones, E[p p^T] - E[p] E[p]^T,
  // plus each voxel's own extent.
  Vec3 mean{0.0, 0.0, 0.0};
  std::array<double, 9> raw{};
  for (const std::int64_t v : f.voxels) {
    const Vec3 p = lpsOf(g, v);
    mean = mean + p;
    for (std::size_t a = 0; a < 3; ++a) {
      for (std::size_t b = 0; b < 3; ++b) {
        raw[3 * a + b] += p[a] * p[b];
      }
    }
  }
  const auto n = static_cast<double>(f.voxels.size());
  mean = (1.0 / n) * mean;
  ASSERT_GT(norm(mean - s.centre), 1.0);  // the vessel drags the centroid a millimetre or more
  const auto central = [&](std::size_t a, std::size_t b) {
    return raw[3 * a + b] / n - mean[a] * mean[b] +
           (a == b ? kSpacing[a] * kSpacing[a] / 12.0 : 0.0);
  };
  SymMat3 m;
  m.xx = central(0, 0);
  m.xy = central(0, 1);
  m.xz = central(0, 2);
  m.yy = central(1, 1);
  m.yz = central(1, 2);
  m.zz = central(2, 2);
  const std::array<double, 3> e = eigenvaluesAscending(m);
  EXPECT_NEAR(f.sphericity, std::sqrt(e[0] / e[2]), 1e-6);
}

}  // namespace
}  // namespace idv::detection
