// One candidate per structure: a part-solid nodule's solid core (the stronger blob, the less
// probable reading) and its whole-nodule candidate share a centre; with a model the more
// probable one is kept, without one the stronger response. A candidate most of whose region
// another already holds goes even when its centre is free; one that only touches it stays.
#include <gtest/gtest.h>

#include "idv/detection/CandidateOverlap.h"

namespace idv::detection {
namespace {

const Geometry kGrid({20, 20, 20}, {0.7, 0.7, 1.25}, {0.0, 0.0, 0.0});

/// A candidate whose region is the cube of half-width `half` voxels around voxel (i, j, k).
CandidateFeatures cube(std::int64_t i, std::int64_t j, std::int64_t k, std::int64_t half,
                       double response, double probability) {
  CandidateFeatures c;
  c.blob.center_lps = kGrid.indexToLps(Index3{i, j, k});
  c.blob.response = response;
  c.probability = probability;
  for (std::int64_t z = k - half; z <= k + half; ++z) {
    for (std::int64_t y = j - half; y <= j + half; ++y) {
      for (std::int64_t x = i - half; x <= i + half; ++x) {
        c.voxels.push_back(x + 20 * (y + 20 * z));
      }
    }
  }
  return c;
}

TEST(CandidateOverlap, TheMoreProbableReadingOfOneNoduleIsKept) {
  // The solid core: a strong blob, a 3^3 region, p 0.09; the whole nodule: a weaker blob, a 7^3
  // region around the same centre, p 0.71 (LIDC-like numbers of a missed 8 mm part-solid one).
  const std::vector<CandidateFeatures> both{cube(10, 10, 10, 1, 133.7, 0.09),
                                            cube(10, 10, 10, 3, 48.0, 0.71)};
  const auto byP = dropClaimedCandidates(both, kGrid, CandidateOrder::Probability);
  ASSERT_EQ(byP.size(), 1U);
  EXPECT_DOUBLE_EQ(byP[0].probability, 0.71);
  EXPECT_EQ(byP[0].voxels.size(), 343U);

  const auto byResponse = dropClaimedCandidates(both, kGrid, CandidateOrder::Response);
  ASSERT_EQ(byResponse.size(), 1U);
  EXPECT_DOUBLE_EQ(byResponse[0].blob.response, 133.7);
  EXPECT_EQ(byResponse[0].voxels.size(), 27U);
}

TEST(CandidateOverlap, MostOfARegionClaimedDropsItATouchDoesNot) {
  // The first holds x 5..11. The second (centre x 12, free) has x 9..15: 3 of its 7 columns
  // claimed, kept. The third's centre x 13 lies in the second's region: dropped.
  const std::vector<CandidateFeatures> c{cube(8, 10, 10, 3, 100.0, 0.9),
                                         cube(12, 10, 10, 3, 90.0, 0.8),
                                         cube(13, 10, 10, 1, 80.0, 0.7)};
  const auto kept = dropClaimedCandidates(c, kGrid, CandidateOrder::Probability);
  ASSERT_EQ(kept.size(), 2U);
  EXPECT_DOUBLE_EQ(kept[0].probability, 0.9);
  EXPECT_DOUBLE_EQ(kept[1].probability, 0.8);

  // A blob centred outside the first's region (x 2) whose region runs into it: 27 of its 28
  // voxels claimed, dropped although its centre is free; with 13 of 28 it stays.
  CandidateFeatures mostly = cube(8, 10, 10, 1, 90.0, 0.8);
  mostly.blob.center_lps = kGrid.indexToLps(Index3{2, 10, 10});
  mostly.voxels.push_back(2 + 20 * (10 + 20 * 10));
  EXPECT_EQ(dropClaimedCandidates({c[0], mostly}, kGrid, CandidateOrder::Probability).size(), 1U);
  CandidateFeatures touching = mostly;
  touching.voxels.resize(13);  // x 7..9 of the first rows: all claimed, with 15 free voxels
  for (std::int64_t y = 0; y < 15; ++y) {
    touching.voxels.push_back(1 + 20 * (y + 20 * 2));
  }
  ASSERT_EQ(touching.voxels.size(), 28U);
  EXPECT_EQ(dropClaimedCandidates({c[0], touching}, kGrid, CandidateOrder::Probability).size(), 2U);
}

TEST(CandidateOverlap, EqualProbabilitiesFallBackToTheResponseAndNothingIsLost) {
  // No model: every probability 0, so the order is the response's; separate candidates all stay.
  std::vector<CandidateFeatures> c{cube(4, 4, 4, 1, 10.0, 0.0), cube(15, 15, 15, 1, 30.0, 0.0),
                                   cube(4, 15, 4, 1, 20.0, 0.0)};
  const auto kept = dropClaimedCandidates(c, kGrid, CandidateOrder::Probability);
  ASSERT_EQ(kept.size(), 3U);
  EXPECT_DOUBLE_EQ(kept[0].blob.response, 30.0);
  EXPECT_DOUBLE_EQ(kept[1].blob.response, 20.0);
  EXPECT_DOUBLE_EQ(kept[2].blob.response, 10.0);
  EXPECT_TRUE(dropClaimedCandidates({}, kGrid, CandidateOrder::Response).empty());
}

}  // namespace
}  // namespace idv::detection
