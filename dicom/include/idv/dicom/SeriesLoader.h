// Loads a scanned series (or the phases of a DCE study) into volumes, through DCMTK. Values
// are modality values: HU for CT (RescaleSlope/Intercept applied, PixelPaddingValue -> -1024
// HU), scanner units for MR. Volumes are int16 when every value fits exactly, else float.
// The layout rules (sorting, spacing, tilt, phases) are those of SliceSorting.h.
//
// Before anything is allocated the size is estimated from the headers and refused above
// LoadOptions::memory_limit_bytes. Decoding runs on LoadOptions::threads threads, reports
// progress and can be cancelled (idv::Cancelled). A slice file whose pixels cannot be decoded
// is left out with a warning naming it (the gap is then reported and interpolated); a series
// where no slice decodes fails with the first file's error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "idv/core/Progress.h"
#include "idv/core/Volume.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesMetadata.h"

namespace idv::dicom {

struct LoadOptions {
  std::uint64_t memory_limit_bytes = 8ull << 30;  ///< refuse larger series (bytes)
  int threads = 2;
};

struct LoadedSeries : SeriesIdentity {  // the identity, for display and for exports (SEG)
  std::string sop_class_uid;
  std::vector<std::string> sop_instance_uids;  ///< source image of each slice k (phase 0)
  std::vector<std::string> source_files;       ///< same order

  Geometry geometry;
  std::vector<double> phase_times_s;  ///< one per phase (3D: {0})
  std::string phase_key;              ///< DICOM attribute that split the phases, if any
  std::vector<Volume<std::int16_t>> int16_phases;  ///< either these ...
  std::vector<Volume<float>> float_phases;         ///< ... or these
  bool monochrome1 = false;                        ///< display inverted (values unchanged)
  double window_center = 0.0;
  double window_width = 0.0;
  std::vector<std::string> warnings;

  [[nodiscard]] bool isFloat() const { return !float_phases.empty(); }
  [[nodiscard]] std::size_t phaseCount() const { return phase_times_s.size(); }
  /// Phase n converted to float (a copy for int16 data).
  [[nodiscard]] Volume<float> floatCopy(std::size_t phase = 0) const;
  /// What a SEG writer needs to reference this series.
  [[nodiscard]] WrittenSeries reference() const;
};

/// The grid and phases a stack will load to, from its headers alone (no pixel decoding).
struct SeriesLayout {
  Geometry geometry;
  std::vector<double> phase_times_s;
  std::string phase_key;
  std::vector<std::string> warnings;
};
/// Throws InputError as loadSeries() would for an unusable layout.
SeriesLayout describeLayout(const SeriesInfo& series, std::size_t stack = 0);

/// Loads stack `stack` of a series (0 = the largest); all its phases when it holds several.
LoadedSeries loadSeries(const SeriesInfo& series, std::size_t stack = 0,
                        const LoadOptions& options = {}, ProgressDelegate* progress = nullptr);

/// DCE phases stored as separate series (same grid): ordered by TemporalPositionIdentifier,
/// else acquisition time, else series number. Throws InputError naming a phase whose grid
/// differs.
LoadedSeries loadPhaseSeries(const std::vector<const SeriesInfo*>& phases,
                             const LoadOptions& options = {}, ProgressDelegate* progress = nullptr);

/// Series of `scan` that are the phases of one DCE acquisition (same study, frame of reference
/// and layout, TemporalPositionIdentifier set, NumberOfTemporalPositions > 1), in phase order;
/// empty when there is no such group.
std::vector<std::vector<const SeriesInfo*>> findPhaseSeriesGroups(const ScanResult& scan);

/// Scans `path` and loads the series `uid` (empty: the image series with most frames); the
/// scan's warnings (e.g. unreadable files) travel with the result.
LoadedSeries loadPath(const std::filesystem::path& path, const std::string& uid = "",
                      const LoadOptions& options = {}, ProgressDelegate* progress = nullptr);

/// Loads the image series with most frames among exactly these files.
LoadedSeries loadFiles(const std::vector<std::filesystem::path>& files,
                       const LoadOptions& options = {}, ProgressDelegate* progress = nullptr);

}  // namespace idv::dicom
