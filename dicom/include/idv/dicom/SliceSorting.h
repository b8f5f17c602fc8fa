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
// 4. Spacing, from a least-squares fit of the positions along n. Positions are written as
//    decimal text (DS), often to 0.1 mm, so each is known only to half a unit of its last digit
//    (FrameInfo::position_quantum, q per value: the finest seen over the stack); projected on n
//    that is e = (q_x |n_x| + q_y |n_y| + q_z |n_z|) / 2.
//    Each slice gets a slice number from the median gap (a gap of m medians skips m - 1
//    numbers), and depth = a + spacing * number is fitted. When every residual lies within
//    e + max(0.01 mm, 0.5% of the spacing), the series is regular: the spacing is the fitted
//    slope, every slice is copied as it is, and skipped numbers are reported as missing slices
//    (with their positions) and interpolated linearly along n. Rounding alone never warns or
//    resamples. Otherwise the spacing is irregular (e.g. 1 / 4 / 7 mm steps): each gap that is
//    not a multiple of the median is reported, and the stack is resampled linearly along n onto
//    a grid of about the median spacing whose first and last slices lie on the first and last
//    source slice.
// 5. Gantry tilt: the in-plane offsets of the slices from the first are fitted as a line of
//    depth; when that line moves the last slice in-plane by more than 3 e_plane + 0.02 mm (e_plane
//    the rounding bound of an in-plane coordinate), the stack was acquired with a tilted gantry.
//    The output grid is kept orthonormal (row, column, n) and each slice is shifted in-plane by
//    its fitted offset (a shear, bilinear), with a warning giving the tilt angle.
// Tolerances: positions within 0.01 mm along n are the same position (a duplicate).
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
  /// mm, per value of ImagePositionPatient: the unit of the last digit it was written with
  /// (0.1 for "-12.3"); 0 = exact. Rules 4 and 5 judge residuals against the finest of each
  /// value over the stack (a writer that drops trailing zeros writes "-12" for -12.000).
  Vec3 position_quantum{0.0, 0.0, 0.0};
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
  /// mm: the largest distance of a slice from the fitted regular grid along n (rule 4).
  double max_residual_mm = 0.0;
  bool irregular = false;  ///< rule 4 found the spacing irregular (resampled onto a new grid)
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
