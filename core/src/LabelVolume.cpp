#include "idv/core/LabelVolume.h"

#include <algorithm>

namespace idv {

void LabelVolume::setLabel(LabelInfo info) {
  auto it = std::find_if(infos_.begin(), infos_.end(),
                         [&](const LabelInfo& l) { return l.id == info.id; });
  if (it != infos_.end()) {
    *it = std::move(info);
  } else {
    infos_.push_back(std::move(info));
    std::sort(infos_.begin(), infos_.end(),
              [](const LabelInfo& a, const LabelInfo& b) { return a.id < b.id; });
  }
}

std::optional<LabelInfo> LabelVolume::label(std::uint16_t id) const {
  for (const auto& l : infos_) {
    if (l.id == id) {
      return l;
    }
  }
  return std::nullopt;
}

std::int64_t LabelVolume::countVoxels(std::uint16_t id) const {
  const auto v = labels_.voxels();
  return std::count(v.begin(), v.end(), id);
}

double LabelVolume::volumeMm3(std::uint16_t id) const {
  return static_cast<double>(countVoxels(id)) * geometry().voxelVolumeMm3();
}

std::optional<Vec3> LabelVolume::centroidLps(std::uint16_t id) const {
  const Size3& s = labels_.size();
  double si = 0.0;
  double sj = 0.0;
  double sk = 0.0;
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < s.z; ++k) {
    for (std::int64_t j = 0; j < s.y; ++j) {
      for (std::int64_t i = 0; i < s.x; ++i) {
        if (labels_.at(i, j, k) == id) {
          si += static_cast<double>(i);
          sj += static_cast<double>(j);
          sk += static_cast<double>(k);
          ++n;
        }
      }
    }
  }
  if (n == 0) {
    return std::nullopt;
  }
  const double inv = 1.0 / static_cast<double>(n);
  return geometry().indexToLps(Vec3{si * inv, sj * inv, sk * inv});
}

}  // namespace idv
