// Contrast kinetics of breast DCE-MRI: the relative enhancement curve of a tissue over time
// (seconds after the pre-contrast phase) and its clinical classification by the late-phase
// slope (persistent type I, plateau type II, washout type III); curves are classified by
// breast/Kinetics.h, which reads them as a reader would.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace idv::phantoms {

enum class KineticType { Persistent, Plateau, Washout };

std::string_view toString(KineticType k);
std::optional<KineticType> kineticFromString(std::string_view s);

struct KineticCurve {
  double enhancement = 1.0;    ///< A: peak relative enhancement (1.0 = +100%)
  double arrival_s = 20.0;     ///< contrast arrival after the first phase
  double uptake_tau_s = 45.0;  ///< wash-in time constant
  double late_slope = 0.0;     ///< relative change per 300 s after the peak (+ rising, - washout)

  /// Relative enhancement E(t) = A (1 - exp(-(t - t0)/tau)) (1 + s (t - t0)/300), 0 before t0.
  [[nodiscard]] double relative(double t_s) const;
  /// The standard shape for a kinetic type.
  static KineticCurve typical(KineticType k, double enhancement);
};

}  // namespace idv::phantoms
