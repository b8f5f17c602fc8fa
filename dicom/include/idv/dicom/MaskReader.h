// Tumour and nodule masks that arrive as DICOM, placed on the grid of the series they refer to
// (LPS mm):
// - DICOM SEG (binary, or fractional thresholded at half its maximum): every frame is placed
//   by its own PlanePositionSequence (frames may be stored in any order) and assigned to its
//   ReferencedSegmentNumber; segment labels and recommended colours are kept.
// - RTSTRUCT: each ROI's CLOSED_PLANAR contours are rasterised on the slice they lie on, with
//   the even-odd rule (inner contours are holes), voxel centres inside count.
// Label ids are the segment numbers / the ROIs in file order (1..N).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/dicom/Scanner.h"

namespace idv::dicom {

struct LoadedMask {
  std::string modality;  ///< SEG | RTSTRUCT
  LabelVolume labels;
  std::vector<std::string> referenced_series_uids;
  std::vector<std::string> warnings;
};

/// Throws InputError naming the file: not a SEG, undecodable pixels, a frame off the grid,
/// orientation or spacing other than the grid's, or (when `expected_series_uid` is given) a
/// SEG that does not reference that series.
LoadedMask readSegmentation(const std::filesystem::path& file, const Geometry& grid,
                            const std::string& expected_series_uid = "");

/// Throws InputError naming the file: not an RTSTRUCT, no ROI, contours off the grid, or a
/// reference to another series when `expected_series_uid` is given.
LoadedMask readRtStruct(const std::filesystem::path& file, const Geometry& grid,
                        const std::string& expected_series_uid = "");

/// The first SEG or RTSTRUCT of `scan` that references one of `series_uids` and fits `grid`
/// (a tumour delivered with the study). Masks that reference another series are skipped;
/// unreadable ones add a warning naming the file. Empty when there is none.
std::optional<LoadedMask> findMaskFor(const ScanResult& scan, const Geometry& grid,
                                      const std::vector<std::string>& series_uids,
                                      std::vector<std::string>& warnings);

}  // namespace idv::dicom
