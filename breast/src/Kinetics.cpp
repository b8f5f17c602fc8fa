#include "idv/breast/Kinetics.h"

#include <cmath>

namespace idv::breast {

std::string_view toString(CurveType t) {
  switch (t) {
    case CurveType::Persistent:
      return "persistent";
    case CurveType::Plateau:
      return "plateau";
    case CurveType::Washout:
      return "washout";
  }
  return "plateau";
}

std::string_view toString(InitialRate r) {
  switch (r) {
    case InitialRate::Slow:
      return "slow";
    case InitialRate::Medium:
      return "medium";
    case InitialRate::Fast:
      return "fast";
  }
  return "slow";
}

std::optional<KineticAssessment> assessKinetics(std::span<const double> times,
                                                std::span<const double> signal,
                                                const KineticRules& rules) {
  if (times.size() < 3 || signal.size() != times.size() || !(signal[0] > 0.0)) {
    return std::nullopt;
  }
  KineticAssessment a;
  a.peak_phase = 1;
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] - times[0] <= rules.initial_window_s && signal[i] > signal[a.peak_phase]) {
      a.peak_phase = i;
    }
  }
  const double s0 = signal[0];
  const double peak = signal[a.peak_phase];
  a.initial_enhancement = (peak - s0) / s0;
  a.initial = a.initial_enhancement > rules.fast_enhancement      ? InitialRate::Fast
              : a.initial_enhancement >= rules.medium_enhancement ? InitialRate::Medium
                                                                  : InitialRate::Slow;
  if (a.peak_phase == times.size() - 1 || !(std::abs(peak) > 0.0)) {
    a.type = CurveType::Persistent;
    return a;
  }
  a.delayed_change = (signal.back() - peak) / std::abs(peak);
  a.type = a.delayed_change > rules.delayed_change    ? CurveType::Persistent
           : a.delayed_change < -rules.delayed_change ? CurveType::Washout
                                                      : CurveType::Plateau;
  return a;
}

}  // namespace idv::breast
