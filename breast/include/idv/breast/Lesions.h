// The lesions of a breast tumour mask: each label of the mask, split into its connected parts
// (26-connected) when it holds several, so two tumours drawn with one label are two lesions.
// Parts smaller than `min_volume_mm3` are dropped with a warning (20 mm^3 by default, a sphere
// of 3.4 mm: below the 5 mm a BI-RADS "focus" is, the stray voxels of a drawn or thresholded
// mask). Lesions are numbered 1..N, largest first.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "idv/core/LabelVolume.h"

namespace idv::breast {

struct Lesion {
  std::uint16_t id = 0;              ///< its label in LesionSet::labels
  std::uint16_t mask_label = 0;      ///< the mask label it is part of
  std::string name;                  ///< the mask label's name, "part k" added when split
  std::vector<std::int64_t> voxels;  ///< offsets into the grid, ascending
};

struct LesionSet {
  LabelVolume labels;  ///< the mask's grid, one label per lesion
  std::vector<Lesion> lesions;
  std::vector<std::string> warnings;
};

LesionSet splitLesions(const LabelVolume& mask, double min_volume_mm3 = 20.0);

}  // namespace idv::breast
