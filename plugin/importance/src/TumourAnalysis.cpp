#include "idv/plugin/TumourAnalysis.h"

#include <algorithm>
#include <cmath>

#include "idv/breast/Kinetics.h"
#include "idv/core/Errors.h"

namespace idv::plugin {
namespace {

EnhancementCurve finishCurve(const Dataset& dce, std::vector<double> sums, std::size_t n) {
  EnhancementCurve c;
  c.voxels = n;
  c.times_s = dce.phase_times_s;
  c.times_s.resize(dce.phases.size(), 0.0);
  c.signal.resize(sums.size());
  for (std::size_t p = 0; p < sums.size(); ++p) {
    c.signal[p] = n > 0 ? sums[p] / static_cast<double>(n) : 0.0;
  }
  const double s0 = c.signal.empty() ? 0.0 : c.signal.front();
  c.relative.assign(c.signal.size(), 0.0);
  if (s0 > 0.0) {
    for (std::size_t p = 0; p < c.signal.size(); ++p) {
      c.relative[p] = (c.signal[p] - s0) / s0;
    }
  }
  if (const auto k = breast::assessKinetics(c.times_s, c.signal)) {
    c.type = std::string(breast::toString(k->type));
  }
  return c;
}

}  // namespace

EnhancementCurve curveAtVoxel(const Dataset& dce, const Index3& voxel, int radius) {
  if (dce.phases.empty()) {
    throw InputError("enhancement curve: no dataset");
  }
  const Size3 n = dce.geometry().size();
  std::vector<double> sums(dce.phases.size(), 0.0);
  std::size_t count = 0;
  for (std::int64_t k = std::max<std::int64_t>(0, voxel.k - radius);
       k <= std::min(n.z - 1, voxel.k + radius); ++k) {
    for (std::int64_t j = std::max<std::int64_t>(0, voxel.j - radius);
         j <= std::min(n.y - 1, voxel.j + radius); ++j) {
      for (std::int64_t i = std::max<std::int64_t>(0, voxel.i - radius);
           i <= std::min(n.x - 1, voxel.i + radius); ++i) {
        for (std::size_t p = 0; p < dce.phases.size(); ++p) {
          sums[p] += dce.phases[p]->at(i, j, k);
        }
        ++count;
      }
    }
  }
  return finishCurve(dce, std::move(sums), count);
}

}  // namespace idv::plugin
