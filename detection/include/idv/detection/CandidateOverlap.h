// One candidate per structure: a large nodule shows several maxima (at small scales near its
// surface; on both paths for a part-solid nodule: its solid core on the HU image, the whole
// nodule in the ground-glass window), and each grows a region of its own. Candidates are
// visited by blob response, strongest first; one is dropped when its blob centre, or most of its
// region, lies in a region already kept -- unless the kept region holding its centre is a small
// part of it (at most 1 / kTakeOverGrowth of its voxels, nine tenths inside it) and less
// probable: then it replaces that one (the whole part-solid nodule over its solid core), and is
// still dropped if the other kept regions hold most of it. Two readings of about the same region
// keep the stronger blob's. Regions are offsets in the CT's grid.
#pragma once

#include <cstddef>
#include <vector>

#include "idv/core/Geometry.h"
#include "idv/detection/CandidateFeatures.h"

namespace idv::detection {

/// How much larger (in voxels) a region must be than a kept one to replace it.
inline constexpr std::size_t kTakeOverGrowth = 2;

/// Keeps the candidates no other one claims, strongest blob response first; `g` is the CT's
/// grid. Without a model (every probability 0) nothing replaces anything.
std::vector<CandidateFeatures> dropClaimedCandidates(std::vector<CandidateFeatures> candidates,
                                                     const Geometry& g);

}  // namespace idv::detection
