// Image grid geometry: voxel counts, spacing (mm), origin (LPS mm, centre of voxel 0,0,0) and
// direction cosines. Maps continuous voxel indices to patient LPS millimetres and back with
// the ITK/DICOM convention p = origin + D * diag(spacing) * ijk, where column c of D is the
// LPS direction of index axis c.
#pragma once

#include <string>

#include "idv/core/Vec3.h"

namespace idv {

class Geometry {
 public:
  Geometry() = default;
  /// Throws idv::GeometryError when the grid is not usable (see validate()).
  Geometry(Size3 size, Vec3 spacing_mm, Vec3 origin_lps, Mat3 direction = identity3());

  /// An axial grid (direction = identity) centred in x/y on the LPS origin, starting at z0.
  static Geometry axialCentered(Size3 size, Vec3 spacing_mm, double z0_mm);

  [[nodiscard]] const Size3& size() const { return size_; }
  [[nodiscard]] const Vec3& spacing() const { return spacing_; }
  [[nodiscard]] const Vec3& origin() const { return origin_; }
  [[nodiscard]] const Mat3& direction() const { return direction_; }
  [[nodiscard]] std::int64_t voxelCount() const { return size_.count(); }
  [[nodiscard]] double voxelVolumeMm3() const { return spacing_[0] * spacing_[1] * spacing_[2]; }

  /// Continuous index (i, j, k) -> LPS mm. Inline: loops over voxels call it per voxel.
  [[nodiscard]] Vec3 indexToLps(const Vec3& ijk) const { return origin_ + indexToPhysical_ * ijk; }
  [[nodiscard]] Vec3 indexToLps(const Index3& v) const {
    return indexToLps(
        Vec3{static_cast<double>(v.i), static_cast<double>(v.j), static_cast<double>(v.k)});
  }
  /// LPS mm -> continuous index; exact inverse of indexToLps.
  [[nodiscard]] Vec3 lpsToIndex(const Vec3& p) const { return physicalToIndex_ * (p - origin_); }
  /// Nearest voxel of a continuous index, or false when it falls outside the grid.
  [[nodiscard]] bool nearestVoxel(const Vec3& ijk, Index3& out) const;
  [[nodiscard]] bool contains(const Index3& v) const {
    return v.i >= 0 && v.j >= 0 && v.k >= 0 && v.i < size_.x && v.j < size_.y && v.k < size_.z;
  }
  /// Unit slice normal (column 2 of the direction matrix).
  [[nodiscard]] Vec3 sliceNormal() const { return column(direction_, 2); }

  /// Same grid with another size along k (for slabs and single slices).
  [[nodiscard]] Geometry withSize(Size3 size) const;

  /// Checks positive finite spacing, finite origin, orthonormal right-handed or left-handed
  /// direction cosines (tolerance 1e-4) and a non-empty size; throws GeometryError otherwise.
  void validate() const;

  /// Same grid (size equal, spacing/origin/direction within tol).
  [[nodiscard]] bool sameGrid(const Geometry& other, double tol = 1e-4) const;

  [[nodiscard]] std::string describe() const;

 private:
  void updateMatrices();

  Size3 size_{};
  Vec3 spacing_{1.0, 1.0, 1.0};
  Vec3 origin_{0.0, 0.0, 0.0};
  Mat3 direction_ = identity3();
  Mat3 indexToPhysical_ = identity3();
  Mat3 physicalToIndex_ = identity3();
};

}  // namespace idv
