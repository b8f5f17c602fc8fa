// Importance from detection (thesis Sec. 6.1): every finding of at least `min_probability`
// becomes a focus object whose importance grows linearly with its probability, and the context
// is split into bands by the distance (mm) to the nearest finding's surface, each band less
// important than the one inside it, so structures close to a suspicious region stay dense while
// distant ones are cut away or made sparse first. Produces the scene's label volume (findings
// 1..N, bands kBandLabel0 + b) and the objects that read it.
#pragma once

#include <memory>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/core/LabelVolume.h"
#include "idv/importance/Scene.h"

namespace idv::importance {

struct FindingImportanceParams {
  double focus_min = 1.0;  ///< importance of a finding with probability min_probability ...
  double focus_max = 4.0;  ///< ... and with probability 1 (linear in between)
  double min_probability = 0.25;
  std::vector<double> band_mm{10.0, 30.0};              ///< outer edges of the near bands
  std::vector<double> band_importance{0.5, 0.25, 0.1};  ///< one per band, then the rest
  TransferFunction focus_tf;
  TransferFunction context_tf;
  bool shaded = false;
};

inline constexpr std::uint16_t kBandLabel0 = 1000;

struct FindingObjects {
  std::shared_ptr<const LabelVolume> labels;
  std::vector<SceneObject> objects;  ///< findings first (most probable first), then the bands
  std::vector<Finding> used;         ///< the findings that became objects, label = index + 1
};

/// `regions` (optional, same grid): the findings' own voxels (label = finding label); without
/// it a finding is its sphere (centre, diameter). Throws InputError for inconsistent params.
FindingObjects importanceFromFindings(const std::vector<Finding>& findings, const Geometry& grid,
                                      const FindingImportanceParams& params,
                                      const LabelVolume* regions = nullptr);

/// A finding's label in the 3D view: "F01  12.4 mm  p 0.97" (the long axis; without one the
/// equivalent-sphere diameter, "~").
std::string findingAnnotation(const Finding& f, const std::string& name);

/// Importance of a finding of probability p (0 below min_probability).
double findingImportance(double probability, const FindingImportanceParams& params);

}  // namespace idv::importance
