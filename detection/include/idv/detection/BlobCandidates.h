// Blob candidates from the scale space: local maxima of each scale's response (26 neighbours,
// above a threshold), then merged across scales: the strongest maximum wins, and weaker maxima
// within its radius (r = sqrt(3) sigma of the winner's scale) are folded into it (a 30 mm
// nodule gives several maxima at small scales near its surface). A weak large blob around a
// strong small one (a ground-glass nodule with a vessel through it) stays a candidate of its
// own. The winner's scale is refined by a parabola through its neighbouring scales' responses
// (log sigma). Maxima of the sub-solid path (a windowed image, see NoduleDetector.h) are merged
// in the same pass but capped separately, so the many strong maxima of the plain image never
// crowd them out.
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
  bool subsolid = false;  ///< from the sub-solid path's windowed image
};

struct BlobCandidate {
  Vec3 center_lps{};
  int scale = 0;          ///< index of the strongest scale
  double sigma_mm = 0.0;  ///< refined between the neighbouring scales
  double response = 0.0;  ///< HU
  Eigenvalues3 eigen;
  std::vector<double> scale_response;  ///< best response of its own path per scale (0: none)
  bool subsolid = false;               ///< found by the sub-solid path
};

/// Local maxima of one level's response above `threshold` HU; at most `max_count`, strongest
/// first. `grid` maps level indices to LPS (the crop's geometry subsampled by the factor).
std::vector<BlobMaximum> localMaxima(const ScaleLevel& level, int scale, double threshold,
                                     std::size_t max_count);

/// The same maxima from a smoothedLevel, its response computed three slices at a time
/// (ResponseSlices) instead of stored: a level of a 512 x 512 x 261 chest holds a few planes
/// instead of its 120 MB response volume.
std::vector<BlobMaximum> levelMaxima(const ScaleLevel& level, const Volume<std::uint8_t>& mask,
                                     int scale, double threshold, std::size_t max_count);

/// Merges maxima of all scales (see above); strongest first, at most `max_count` of each path.
std::vector<BlobCandidate> mergeAcrossScales(std::vector<BlobMaximum> maxima,
                                             const std::vector<double>& sigmas_mm,
                                             std::size_t max_count);

}  // namespace idv::detection
