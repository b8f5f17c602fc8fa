// The linked cursor of the workstation's axial, coronal and sagittal slice viewers, without
// widgets: one point in patient LPS (mm) that every view passes through. Each view shows a
// patient-aligned plane through the cursor in radiological convention (axial and coronal: the
// patient's right on the screen's left; axial: anterior up; coronal and sagittal: superior up;
// sagittal: anterior on the left). A click at a pixel of one view moves the cursor within that
// view's plane, so the other two views change slice; scrolling moves along the view's normal by
// the volume's spacing along it. Works for oblique and anisotropic grids (the volume's own
// axes are not assumed to be patient-aligned).
#pragma once

#include <array>
#include <string>

#include "idv/core/Geometry.h"

namespace idv::views {

enum class SliceOrientation { Axial, Coronal, Sagittal };

/// How a view's pixels map to LPS: pixel (u, v) (u right, v down, pixel centres at integers)
/// is at origin + u * right + v * down (mm vectors of one pixel).
struct SliceFrame {
  SliceOrientation orientation = SliceOrientation::Axial;
  Vec3 origin{};
  Vec3 right{};
  Vec3 down{};
  Vec3 normal{};  ///< unit, pointing from the screen to the viewer's eye
  int width = 0;
  int height = 0;
};

/// Orientation letters at the view's left, right, top and bottom edges.
struct OrientationLabels {
  std::string left, right, top, bottom;
};

class SliceCursor {
 public:
  /// Starts at the volume's centre.
  explicit SliceCursor(const Geometry& grid);

  [[nodiscard]] const Vec3& position() const { return position_; }
  /// Moves the cursor (clamped to the volume's box of voxel centres).
  void setPosition(const Vec3& lps);
  /// Nearest voxel of the cursor.
  [[nodiscard]] Index3 voxel() const;

  /// The view through the cursor, `pixel_mm` per pixel, covering the whole volume, centred on it.
  [[nodiscard]] SliceFrame frame(SliceOrientation o, double pixel_mm) const;
  [[nodiscard]] static Vec3 pixelToLps(const SliceFrame& f, double u, double v);
  /// Pixel coordinates of an LPS point projected onto the view's plane.
  [[nodiscard]] static std::array<double, 2> lpsToPixel(const SliceFrame& f, const Vec3& p);

  /// A click or drag at (u, v) of a view: the cursor moves there within that view's plane.
  void click(const SliceFrame& f, double u, double v);
  /// Scrolls a view by `steps` slices along its normal (one step = the spacing along it).
  void scroll(SliceOrientation o, int steps);
  /// The spacing (mm) of the volume along a view's normal.
  [[nodiscard]] double sliceStepMm(SliceOrientation o) const;
  /// Position of the view's plane along its normal (mm; the LPS coordinate S, P or L).
  [[nodiscard]] double slicePositionMm(SliceOrientation o) const;

  [[nodiscard]] static OrientationLabels labels(SliceOrientation o);
  [[nodiscard]] const Geometry& grid() const { return grid_; }

 private:
  Geometry grid_;
  Vec3 position_{};
  Vec3 lo_{};  ///< LPS bounding box of the voxel centres
  Vec3 hi_{};
};

}  // namespace idv::views
