#include "idv/detection/CandidateOverlap.h"

#include <algorithm>
#include <numeric>
#include <unordered_set>

namespace idv::detection {

std::vector<CandidateFeatures> dropClaimedCandidates(std::vector<CandidateFeatures> candidates,
                                                     const Geometry& g, CandidateOrder order) {
  std::vector<std::size_t> visit(candidates.size());
  std::iota(visit.begin(), visit.end(), std::size_t{0});
  std::stable_sort(visit.begin(), visit.end(), [&](std::size_t a, std::size_t b) {
    const CandidateFeatures& ca = candidates[a];
    const CandidateFeatures& cb = candidates[b];
    if (order == CandidateOrder::Probability && ca.probability != cb.probability) {
      return ca.probability > cb.probability;
    }
    return ca.blob.response > cb.blob.response;
  });
  std::unordered_set<std::int64_t> claimed;
  std::vector<CandidateFeatures> kept;
  for (const std::size_t n : visit) {
    CandidateFeatures& c = candidates[n];
    Index3 v;
    const bool centreClaimed = g.nearestVoxel(g.lpsToIndex(c.blob.center_lps), v) &&
                               claimed.count(v.i + g.size().x * (v.j + g.size().y * v.k)) != 0;
    std::size_t overlap = 0;
    for (const std::int64_t o : c.voxels) {
      overlap += claimed.count(o);
    }
    if (centreClaimed || 2 * overlap > c.voxels.size()) {
      continue;
    }
    claimed.insert(c.voxels.begin(), c.voxels.end());
    kept.push_back(std::move(c));
  }
  return kept;
}

}  // namespace idv::detection
