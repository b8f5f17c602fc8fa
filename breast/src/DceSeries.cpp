#include "idv/breast/DceSeries.h"

#include <algorithm>
#include <string>

#include "idv/core/Errors.h"

namespace idv::breast {

void DceSeries::validate() const {
  if (phases.empty() || !phases.front()) {
    throw InputError("DCE analysis: the study has no phase");
  }
  if (times_s.size() != phases.size()) {
    throw InputError("DCE analysis: " + std::to_string(times_s.size()) + " acquisition times for " +
                     std::to_string(phases.size()) + " phases");
  }
  for (std::size_t p = 1; p < phases.size(); ++p) {
    if (!phases[p] || !phases[p]->geometry().sameGrid(geometry())) {
      throw InputError("DCE analysis: phase " + std::to_string(p) +
                       " is not on the first phase's grid");
    }
    if (!(times_s[p] > times_s[p - 1])) {
      throw InputError("DCE analysis: phase " + std::to_string(p) +
                       " is not acquired after phase " + std::to_string(p - 1));
    }
  }
}

DceSeries DceSeries::fromMr(const Volume4D<std::uint16_t>& mr) {
  DceSeries d;
  for (std::size_t t = 0; t < mr.phaseCount(); ++t) {
    const Volume<std::uint16_t>& v = mr.phase(t).volume;
    auto phase = std::make_shared<CtVolume>(v.geometry());
    std::transform(
        v.voxels().begin(), v.voxels().end(), phase->voxels().begin(),
        [](std::uint16_t x) { return static_cast<std::int16_t>(std::min<int>(x, 32767)); });
    d.phases.push_back(std::move(phase));
  }
  d.times_s = mr.times();
  return d;
}

}  // namespace idv::breast
