// One candidate per structure: a large nodule shows several maxima (at small scales near its
// surface, and once on each path for a part-solid nodule: its solid core on the HU image, the
// whole nodule in the ground-glass window), and each grows a region of its own. Candidates are
// visited best first -- the more probable when a model scored them, else the stronger blob
// response -- and one is dropped when its blob centre, or most of its region, lies in a region
// already kept. Regions are offsets in the CT's grid.
#pragma once

#include <vector>

#include "idv/core/Geometry.h"
#include "idv/detection/CandidateFeatures.h"

namespace idv::detection {

enum class CandidateOrder {
  Probability,  ///< the model's probability first, the blob response between equals
  Response,     ///< the blob response alone (no model: every probability is 0)
};

/// Keeps the candidates no better one claims, in visiting order; `g` is the CT's grid.
std::vector<CandidateFeatures> dropClaimedCandidates(std::vector<CandidateFeatures> candidates,
                                                     const Geometry& g, CandidateOrder order);

}  // namespace idv::detection
