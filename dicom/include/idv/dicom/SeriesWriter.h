// Writes a volume as a classic single-frame DICOM series through DCMTK: CT Image Storage (HU
// stored unsigned with RescaleIntercept -1024) or MR Image Storage, one file per slice, with
// ImagePositionPatient / ImageOrientationPatient (LPS mm) taken from the volume's geometry.
// Files are staged under a temporary name and renamed into `dir` only when all are written,
// so a failure never leaves a partial series behind.
#pragma once

#include <filesystem>

#include "idv/core/Volume.h"
#include "idv/dicom/SeriesMetadata.h"

namespace idv::dicom {

/// CT in HU; values are clamped to the storable range [-1024, 3071].
WrittenSeries writeCtSeries(const CtVolume& hu, SeriesMetadata meta,
                            const std::filesystem::path& dir);

/// MR in scanner units (16-bit unsigned).
WrittenSeries writeMrSeries(const MrVolume& mr, SeriesMetadata meta,
                            const std::filesystem::path& dir);

}  // namespace idv::dicom
