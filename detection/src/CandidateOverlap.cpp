#include "idv/detection/CandidateOverlap.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace idv::detection {

std::vector<CandidateFeatures> dropClaimedCandidates(std::vector<CandidateFeatures> candidates,
                                                     const Geometry& g) {
  std::vector<std::size_t> visit(candidates.size());
  std::iota(visit.begin(), visit.end(), std::size_t{0});
  std::stable_sort(visit.begin(), visit.end(), [&](std::size_t a, std::size_t b) {
    return candidates[a].blob.response > candidates[b].blob.response;
  });
  // Voxel -> the kept candidate (an index into `candidates`) whose region holds it.
  std::unordered_map<std::int64_t, std::size_t> owner;
  std::vector<bool> kept(candidates.size(), false);
  const auto claim = [&](std::size_t n) {
    kept[n] = true;
    for (const std::int64_t o : candidates[n].voxels) {
      owner.emplace(o, n);
    }
  };
  for (const std::size_t n : visit) {
    const CandidateFeatures& c = candidates[n];
    Index3 v;
    std::size_t centreOwner = candidates.size();
    if (g.nearestVoxel(g.lpsToIndex(c.blob.center_lps), v)) {
      const auto it = owner.find(v.i + g.size().x * (v.j + g.size().y * v.k));
      if (it != owner.end()) {
        centreOwner = it->second;
      }
    }
    // Claimed by the region that holds its centre: it takes over only when that region is a
    // small part of it, almost all inside it (a solid core inside its part-solid nodule), and
    // it is the more probable reading.
    std::size_t replaced = candidates.size();
    if (centreOwner != candidates.size()) {
      const CandidateFeatures& part = candidates[centreOwner];
      if (c.probability <= part.probability ||
          c.voxels.size() < kTakeOverGrowth * part.voxels.size()) {
        continue;  // most claimed candidates end here, before their region is looked at
      }
      const std::unordered_set<std::int64_t> region(c.voxels.begin(), c.voxels.end());
      const auto inside = static_cast<std::size_t>(
          std::count_if(part.voxels.begin(), part.voxels.end(),
                        [&](std::int64_t o) { return region.count(o) != 0; }));
      if (10 * inside < 9 * part.voxels.size()) {
        continue;
      }
      replaced = centreOwner;
    }
    // Most of its region held by the regions kept (but the one it replaces): dropped.
    std::size_t overlap = 0;
    for (const std::int64_t o : c.voxels) {
      const auto it = owner.find(o);
      overlap += it != owner.end() && it->second != replaced ? 1 : 0;
    }
    if (2 * overlap > c.voxels.size()) {
      continue;
    }
    if (replaced != candidates.size()) {
      kept[replaced] = false;
      for (const std::int64_t o : candidates[replaced].voxels) {
        const auto it = owner.find(o);
        if (it != owner.end() && it->second == replaced) {
          owner.erase(it);
        }
      }
    }
    claim(n);
  }
  std::vector<CandidateFeatures> out;
  for (const std::size_t n : visit) {
    if (kept[n]) {
      out.push_back(std::move(candidates[n]));
    }
  }
  return out;
}

}  // namespace idv::detection
