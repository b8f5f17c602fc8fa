// The header attributes of one DICOM image file that discovery, grouping, sorting and loading
// need, read through DCMTK without the pixel data. Multi-frame (enhanced CT/MR) files carry a
// per-frame list with positions, orientation, spacing and rescale from their functional groups.
// Positions and spacing in mm (LPS); times in seconds since midnight.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "idv/dicom/SliceSorting.h"

namespace idv::dicom {

struct FrameHeader {
  FrameInfo geometry;  ///< position, orientation, spacing, temporal keys
  double slope = 1.0;
  double intercept = 0.0;
  bool has_geometry = false;
  /// FrameType of enhanced objects (e.g. "ORIGINAL\\PRIMARY\\T1\\M"); frames of different
  /// types (magnitude, field map) are different images and never stacked together.
  std::string frame_type;
};

struct ImageHeader {
  std::filesystem::path file;
  std::string transfer_syntax_uid;
  std::string transfer_syntax_name;
  std::string sop_class_uid;
  std::string sop_instance_uid;
  std::string patient_name;
  std::string patient_id;
  std::string study_uid;
  std::string study_date;
  std::string study_description;
  std::string series_uid;
  std::string series_description;
  int series_number = 0;
  std::string modality;
  std::string image_type;  ///< backslash-separated values
  std::string frame_of_reference_uid;
  int instance_number = 0;
  std::uint32_t rows = 0;
  std::uint32_t columns = 0;
  std::uint32_t frames = 1;
  std::uint16_t samples_per_pixel = 1;
  std::uint16_t bits_allocated = 0;
  std::uint16_t bits_stored = 0;
  std::uint16_t high_bit = 0;
  std::uint16_t pixel_representation = 0;
  std::string photometric;
  bool float_pixels = false;            ///< FloatPixelData / DoubleFloatPixelData
  std::optional<double> pixel_padding;  ///< in stored units, honouring PixelRepresentation
  double slice_thickness = 0.0;
  double window_center = 0.0;
  double window_width = 0.0;
  int number_of_temporal_positions = 0;
  bool has_pixel_data = false;
  bool is_dicomdir = false;
  /// One entry per frame (single-frame files: one).
  std::vector<FrameHeader> frame_headers;

  [[nodiscard]] bool isLocalizer() const;
  [[nodiscard]] bool isMultiFrame() const { return frames > 1 || frame_headers.size() > 1; }
};

/// Reads the header of `file` (stopping before PixelData). nullopt when the file is not DICOM
/// (no preamble and no parsable dataset); throws InputError for a DICOM file whose header is
/// unusable (naming the file and the attribute).
std::optional<ImageHeader> readImageHeader(const std::filesystem::path& file);

/// The unit of the last digit of one DS value as written ("-80.1" -> 0.1, "12" -> 1,
/// "1.5e-3" -> 1e-4); 0 when it holds no digit.
double decimalQuantum(const std::string& value);

/// Parses a DICOM TM value (HHMMSS.FFFFFF, HH:MM:SS too) into seconds; -1 when empty/invalid.
double parseDicomTime(const std::string& tm);

}  // namespace idv::dicom
