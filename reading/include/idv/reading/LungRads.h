// A suggested Lung-RADS v2022 category for a baseline screening CT, from the reported nodules'
// types and sizes alone: mean diameter = (long + short axis) / 2 in mm, rounded to one decimal
// as Lung-RADS asks; for part-solid nodules the solid component's mean diameter. It is a
// suggestion: calcification, fat, perifissural and endobronchial nodules, category 4X features
// and comparison with prior scans are the radiologist's call and are not modelled.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "idv/core/Finding.h"

namespace idv::reading {

enum class LungRadsCategory { Cat1, Cat2, Cat3, Cat4A, Cat4B };

/// "1", "2", "3", "4A", "4B".
std::string_view toString(LungRadsCategory c);

struct NoduleCategory {
  std::string finding_id;
  LungRadsCategory category = LungRadsCategory::Cat1;
  double mean_diameter_mm = 0.0;        ///< rounded to 0.1 mm
  double solid_mean_diameter_mm = 0.0;  ///< part-solid: the solid component's, rounded
  std::string reason;                   ///< the rule that applied, e.g. "solid >= 8 and < 15 mm"
};

struct LungRadsSuggestion {
  LungRadsCategory category = LungRadsCategory::Cat1;  ///< the most suspicious nodule's
  std::vector<NoduleCategory> nodules;
  std::string management;  ///< the category's management at baseline, as Lung-RADS words it
};

/// Mean diameter rounded to one decimal (mm); 0 for an unmeasured axis pair.
double roundedMeanDiameter(const Diameter& long_axis, const Diameter& short_axis);

/// One nodule at baseline. Nodules whose type is unknown or a tumour are treated as solid.
NoduleCategory categorize(const Finding& f);

/// The whole scan: category 1 when no nodule is reported.
LungRadsSuggestion suggestLungRads(const std::vector<Finding>& nodules);

}  // namespace idv::reading
