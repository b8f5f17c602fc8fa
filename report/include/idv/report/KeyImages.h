// Key images of a report: the axial slice through a nodule (Lung window, its segmentation
// outlined, the long axis drawn in yellow and the short axis in cyan from their LPS endpoints),
// and the importance-driven 3D view with the reported nodules as focus. RGB8 PNG files.
#pragma once

#include <filesystem>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"

namespace idv::report {

/// The axial slice through the finding's long axis (or centre), 0.5 mm pixels around it
/// (a field of view of 4 long axes, at least 60 mm).
void writeAxialKeyImage(const CtVolume& ct, const LabelVolume& regions, const Finding& f,
                        const std::filesystem::path& png);

/// The importance-driven view from the front (conical cut-away to the findings; MImP), the
/// findings' regions as focus. `resources`: the folder of transfer-function presets.
void writeImportanceView(const CtVolume& ct, const LabelVolume& regions,
                         const std::vector<Finding>& findings,
                         const std::filesystem::path& resources, const std::filesystem::path& png);

}  // namespace idv::report
