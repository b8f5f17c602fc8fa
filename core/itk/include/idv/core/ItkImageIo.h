// Volume files for research tools, through ITK IO: NRRD (.nrrd, .nhdr), NIfTI (.nii, .nii.gz)
// and MetaImage (.mha, .mhd). ITK converts NIfTI's RAS to our LPS. Writes are atomic (a
// temporary next to the target, renamed when complete).
#pragma once

#include <cstdint>
#include <filesystem>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"

namespace idv {

/// True for the extensions above.
bool isVolumeFile(const std::filesystem::path& file);

/// Writes `v` (int16, uint16 or float) with its geometry; throws InputError naming the file.
template <typename T>
void writeVolumeFile(const Volume<T>& v, const std::filesystem::path& file);

/// Reads a scalar volume as float; throws InputError naming the file.
Volume<float> readVolumeFile(const std::filesystem::path& file);

/// Reads a label volume (integral values 0..65535; names "label N"); throws InputError for
/// non-integral or negative values.
LabelVolume readLabelFile(const std::filesystem::path& file);

}  // namespace idv
