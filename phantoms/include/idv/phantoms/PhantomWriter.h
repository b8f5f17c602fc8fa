// Writes phantoms as a PACS export would deliver them: real DICOM series through DCMTK, the
// ground-truth masks as DICOM SEG referencing their series, and truth.json. The folder is
// built under a temporary name and renamed into place at the end (never half-written).
//
// Thorax:  DIR/CT/IM0001.dcm...,            DIR/SEG/nodules.dcm, DIR/truth.json
// Breast:  DIR/MR/phase-1/IM0001.dcm..., one series per phase (TemporalPositionIdentifier,
//          NumberOfTemporalPositions, AcquisitionTime), DIR/SEG/tumours.dcm (refers to phase 1),
//          truth.json
#pragma once

#include <filesystem>
#include <vector>

#include "idv/dicom/SeriesMetadata.h"
#include "idv/phantoms/BreastPhantom.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::phantoms {

struct WrittenPhantom {
  std::filesystem::path dir;
  std::vector<dicom::WrittenSeries> series;
  std::filesystem::path seg;
  std::filesystem::path truth;
};

/// Throws InputError when `dir` exists and is not empty, or when writing fails.
WrittenPhantom writeThorax(const ThoraxPhantom& p, const std::filesystem::path& dir);
WrittenPhantom writeBreastDce(const BreastPhantom& p, const std::filesystem::path& dir);

}  // namespace idv::phantoms
