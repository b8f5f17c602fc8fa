// How idv turns a set of DICOM frames into a regular 3D grid (pure logic, no DCMTK; the scanner
// and loader feed it what they read from the headers). The rules, in the order they apply:
//
// 1. Grouping (done by the scanner before this): frames are stacked only when they share Rows,
//    Columns, PixelSpacing and ImageOrientationPatient (within 1e-4); other frames of the same
//    series form other stacks and are never mixed in.
// 2. Phases: if several frames share a position, the first temporal key that is present in
//    every frame, has more than one value and gives every value the same set of positions
//    splits them into phases: TemporalPositionIdentifier, TriggerTime, AcquisitionNumber,
//    AcquisitionTime. Phases are ordered by time. No key fits -> duplicate positions (error).
// 3. Order: by ImagePositionPatient projected on the slice normal n = row x column (never by
//    file name or InstanceNumber). k grows along n.
// 4. Spacing: the median gap along n. A gap that differs from it by more than
//    max(0.01 mm, 1%) is reported; gaps of m times the median are reported as m - 1 missing
//    slices with their positions. The output grid has the median spacing and covers the
//    first to the last slice; slices in between are interpolated linearly along n (a regular
//    series is copied exactly).
// 5. Gantry tilt: when successive positions also move within the slice plane (by more than
//    0.01 mm per slice), the stack was acquired with a tilted gantry. The output grid is kept
//    orthonormal (row, column, n) and each slice is shifted in-plane by its offset (a shear,
//    bilinear), with a warning giving the tilt angle.
// Tolerances: positions within 0.01 mm along n are the same position.
//
// Tests: tests/unit/SliceSortingTest.cpp (pure), tests/dicom/ (files written with DCMTK).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "idv/core/Geometry.h"

namespace idv::dicom {

/// What the sorter needs to know about one frame (a single-frame file or one frame of a
/// multi-frame file). Positions and directions in LPS mm; absent temporal keys are < 0 / NaN.
struct FrameInfo {
  std::string file;  ///< for messages
  unsigned frame = 0;
  Vec3 position{};
  Vec3 row{1, 0, 0};
  Vec3 col{0, 1, 0};
  double row_spacing = 0.0;  ///< between rows (along col); 0 = not given
  double col_spacing = 0.0;  ///< between columns (along row); 0 = not given
  int rows = 0;
  int columns = 0;
  int temporal_position = -1;
  double trigger_time_ms = -1.0;
  int acquisition_number = -1;
  double acquisition_time_s = -1.0;  ///< seconds since midnight
};

/// Output slice k = (1 - weight) * source a + weight * source b, each shifted in-plane by
/// (du, dv) pixels: a regular untilted series has weight 0 and zero shifts.
struct SliceRecipe {
  std::size_t a = 0;
  std::size_t b = 0;
  double weight = 0.0;
  double du_a = 0.0;
  double dv_a = 0.0;
  double du_b = 0.0;
  double dv_b = 0.0;
};

struct SortedStack {
  Geometry geometry;
  std::vector<std::size_t> order;     ///< input indices by position, k-order
  std::vector<SliceRecipe> recipes;   ///< one per output slice (indices into the input)
  std::vector<std::string> warnings;  ///< irregular spacing, missing slices, tilt
  double tilt_deg = 0.0;
  bool resampled = false;  ///< true when any output slice is not an exact copy
};

struct PhaseSplit {
  std::string key;  ///< the temporal key used, empty when there is one phase
  std::vector<std::vector<std::size_t>> phases;  ///< input indices per phase, by time
  std::vector<double> times_s;                   ///< per phase, relative to the first
};

/// Rule 2. Throws InputError naming the files when positions repeat and no key splits them.
PhaseSplit splitPhases(const std::vector<FrameInfo>& frames);

/// Rules 3-5 for the frames `subset` of `frames` (all of one phase). Throws InputError naming
/// the file for duplicate positions, mismatched layouts, missing/zero/NaN spacing, or
/// orientation vectors that are not orthonormal.
SortedStack sortStack(const std::vector<FrameInfo>& frames, const std::vector<std::size_t>& subset);

}  // namespace idv::dicom
