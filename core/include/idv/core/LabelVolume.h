// A label image (one uint16 label per voxel, 0 = background) with a name and a display colour
// per label: segmentations, tumour masks, detected nodules. Geometry as for Volume (LPS mm).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/Volume.h"

namespace idv {

struct LabelInfo {
  std::uint16_t id = 0;
  std::string name;
  std::array<std::uint8_t, 3> rgb{255, 0, 0};
};

class LabelVolume {
 public:
  LabelVolume() = default;
  explicit LabelVolume(const Geometry& g) : labels_(g, 0) {}

  [[nodiscard]] Volume<std::uint16_t>& voxels() { return labels_; }
  [[nodiscard]] const Volume<std::uint16_t>& voxels() const { return labels_; }
  [[nodiscard]] const Geometry& geometry() const { return labels_.geometry(); }

  /// Adds or replaces the description of a label id.
  void setLabel(LabelInfo info);
  [[nodiscard]] const std::vector<LabelInfo>& labels() const { return infos_; }
  [[nodiscard]] std::optional<LabelInfo> label(std::uint16_t id) const;

  /// Number of voxels carrying `id`.
  [[nodiscard]] std::int64_t countVoxels(std::uint16_t id) const;
  /// Volume of label `id` in mm^3 (voxel count times voxel volume).
  [[nodiscard]] double volumeMm3(std::uint16_t id) const;
  /// Centroid of label `id` in LPS mm; nullopt when the label has no voxels.
  [[nodiscard]] std::optional<Vec3> centroidLps(std::uint16_t id) const;

 private:
  Volume<std::uint16_t> labels_;
  std::vector<LabelInfo> infos_;
};

}  // namespace idv
