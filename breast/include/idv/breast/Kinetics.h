// Classification of a breast DCE-MRI enhancement curve (one signal per phase, phase 0 before
// contrast; times in s after it) as the ACR BI-RADS MRI lexicon describes it: the initial phase's
// peak relative enhancement (slow < 50%, medium 50-100%, fast > 100%) and the delayed phase's
// shape from the change of the last phase against that peak (> +10% persistent, within 10%
// plateau, < -10% washout; Kuhl et al., Radiology 1999;211:101-110).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace idv::breast {

enum class CurveType { Persistent, Plateau, Washout };
enum class InitialRate { Slow, Medium, Fast };

std::string_view toString(CurveType t);
std::string_view toString(InitialRate r);

struct KineticRules {
  double initial_window_s = 150.0;  ///< the initial phase: up to this long after phase 0
  double medium_enhancement = 0.5;  ///< relative enhancement where slow becomes medium
  double fast_enhancement = 1.0;    ///< ... and medium becomes fast
  double delayed_change = 0.10;  ///< |late - peak| / peak beyond which the curve is not a plateau
};

struct KineticAssessment {
  std::size_t peak_phase = 0;        ///< the initial phase's peak
  double initial_enhancement = 0.0;  ///< (S_peak - S0) / S0
  double delayed_change = 0.0;       ///< (S_last - S_peak) / S_peak
  InitialRate initial = InitialRate::Slow;
  CurveType type = CurveType::Plateau;
};

/// Empty for fewer than 3 phases, times and signals of different lengths, or a baseline signal
/// S0 <= 0 (nothing to relate the enhancement to). A curve whose peak is its last phase is
/// persistent (it is still rising).
std::optional<KineticAssessment> assessKinetics(std::span<const double> times_s,
                                                std::span<const double> signal,
                                                const KineticRules& rules = {});

}  // namespace idv::breast
