// Private to importance/: how a level of sparseness S in [0, 1] (1 = dense) acts on a sample
// (thesis Sec. 4.3), shared by the DVR kernel and the general loop. Samples are premultiplied
// RGBA; lengths are mm along the ray.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "idv/importance/Compositing.h"

namespace idv::importance::detail {

/// The opacity per reference length of a sample of opacity a standing for `length_over_ref`
/// reference lengths (0 for a transparent one).
inline float referenceOpacity(float a, float length_over_ref) {
  if (a <= 0.0f) {
    return 0.0f;
  }
  return 1.0f - std::pow(1.0f - std::min(a, 0.999999f), 1.0f / length_over_ref);
}

/// S on a sample whose reference opacity is known (see scaleReferenceOpacity).
inline void scaleFromReferenceOpacity(Rgba& s, float S, float reference, float length_over_ref) {
  if (s.a <= 0.0f || S >= 1.0f) {
    return;
  }
  const float a2 = 1.0f - std::pow(1.0f - std::max(S, 0.0f) * reference, length_over_ref);
  const float k = a2 / s.a;
  s = {s.r * k, s.g * k, s.b * k, a2};
}

/// S scales the sample's reference opacity (the transfer function's opacity per reference
/// length of ray), not its opacity corrected for the sample's length: an object at level S
/// looks the same whatever the sampling distance. `length_over_ref` is the length the sample
/// stands for over the transfer function's reference length (its opacity is corrected for it).
inline void scaleReferenceOpacity(Rgba& s, float S, float length_over_ref) {
  if (s.a <= 0.0f || S >= 1.0f) {
    return;
  }
  scaleFromReferenceOpacity(s, S, referenceOpacity(s.a, length_over_ref), length_over_ref);
}

/// Screen door (Fig. 4.9): the voxels kept form a 3D wire lattice, those on at least two of
/// three families of axis-aligned planes with a fraction q of the voxels on each. The kept
/// fraction is 3 q^2 - 2 q^3; this is the q for which it equals S (the root in [0, 1] of the
/// cubic, in closed form).
inline float screenDoorPlaneFraction(float S) {
  const double s = std::clamp(static_cast<double>(S), 0.0, 1.0);
  return static_cast<float>(0.5 +
                            std::cos((std::acos(1.0 - 2.0 * s) - 2.0 * std::numbers::pi) / 3.0));
}

/// Whether voxel index i lies on a plane of the family with fraction q (one voxel in 1/q).
inline bool onScreenDoorPlane(long i, float q) {
  const auto d = static_cast<double>(q);
  return std::floor(static_cast<double>(i + 1) * d) > std::floor(static_cast<double>(i) * d);
}

/// Screen door at plane fraction q (screenDoorPlaneFraction): whether voxel (i, j, k) is kept.
inline bool screenDoorKeeps(long i, long j, long k, float q) {
  if (q >= 1.0f) {
    return true;
  }
  return static_cast<int>(onScreenDoorPlane(i, q)) + static_cast<int>(onScreenDoorPlane(j, q)) +
             static_cast<int>(onScreenDoorPlane(k, q)) >=
         2;
}

/// Style as a level of sparseness: the weight of the sparse style in the blend of the two
/// styles' segments. 0 at S >= kStyleDenseFrom (the dense style alone), 1 at S <=
/// kStyleSparseBelow, a smoothstep between: no hard switch where S crosses a threshold.
inline constexpr float kStyleSparseBelow = 0.3f;
inline constexpr float kStyleDenseFrom = 0.7f;
inline float sparseStyleWeight(float S) {
  const float x =
      std::clamp((kStyleDenseFrom - S) / (kStyleDenseFrom - kStyleSparseBelow), 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

}  // namespace idv::importance::detail
