#include "idv/breast/Subtraction.h"

#include <algorithm>
#include <limits>
#include <string>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"

namespace idv::breast {

FloatVolume subtraction(const DceSeries& dce, std::size_t phase) {
  dce.validate();
  if (phase == 0 || phase >= dce.phases.size()) {
    throw InputError("subtraction: phase " + std::to_string(phase) + " of a study with " +
                     std::to_string(dce.phases.size()) + " phases (phase 0 is the baseline)");
  }
  const CtVolume& pre = *dce.phases.front();
  const CtVolume& post = *dce.phases[phase];
  FloatVolume out(pre.geometry());
  parallelFor(std::size_t{0}, out.voxelCount(), [&](std::size_t v) {
    out.data()[v] = static_cast<float>(post.data()[v]) - static_cast<float>(pre.data()[v]);
  });
  return out;
}

FloatVolume maximumIntensityProjection(const FloatVolume& v, int axis) {
  if (axis < 0 || axis > 2) {
    throw InputError("maximum intensity projection: axis " + std::to_string(axis));
  }
  const Geometry& g = v.geometry();
  const Size3 n = g.size();
  Size3 m = n;
  (axis == 0 ? m.x : axis == 1 ? m.y : m.z) = 1;
  FloatVolume out(Geometry(m, g.spacing(), g.origin(), g.direction()),
                  -std::numeric_limits<float>::infinity());
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        float& o = out.at(axis == 0 ? 0 : i, axis == 1 ? 0 : j, axis == 2 ? 0 : k);
        o = std::max(o, v.at(i, j, k));
      }
    }
  }
  return out;
}

}  // namespace idv::breast
