// One candidate per structure: a part-solid nodule's solid core (the stronger blob, the less
// probable reading) and its whole-nodule candidate share a centre; the whole nodule replaces the
// core when it is more probable and the core a small part of it, while two readings of about
// the same region (LIDC-IDRI-0002's left hilum: 2195 and 2572 voxels, p 0.002 and 0.75) keep the
// stronger blob's. A candidate most of whose region another holds goes even when its centre is
// free; one that only touches it stays. Without a model nothing replaces anything.
#include <gtest/gtest.h>

#include "idv/detection/CandidateOverlap.h"

namespace idv::detection {
namespace {

const Geometry kGrid({20, 20, 20}, {0.7, 0.7, 1.25}, {0.0, 0.0, 0.0});

/// The offset of voxel (i, j, k) in kGrid.
std::int64_t at(std::int64_t i, std::int64_t j, std::int64_t k) {
  return i + 20 * (j + 20 * k);
}

/// Adds the voxels of the box [lo, hi] (inclusive) to c's region.
void addBox(CandidateFeatures& c, const Index3& lo, const Index3& hi) {
  for (std::int64_t z = lo.k; z <= hi.k; ++z) {
    for (std::int64_t y = lo.j; y <= hi.j; ++y) {
      for (std::int64_t x = lo.i; x <= hi.i; ++x) {
        c.voxels.push_back(at(x, y, z));
      }
    }
  }
}

/// A candidate whose region is the cube of half-width `half` voxels around voxel (i, j, k).
CandidateFeatures cube(std::int64_t i, std::int64_t j, std::int64_t k, std::int64_t half,
                       double response, double probability) {
  CandidateFeatures c;
  c.blob.center_lps = kGrid.indexToLps(Index3{i, j, k});
  c.blob.response = response;
  c.probability = probability;
  addBox(c, {i - half, j - half, k - half}, {i + half, j + half, k + half});
  return c;
}

TEST(CandidateOverlap, AWholePartSolidNoduleReplacesItsSolidCore) {
  // The solid core: a strong blob, a 3^3 region, p 0.09; the whole nodule: a weaker blob, a 7^3
  // region around the same centre, p 0.71 (the numbers of a missed 12 mm part-solid phantom).
  const std::vector<CandidateFeatures> both{cube(10, 10, 10, 1, 87.3, 0.09),
                                            cube(10, 10, 10, 3, 36.8, 0.71)};
  const auto kept = dropClaimedCandidates(both, kGrid);
  ASSERT_EQ(kept.size(), 1U);
  EXPECT_DOUBLE_EQ(kept[0].probability, 0.71);
  EXPECT_EQ(kept[0].voxels.size(), 343U);

  // Less probable than its core, the whole stays dropped.
  std::vector<CandidateFeatures> lessProbable = both;
  lessProbable[1].probability = 0.05;
  const auto core = dropClaimedCandidates(lessProbable, kGrid);
  ASSERT_EQ(core.size(), 1U);
  EXPECT_EQ(core[0].voxels.size(), 27U);

  // A core whose region runs out of the whole (a third of it outside) is not a part of it.
  std::vector<CandidateFeatures> leaking = both;
  addBox(leaking[0], {14, 9, 10}, {17, 11, 10});
  const auto leak = dropClaimedCandidates(leaking, kGrid);
  ASSERT_EQ(leak.size(), 1U);
  EXPECT_DOUBLE_EQ(leak[0].probability, 0.09);

  // The whole also runs into a kept vessel's region (a minority of its voxels): the core is
  // replaced, the vessel stays.
  std::vector<CandidateFeatures> withVessel{cube(10, 10, 10, 1, 87.3, 0.09),
                                            cube(13, 10, 10, 1, 60.0, 0.01),
                                            cube(10, 10, 10, 3, 36.8, 0.71)};
  const auto three = dropClaimedCandidates(withVessel, kGrid);
  ASSERT_EQ(three.size(), 2U);
  EXPECT_DOUBLE_EQ(three[0].probability, 0.01);
  EXPECT_DOUBLE_EQ(three[1].probability, 0.71);
}

TEST(CandidateOverlap, TwoReadingsOfAboutTheSameRegionKeepTheStrongerBlob) {
  // The same structure read on both paths: 343 and 343 + 56 voxels (1.16x), the weaker blob far
  // more probable -- the stronger blob's reading stays, as for LIDC-IDRI-0002's left hilum.
  CandidateFeatures plain = cube(10, 10, 10, 3, 38.1, 0.002);
  CandidateFeatures windowed = cube(10, 10, 10, 3, 21.9, 0.753);
  addBox(windowed, {14, 7, 7}, {14, 13, 13});
  addBox(windowed, {6, 7, 7}, {6, 13, 13});
  ASSERT_LT(windowed.voxels.size(), kTakeOverGrowth * plain.voxels.size());
  const auto kept = dropClaimedCandidates({plain, windowed}, kGrid);
  ASSERT_EQ(kept.size(), 1U);
  EXPECT_DOUBLE_EQ(kept[0].probability, 0.002);
}

TEST(CandidateOverlap, MostOfARegionClaimedDropsItATouchDoesNot) {
  // The first holds x 5..11. The second (centre x 12, free) has x 9..15: 3 of its 7 columns
  // claimed, kept. The third's centre x 13 lies in the second's region: dropped.
  const std::vector<CandidateFeatures> c{cube(8, 10, 10, 3, 100.0, 0.9),
                                         cube(12, 10, 10, 3, 90.0, 0.8),
                                         cube(13, 10, 10, 1, 80.0, 0.7)};
  const auto kept = dropClaimedCandidates(c, kGrid);
  ASSERT_EQ(kept.size(), 2U);
  EXPECT_DOUBLE_EQ(kept[0].probability, 0.9);
  EXPECT_DOUBLE_EQ(kept[1].probability, 0.8);

  // A blob centred outside the first's region (x 2) whose region runs into it: 27 of its 28
  // voxels claimed, dropped although its centre is free; with 13 of 28 it stays.
  CandidateFeatures mostly = cube(8, 10, 10, 1, 90.0, 0.8);
  mostly.blob.center_lps = kGrid.indexToLps(Index3{2, 10, 10});
  mostly.voxels.push_back(at(2, 10, 10));
  EXPECT_EQ(dropClaimedCandidates({c[0], mostly}, kGrid).size(), 1U);
  CandidateFeatures touching = mostly;
  touching.voxels.resize(13);  // x 7..9 of the first rows: all claimed, with 15 free voxels
  addBox(touching, {1, 0, 2}, {1, 14, 2});
  ASSERT_EQ(touching.voxels.size(), 28U);
  EXPECT_EQ(dropClaimedCandidates({c[0], touching}, kGrid).size(), 2U);
}

TEST(CandidateOverlap, WithoutAModelTheStrongerBlobWinsAndNothingIsLost) {
  // No model: every probability 0; separate candidates all stay, strongest blob first, and a
  // larger region around a stronger blob's is dropped, not swapped in.
  std::vector<CandidateFeatures> c{cube(4, 4, 4, 1, 10.0, 0.0), cube(15, 15, 15, 1, 30.0, 0.0),
                                   cube(4, 15, 4, 1, 20.0, 0.0), cube(15, 15, 15, 3, 5.0, 0.0)};
  const auto kept = dropClaimedCandidates(c, kGrid);
  ASSERT_EQ(kept.size(), 3U);
  EXPECT_DOUBLE_EQ(kept[0].blob.response, 30.0);
  EXPECT_DOUBLE_EQ(kept[1].blob.response, 20.0);
  EXPECT_DOUBLE_EQ(kept[2].blob.response, 10.0);
  EXPECT_TRUE(dropClaimedCandidates({}, kGrid).empty());
}

}  // namespace
}  // namespace idv::detection
