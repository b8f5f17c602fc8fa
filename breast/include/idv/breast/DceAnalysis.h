// The breast DCE-MRI reading a surgeon plans from, as one call: phases motion-corrected to the
// pre-contrast one (switchable; skipped with a warning for a study of fewer than 8 voxels along
// an axis), the tumour mask split into lesions, and per lesion its
// measurements (LesionMeasures.h) and its kinetic curve (mean signal over the lesion per phase,
// relative enhancement, BI-RADS type: Kinetics.h). lesionsJson() is the lesions.json of
// `idv dce` and the workstation's export.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "idv/breast/BreastAnatomy.h"
#include "idv/breast/DceSeries.h"
#include "idv/breast/Kinetics.h"
#include "idv/breast/LesionMeasures.h"
#include "idv/breast/Lesions.h"
#include "idv/breast/MotionCorrection.h"
#include "idv/core/Progress.h"

namespace idv::breast {

struct DceOptions {
  bool motion_correction = true;
  MotionOptions motion;
  double min_lesion_mm3 = 20.0;
  KineticRules rules;
};

struct LesionCurve {
  std::vector<double> signal;    ///< mean over the lesion, per phase (scanner units)
  std::vector<double> relative;  ///< (S - S0) / S0
  std::optional<KineticAssessment> kinetics;
};

struct LesionReport {
  Lesion lesion;  ///< id, name, mask label (voxels in DceAnalysis::lesions)
  LesionMeasures measures;
  LesionCurve curve;
};

struct DceAnalysis {
  DceSeries dce;  ///< motion-corrected when asked, else the input's phases
  std::vector<PhaseAlignment> motion;
  BreastAnatomy anatomy;
  LabelVolume lesion_labels;          ///< one label per lesion
  std::vector<LesionReport> lesions;  ///< largest first
  std::vector<std::string> warnings;
};

/// Mean signal over `voxels` per phase, with its kinetics.
LesionCurve curveOver(const DceSeries& dce, const std::vector<std::int64_t>& voxels,
                      const KineticRules& rules = {});

/// `mask`: the tumour mask on the study's grid (null: no lesions, a warning). Throws InputError
/// for an invalid study or a mask on another grid.
DceAnalysis analyseDce(const DceSeries& dce, const LabelVolume* mask,
                       const DceOptions& options = {}, ProgressDelegate* progress = nullptr);

/// A reader's nipple mark (BreastAnatomy.h markNipple) and every lesion measured again against
/// it; returns the side marked. Throws InputError as markNipple does, leaving `analysis` as it was.
BodySide markNipple(DceAnalysis& analysis, const Vec3& point);

nlohmann::json lesionsJson(const DceAnalysis& analysis);

}  // namespace idv::breast
