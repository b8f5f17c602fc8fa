// Lung nodule detection on a chest CT (HU, LPS mm): lung mask -> crop to the lungs' bounding
// box -> multi-scale Hessian blob response, on the HU image and (the sub-solid path) on the
// lungs alone in a ground-glass window -> candidates merged across scales -> features ->
// probability from the calibrated model -> findings (sorted by probability, highest first),
// a probability volume and a label volume of the findings' regions. Progress is reported and
// the job can be cancelled (idv::Cancelled) through the delegate.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/core/LabelVolume.h"
#include "idv/core/Progress.h"
#include "idv/core/Volume.h"
#include "idv/detection/CandidateFeatures.h"
#include "idv/detection/HessianScaleSpace.h"
#include "idv/detection/LungMask.h"
#include "idv/detection/NoduleModel.h"

namespace idv::detection {

/// The sub-solid path. Ground-glass and part-solid nodules (-750..-300 HU in -850 HU lung) are
/// weak against vessels, and at the large scales they need the chest wall's +40 HU, spread into
/// the lung by the smoothing, buries them. A second scale space on the lungs alone (outside
/// them: the window's low end), HU clamped to a window, finds them; its candidates carry
/// `subsolid` (a model feature). Its large scales run subsampled (see HessianScaleSpace.h).
struct SubsolidOptions {
  bool enabled = true;
  double window_low_hu = -900.0;
  double window_high_hu = -300.0;
  double min_sigma_mm = 1.7;         ///< scales below are not searched (r = 3 mm)
  double min_level_sigma_vox = 1.5;  ///< subsampling of its levels; 0: native resolution
  /// It seeks ground glass in aerated lung: a candidate of it whose background shell (the lung
  /// voxels around it) has a median above this is no ground-glass nodule but lung mask reaching
  /// into denser tissue, and gets probability 0. (On LIDC-IDRI-0002 under a lung mask of 2.5 mm
  /// blocks such a candidate, background -367 HU, came first at p 0.78; the test phantoms'
  /// FROC is the same with and without the rule.)
  double max_background_hu = kAeratedLungMaxHu;
};

struct DetectionOptions {
  LungMaskOptions lung;
  ScaleSpaceOptions scales;
  SubsolidOptions subsolid;
  double crop_margin_mm = 10.0;  ///< around the lungs' bounding box
  /// The candidate search (scale spaces, maxima) runs on slices at least this thick: thinner
  /// ones are combined (a tent filter, as a thick-slice reconstruction) to it, so a 0.625 mm
  /// scan costs what a 1.25 mm one does; candidates are still measured on the CT's own grid.
  /// 0: the native slices. Measured on LIDC-IDRI-0002 (1.25 mm): a 2 mm search takes 19.0
  /// instead of 27.3 s but its ground-glass nodule drops from p 0.78 to 0.31 and measures 21.4
  /// instead of 29.3 mm, so the default leaves 1.25 mm scans as they are.
  double working_slice_mm = 1.25;
  double min_response_hu = 8.0;  ///< local maxima below are not candidates
  std::size_t max_maxima_per_scale = 4000;
  std::size_t max_candidates = 300;  ///< strongest merged candidates that are measured
  double report_probability = 0.25;  ///< findings list: candidates at least this probable
  std::size_t max_findings = 50;
  std::optional<NoduleModel> model;  ///< without one, probabilities stay 0 and no findings
  bool probability_volume = true;
};

struct StageTime {
  std::string name;
  double ms = 0.0;
};

struct DetectionResult {
  LungMask lungs;
  std::vector<double> sigmas_mm;              ///< the scales used (after clamping)
  std::vector<CandidateFeatures> candidates;  ///< every measured candidate, most probable first
  std::vector<Finding> findings;              ///< the report: ids F01.., labels 1.. in `regions`
  FloatVolume probability;                    ///< CT grid, [0, 1]; empty unless asked
  LabelVolume regions;                        ///< CT grid, label n = findings[n - 1]
  std::vector<StageTime> stages;
  std::vector<std::string> warnings;
  /// The grid the candidates were searched on: the lungs' box, its slices the CT's or those of
  /// DetectionOptions::working_slice_mm where the CT's are thinner (empty without lungs).
  Geometry search_grid;
};

/// Throws InputError for unusable options, Cancelled when the delegate cancels.
DetectionResult detectNodules(const CtVolume& ct, const DetectionOptions& options = {},
                              ProgressDelegate* progress = nullptr);

}  // namespace idv::detection
