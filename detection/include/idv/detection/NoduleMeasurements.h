// The measurements a radiologist reports for a lung nodule (Fleischner 2017, Lung-RADS v2022),
// from its segmentation -- the detector's region grown at half the core-to-lung contrast
// (CandidateFeatures.h), or one grown from a reader's click (segmentNoduleAt): long and short
// axis on the axial slice of largest extent (RegionAxes.h; LPS mm endpoints), their mean,
// volume (mm^3), for part-solid nodules the long axis and volume of the solid component (voxels
// above -300 HU), and the attachment: juxta-pleural when more than 10% of the region's surface
// voxels touch the lung mask's border (pleura, fissure, mediastinum), juxta-vascular when the
// region runs out of its growth cap along a vessel (CandidateFeatures::exits > 0), else isolated.
#pragma once

#include <limits>

#include <cstdint>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/detection/CandidateFeatures.h"

namespace idv::detection {

struct NoduleMeasurements {
  PlanarAxes axes;
  PlanarAxes solid_axes;  ///< empty unless the nodule is part-solid
  double volume_mm3 = 0.0;
  double solid_volume_mm3 = 0.0;
  double pleural_contact = 0.0;  ///< fraction of surface voxels at the lung mask's border
  Attachment attachment = Attachment::Unknown;
  /// The candidate's type, or PartSolid when a ground-glass rim was found around a solid core.
  FindingType type = FindingType::Unknown;
  /// The region measured (CT grid offsets): the candidate's, or the whole part-solid nodule.
  std::vector<std::int64_t> voxels;
};

/// Measures the candidate's region on `ct` (HU) with the lung mask `lungs` on the same grid.
/// A candidate with a solid core (above -300 HU) is grown once more at half the contrast of
/// ground glass (-600 HU) to its lung background, in caps up to 2.25 times the core's: a region
/// at least 3 mm wider in equivalent diameter that does not leak and whose mean is ground glass
/// (-750 HU or denser) is a part-solid nodule, measured whole, its solid component apart.
/// Attachment: juxta-pleural when over a tenth of its surface touches the lung mask's border;
/// juxta-vascular when the region runs out through its cap and still does in a cap 1.5x wider
/// (a vessel continues; a lobe that reached the cap does not); isolated otherwise.
NoduleMeasurements measureNodule(const CtVolume& ct, const LabelVolume& lungs,
                                 const CandidateFeatures& candidate);

/// Writes the measurements into `f`: long, short and solid long axis, volumes (and the
/// equivalent-sphere diameter of the region measured), attachment and type.
void applyMeasurements(const NoduleMeasurements& m, Finding& f);

/// A nodule segmented from a point inside it (a reader's click, a reference centre): the
/// candidate region of measureCandidate for growth radii of 2 to 30 mm: the smallest whose region
/// no longer reaches its cap (under 5% of its voxels there), or, for a nodule a vessel or wall
/// runs out of, the last before a larger cap adds less than 60% (the nodule fits; what still
/// grows is the vessel). A cap is passed over when its background shell is not aerated lung
/// (median above -500 HU: the shell lies inside the nodule) or its core is not 100 HU above the
/// shell (plain lung). The point must lie in the lung mask; no voxels otherwise, nor when no cap
/// qualifies. Caps beyond `max_radius_mm` are not tried (a known nodule's size bounds its
/// segmentation).
CandidateFeatures segmentNoduleAt(const CtVolume& ct, const LabelVolume& lungs,
                                  const Vec3& point_lps,
                                  double max_radius_mm = std::numeric_limits<double>::infinity());

/// A nodule a reader marked by a click at `point_lps` (LPS mm): segmented from the point
/// (segmentNoduleAt), measured (measureNodule), with the point as its centre (segmenting from it
/// again gives the same region) and no probability (the detector did not propose it).
struct MarkedNodule {
  Finding finding;                   ///< id and label unset
  std::vector<std::int64_t> voxels;  ///< the region measured (CT grid offsets)
};

/// Throws InputError when the point is outside the lung mask or nothing nodule-like grows from
/// it (a click on the chest wall, in air, on the mediastinum).
MarkedNodule measureMarkedNodule(const CtVolume& ct, const LabelVolume& lungs,
                                 const Vec3& point_lps);

}  // namespace idv::detection
