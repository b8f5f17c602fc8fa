// What `idv detect` and `idv batch` ask of a loaded series before detection: a CT in HU.
#pragma once

#include <string>

#include "idv/dicom/SeriesLoader.h"

namespace idv::cli {

/// InputError naming `path` and what the series is when it is not a CT with HU voxels.
void requireCtInHu(const dicom::LoadedSeries& series, const std::string& path);

}  // namespace idv::cli
