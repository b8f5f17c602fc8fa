// Front-to-back compositing (thesis Eq. 3.2/3.3) and opacity correction for the sampling
// distance: a transfer function's opacity alpha is defined for the reference step d0 (mm); a
// step of d mm uses alpha' = 1 - (1 - alpha)^(d / d0). Colours are premultiplied by alpha.
#pragma once

#include <algorithm>
#include <cmath>

namespace idv::importance {

/// Rays stop once their accumulated opacity reaches this.
inline constexpr float kEarlyTerminationOpacity = 0.99f;

struct Rgba {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 0.0f;
};

/// alpha' = 1 - (1 - alpha)^(step / reference), clamped to [0, 1].
inline float correctOpacity(float alpha, float step_mm, float reference_mm) {
  const float a = std::clamp(alpha, 0.0f, 1.0f);
  if (a >= 1.0f) {
    return 1.0f;
  }
  return std::clamp(1.0f - std::pow(1.0f - a, step_mm / reference_mm), 0.0f, 1.0f);
}

/// Eq. 3.3: composites a premultiplied sample (or segment) behind the accumulated value.
inline void compositeBehind(Rgba& acc, const Rgba& premultiplied) {
  const float t = 1.0f - acc.a;
  acc.r += t * premultiplied.r;
  acc.g += t * premultiplied.g;
  acc.b += t * premultiplied.b;
  acc.a += t * premultiplied.a;
}

}  // namespace idv::importance
