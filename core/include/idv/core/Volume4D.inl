#pragma once

#include <algorithm>

#include "idv/core/Errors.h"

namespace idv {

template <typename T>
void Volume4D<T>::addPhase(double time_s, Volume<T> v) {
  if (!phases_.empty() && !phases_.front().volume.geometry().sameGrid(v.geometry())) {
    throw GeometryError("phase at t=" + std::to_string(time_s) +
                        " s has a different grid than the first phase: " + v.geometry().describe() +
                        " vs " + phases_.front().volume.geometry().describe());
  }
  Phase<T> p;
  p.time_s = time_s;
  p.volume = std::move(v);
  auto it = std::upper_bound(phases_.begin(), phases_.end(), time_s,
                             [](double t, const Phase<T>& q) { return t < q.time_s; });
  phases_.insert(it, std::move(p));
}

template <typename T>
std::vector<double> Volume4D<T>::times() const {
  std::vector<double> t;
  t.reserve(phases_.size());
  for (const auto& p : phases_) {
    t.push_back(p.time_s);
  }
  return t;
}

}  // namespace idv
