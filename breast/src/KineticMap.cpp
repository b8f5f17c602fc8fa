#include "idv/breast/KineticMap.h"

#include <algorithm>
#include <string>
#include <vector>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"

namespace idv::breast {

LabelVolume kineticMap(const DceSeries& dce, const KineticMapOptions& o) {
  dce.validate();
  if (dce.phases.size() < 3) {
    throw InputError("kinetic map: " + std::to_string(dce.phases.size()) +
                     " phases; a curve needs at least 3");
  }
  LabelVolume map(dce.geometry());
  map.setLabel({1, std::string(toString(CurveType::Persistent)), {40, 110, 255}});
  map.setLabel({2, std::string(toString(CurveType::Plateau)), {255, 220, 0}});
  map.setLabel({3, std::string(toString(CurveType::Washout)), {235, 30, 30}});
  const std::size_t phases = dce.phases.size();
  std::vector<std::int16_t> sorted(dce.phases[0]->voxels().begin(), dce.phases[0]->voxels().end());
  const auto at99 =
      sorted.begin() + static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(sorted.size() - 1));
  std::nth_element(sorted.begin(), at99, sorted.end());
  const double minBaseline = std::max(1.0, o.min_baseline_fraction * static_cast<double>(*at99));
  auto& out = map.voxels();
  parallelForChunks(std::size_t{0}, out.voxelCount(), [&](std::size_t first, std::size_t last) {
    std::vector<double> signal(phases);
    for (std::size_t v = first; v != last; ++v) {
      const double s0 = dce.phases[0]->data()[v];
      if (s0 < minBaseline) {
        continue;
      }
      for (std::size_t p = 0; p < phases; ++p) {
        signal[p] = dce.phases[p]->data()[v];
      }
      const auto a = assessKinetics(dce.times_s, signal, o.rules);
      if (a && a->initial_enhancement >= o.min_initial_enhancement) {
        out.data()[v] = static_cast<std::uint16_t>(1 + static_cast<int>(a->type));
      }
    }
  });
  return map;
}

}  // namespace idv::breast
