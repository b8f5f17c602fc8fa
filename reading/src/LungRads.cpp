#include "idv/reading/LungRads.h"

#include <cmath>

namespace idv::reading {
namespace {

int rank(LungRadsCategory c) {
  return static_cast<int>(c);
}

}  // namespace

std::string_view toString(LungRadsCategory c) {
  switch (c) {
    case LungRadsCategory::Cat1:
      return "1";
    case LungRadsCategory::Cat2:
      return "2";
    case LungRadsCategory::Cat3:
      return "3";
    case LungRadsCategory::Cat4A:
      return "4A";
    case LungRadsCategory::Cat4B:
      return "4B";
  }
  return "1";
}

double roundedMeanDiameter(const Diameter& long_axis, const Diameter& short_axis) {
  if (!(long_axis.length_mm > 0.0)) {
    return 0.0;
  }
  const double mean = 0.5 * (long_axis.length_mm + std::max(0.0, short_axis.length_mm));
  return std::round(mean * 10.0) / 10.0;
}

NoduleCategory categorize(const Finding& f) {
  NoduleCategory n;
  n.finding_id = f.id;
  n.mean_diameter_mm = roundedMeanDiameter(f.long_axis, f.short_axis);
  if (n.mean_diameter_mm <= 0.0) {
    // Not measured on a slice: the segmentation's equivalent diameter stands in.
    n.mean_diameter_mm = std::round(f.diameter_mm * 10.0) / 10.0;
  }
  const double d = n.mean_diameter_mm;
  using C = LungRadsCategory;
  switch (f.type) {
    case FindingType::GroundGlass:
      n.category = d < 30.0 ? C::Cat2 : C::Cat3;
      n.reason = d < 30.0 ? "non-solid < 30 mm" : "non-solid >= 30 mm";
      break;
    case FindingType::PartSolid: {
      n.solid_mean_diameter_mm = roundedMeanDiameter(f.solid_long_axis, f.solid_short_axis);
      const double s = n.solid_mean_diameter_mm;
      if (d < 6.0) {
        n.category = C::Cat2;
        n.reason = "part-solid < 6 mm total";
      } else if (s < 6.0) {
        n.category = C::Cat3;
        n.reason = "part-solid >= 6 mm total, solid component < 6 mm";
      } else if (s < 8.0) {
        n.category = C::Cat4A;
        n.reason = "part-solid, solid component >= 6 and < 8 mm";
      } else {
        n.category = C::Cat4B;
        n.reason = "part-solid, solid component >= 8 mm";
      }
      break;
    }
    default:
      if (d < 6.0) {
        n.category = C::Cat2;
        n.reason = "solid < 6 mm";
      } else if (d < 8.0) {
        n.category = C::Cat3;
        n.reason = "solid >= 6 and < 8 mm";
      } else if (d < 15.0) {
        n.category = C::Cat4A;
        n.reason = "solid >= 8 and < 15 mm";
      } else {
        n.category = C::Cat4B;
        n.reason = "solid >= 15 mm";
      }
      break;
  }
  return n;
}

LungRadsSuggestion suggestLungRads(const std::vector<Finding>& nodules) {
  LungRadsSuggestion s;
  for (const Finding& f : nodules) {
    s.nodules.push_back(categorize(f));
    if (rank(s.nodules.back().category) > rank(s.category)) {
      s.category = s.nodules.back().category;
    }
  }
  switch (s.category) {
    case LungRadsCategory::Cat1:
    case LungRadsCategory::Cat2:
      s.management = "continue annual screening with LDCT in 12 months";
      break;
    case LungRadsCategory::Cat3:
      s.management = "6-month LDCT";
      break;
    case LungRadsCategory::Cat4A:
      s.management = "3-month LDCT; PET/CT may be considered if there is a >= 8 mm solid component";
      break;
    case LungRadsCategory::Cat4B:
      s.management =
          "diagnostic chest CT with or without contrast; PET/CT may be considered if there is a "
          ">= 8 mm solid component; tissue sampling; and/or referral for further clinical "
          "evaluation";
      break;
  }
  return s;
}

}  // namespace idv::reading
