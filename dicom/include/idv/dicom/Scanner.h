// Discovery of DICOM data as PACS exports deliver it: a folder tree (files with or without
// extension, nested folders; non-DICOM files skipped and counted) or a DICOMDIR (its records
// name the files). Headers only are read (up to PixelData), on two threads. The result is
// patients -> studies -> series; within a series, images are grouped into stacks by Rows,
// Columns, PixelSpacing, ImageOrientationPatient and NumberOfFrames (never mixed), and
// localizers (ImageType LOCALIZER, or single images orthogonal to the series' main stack)
// are listed apart. Images that are not slices of a volume are listed apart as "other images"
// and never make a series fail: secondary captures without a place in space, screen saves and
// dose screens (ImageType SCREEN SAVE, DOSE INFO, DOSE REPORT), images without
// ImagePositionPatient, and stacks whose images all share one position that no temporal
// attribute tells apart (an exam summary). A file that cannot be read is skipped with a
// warning naming it. A DICOMDIR is followed through nested directory files
// (DicomdirReader.h); one that names no image falls back to scanning its folder, with a warning.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "idv/core/Progress.h"
#include "idv/dicom/ImageHeader.h"

namespace idv::dicom {

/// Images of one layout; for enhanced objects holding several frame types, one stack per type.
struct StackSpec {
  std::vector<std::size_t> images;  ///< indices into SeriesInfo::images
  std::string frame_type;           ///< empty: every frame of the images
};

/// An image of a series that is not a slice of a volume, and why (for `idv info` and errors).
struct OtherImage {
  ImageHeader header;
  std::string reason;
};

/// What names a series, for display and for the exports (SEG, SR) that reference it: the same
/// fields in the scan's listing (SeriesInfo) and in the loaded volume (LoadedSeries).
struct SeriesIdentity {
  std::string series_uid;
  std::string study_uid;
  std::string frame_of_reference_uid;
  std::string patient_id;
  std::string patient_name;
  std::string modality;
  std::string description;

  /// The identity an image's header carries.
  static SeriesIdentity of(const ImageHeader& h);
};

struct SeriesInfo : SeriesIdentity {
  std::string date;
  int series_number = 0;
  std::vector<ImageHeader> images;       ///< image files of the stacks
  std::vector<ImageHeader> localizers;   ///< listed apart, never stacked
  std::vector<ImageHeader> others;       ///< SEG, RTSTRUCT, SR, ...: not images to stack
  std::vector<OtherImage> other_images;  ///< images that are not slices of a volume
  /// One stack per layout and frame type (largest first).
  std::vector<StackSpec> stacks;
  std::vector<std::string> warnings;

  [[nodiscard]] std::size_t frameCount() const;
};

struct StudyInfo {
  std::string study_uid;
  std::string date;
  std::string description;
  std::vector<SeriesInfo> series;
};

struct PatientInfo {
  std::string patient_id;
  std::string patient_name;
  std::vector<StudyInfo> studies;
};

struct ScanResult {
  std::filesystem::path root;
  std::vector<PatientInfo> patients;
  std::size_t files_seen = 0;
  std::size_t dicom_files = 0;
  std::size_t non_dicom_skipped = 0;
  std::vector<std::filesystem::path> non_dicom_examples;  ///< the first few skipped files
  std::size_t unreadable = 0;
  bool from_dicomdir = false;
  std::vector<std::string> warnings;  ///< unreadable files, each named

  [[nodiscard]] std::vector<const SeriesInfo*> allSeries() const;
  [[nodiscard]] const SeriesInfo* findSeries(const std::string& uid) const;
  /// The image series with the most frames (ties: lowest series number), or nullptr.
  [[nodiscard]] const SeriesInfo* largestImageSeries() const;
};

struct ScanOptions {
  int threads = 2;
};

/// `path`: a folder, a DICOMDIR file, a folder holding a DICOMDIR, or a single DICOM file.
/// Throws InputError when the path does not exist; Cancelled when the delegate cancels.
ScanResult scan(const std::filesystem::path& path, const ScanOptions& options = {},
                ProgressDelegate* progress = nullptr);

/// The same for an explicit list of files (no folder walk, no DICOMDIR lookup).
ScanResult scanFiles(const std::vector<std::filesystem::path>& files,
                     const ScanOptions& options = {}, ProgressDelegate* progress = nullptr);

/// All regular files below `dir`, sorted by path.
std::vector<std::filesystem::path> filesIn(const std::filesystem::path& dir);

}  // namespace idv::dicom
