// A time series of 3D volumes on one grid, as acquired in breast DCE-MRI: one phase per
// acquisition, each with its acquisition time in seconds after the first phase.
#pragma once

#include <string>
#include <vector>

#include "idv/core/Volume.h"

namespace idv {

template <typename T>
struct Phase {
  double time_s = 0.0;  ///< acquisition time relative to the first phase (s)
  Volume<T> volume;
};

template <typename T>
class Volume4D {
 public:
  /// Appends a phase; throws GeometryError when its grid differs from the first phase's, and
  /// keeps the phases sorted by time.
  void addPhase(double time_s, Volume<T> v);
  [[nodiscard]] std::size_t phaseCount() const { return phases_.size(); }
  [[nodiscard]] const Phase<T>& phase(std::size_t n) const { return phases_.at(n); }
  [[nodiscard]] Phase<T>& phase(std::size_t n) { return phases_.at(n); }
  [[nodiscard]] const std::vector<Phase<T>>& phases() const { return phases_; }
  [[nodiscard]] const Geometry& geometry() const { return phases_.at(0).volume.geometry(); }
  [[nodiscard]] std::vector<double> times() const;

 private:
  std::vector<Phase<T>> phases_;
};

}  // namespace idv

#include "idv/core/Volume4D.inl"
