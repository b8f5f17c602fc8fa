// The LIDC-IDRI readers' annotations (LidcReadMessage XML, as in
// ../shared/data/lidc-idri-0002-readers.xml): per reading session (reader) and nodule, the
// outline on each slice (edgeMap pixel coordinates, inclusion or exclusion) at imageZposition
// (mm), and the texture rating (1 = ground-glass ... 5 = solid). Nodules under 3 mm carry one
// point per slice. Read with Qt's XML stream reader; rasterised onto the CT's grid.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "idv/core/Geometry.h"

namespace idv::test {

struct LidcRoi {
  double z_mm = 0.0;
  bool inclusion = true;
  std::vector<std::pair<int, int>> edge;  ///< pixel (x, y) = (column i, row j)
};

struct LidcNodule {
  int reader = 0;  ///< index of the reading session in the file
  std::string id;
  int texture = 0;  ///< 0 when not rated
  std::vector<LidcRoi> rois;
  /// True when every slice has an outline (not a single point: nodules of 3 mm and more).
  [[nodiscard]] bool outlined() const;
};

/// Throws std::runtime_error naming the file when it cannot be read or parsed.
std::vector<LidcNodule> readLidcReadings(const std::filesystem::path& xml);

/// The voxels (indices on the axial grid `g` of the annotated series) inside the nodule's
/// outlines, outline pixels included, exclusion outlines taken out.
std::vector<Index3> lidcVoxels(const LidcNodule& nodule, const Geometry& g);

}  // namespace idv::test
