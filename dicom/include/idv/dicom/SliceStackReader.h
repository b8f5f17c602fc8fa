// Reads the files of one single-frame DICOM series into a Volume through DCMTK.
//
// Sorting: slices are ordered by ImagePositionPatient projected on the slice normal
// (row x column of ImageOrientationPatient), never by file name or InstanceNumber.
// Checks: every slice must share Rows, Columns, PixelSpacing and ImageOrientationPatient;
// spacing along the normal is the median gap, and gaps that differ from it by more than 1%
// (or 0.01 mm) are reported as warnings with their positions.
// Values: the modality LUT (RescaleSlope / RescaleIntercept) is applied, signed and unsigned
// stored values and BitsStored are honoured; CT values are therefore HU.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "idv/core/Volume.h"

namespace idv::dicom {

template <typename T>
struct LoadedStack {
  Volume<T> volume;
  std::vector<std::string> warnings;
  std::vector<std::string> sorted_files;  ///< k = 0 first
  std::string series_uid;
  std::string modality;
};

/// Throws InputError naming the file and the problem.
template <typename T>
LoadedStack<T> readSliceStack(const std::vector<std::filesystem::path>& files);

/// All regular files below `dir` (sorted by path), for reading a folder that holds one series.
std::vector<std::filesystem::path> filesIn(const std::filesystem::path& dir);

}  // namespace idv::dicom
