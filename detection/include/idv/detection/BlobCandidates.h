// Blob candidates from the scale space: local maxima of each scale's response (26 neighbours,
// above a threshold), then merged across scales by the scale of the response: the strongest
// maximum wins, and weaker maxima closer than the larger of the two radii (r = sqrt(3) sigma)
// are folded into it (a 30 mm nodule gives several maxima at small scales). The winner's scale
// is refined by a parabola through its neighbouring scales' responses (log sigma).
// Positions in LPS mm, responses in HU.
#pragma once

#include <cstddef>
#include <vector>

#include "idv/detection/HessianScaleSpace.h"
#include "idv/detection/SymmetricEigen.h"

namespace idv::detection {

struct BlobMaximum {
  Vec3 center_lps{};
  int scale = 0;
  double response = 0.0;  ///< HU
  Eigenvalues3 eigen;     ///< of the Hessian at the maximum (HU/mm^2)
};

struct BlobCandidate {
  Vec3 center_lps{};
  int scale = 0;          ///< index of the strongest scale
  double sigma_mm = 0.0;  ///< refined between the neighbouring scales
  double response = 0.0;  ///< HU
  Eigenvalues3 eigen;
  std::vector<double> scale_response;  ///< best response folded in per scale (0: none)
};

/// Local maxima of one level's response above `threshold` HU; at most `max_count`, strongest
/// first. `grid` maps level indices to LPS (the crop's geometry subsampled by the factor).
std::vector<BlobMaximum> localMaxima(const ScaleLevel& level, int scale, double threshold,
                                     std::size_t max_count);

/// Merges maxima of all scales (see above); strongest first, at most `max_count`.
std::vector<BlobCandidate> mergeAcrossScales(std::vector<BlobMaximum> maxima,
                                             const std::vector<double>& sigmas_mm,
                                             std::size_t max_count);

}  // namespace idv::detection
