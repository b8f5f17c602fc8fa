// What a blob candidate looks like in the CT: a region grown from its centre at half the
// contrast between the candidate's core (median HU within 0.6 r) and the local lung
// background (median HU of lung voxels in a shell 1.5 r .. 2.5 r), kept inside the lung mask
// and within 1.5 r + 1 voxel of the centre. From it: volume (mm^3), equivalent-sphere
// diameter (mm), mean HU, solid fraction (voxels above -300 HU), sphericity (square root of
// the smallest over the largest eigenvalue of the region's second moments) and the fraction
// of the region at the cap (leakage along a vessel or the pleura) with the number of separate
// exits through the cap, and the radius of the largest ball inside the region (mm).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/detection/BlobCandidates.h"

namespace idv::detection {

/// A region fits its growth cap when fewer than this share of its voxels lie at the cap; one with
/// more leaks (its reported centre is then the blob's).
inline constexpr double kSegmentationLeak = 0.05;
/// A background shell (median HU of the lung-mask voxels around a region) denser than this is
/// not aerated lung.
inline constexpr double kAeratedLungMaxHu = -500.0;

struct CandidateFeatures {
  BlobCandidate blob;
  Vec3 center_lps{};  ///< centroid of the region; the blob centre when the region is empty or leaks
  Vec3 centroid_lps{};  ///< centroid of the region whether it leaks or not (empty: the blob centre)
  double background_hu = 0.0;
  double core_hu = 0.0;
  double threshold_hu = 0.0;
  double volume_mm3 = 0.0;
  double diameter_mm = 0.0;        ///< equivalent sphere of the region
  double scale_diameter_mm = 0.0;  ///< 2 sqrt(3) sigma
  double mean_hu = 0.0;
  double solid_fraction = 0.0;
  double sphericity = 0.0;
  double leak_fraction = 0.0;
  int exits = 0;  ///< groups of region voxels at the cap (vessels the region runs into)
  /// Largest distance (mm) from a region voxel to the region's border: the radius of the
  /// biggest ball inside it. Vessels running out of a nodule barely change it; a region that is
  /// only vessel has the vessel's radius.
  double inscribed_radius_mm = 0.0;
  double vesselness = 0.0;  ///< z_line / (z_line + z_dot) at the centre, in [0, 1]
  BodySide side = BodySide::Unknown;
  FindingType type = FindingType::Unknown;
  double probability = 0.0;
  std::vector<std::int64_t> voxels;  ///< offsets of the region in the CT's grid
};

/// Measures one candidate. `lungs` is the lung mask on the CT's grid. `threshold_hu`, when
/// given, replaces the half-contrast threshold of the region growing (NoduleMeasurements grows
/// a part-solid nodule's ground-glass component with it).
CandidateFeatures measureCandidate(const CtVolume& ct, const LabelVolume& lungs,
                                   const BlobCandidate& blob,
                                   std::optional<double> threshold_hu = std::nullopt);

/// Solid / part-solid / ground-glass from the solid fraction.
FindingType classifyNodule(double solid_fraction);

}  // namespace idv::detection
