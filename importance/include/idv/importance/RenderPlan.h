// The passes a scene needs, decided from the scene alone (no rendering): prepare (object map,
// transfer-function tables, brick grid; cached while only the camera moves), footprint (where
// the focus / every object projects), cutout (cut depth buffer, Eq. 4.2), importance (levels
// of sparseness, Eq. 4.1), main_cast, halo. A scene without focus runs no footprint or cut-out;
// unshaded styles evaluate no gradients; one style means no two-level segments.
#pragma once

#include <string>
#include <vector>

#include "idv/importance/Scene.h"

namespace idv::importance {

struct RenderPlan {
  std::vector<std::string> passes;     ///< in execution order
  std::vector<int> focus;              ///< focus object indices
  bool gradients = false;              ///< some object is shaded or uses a gradient-based style
  bool two_level = false;              ///< objects differ in local compositing
  bool footprint_all_objects = false;  ///< image-space AImC needs every object's footprint
  bool cut_depth = false;              ///< a cut-out depth buffer is needed

  [[nodiscard]] bool has(const std::string& pass) const;
  static RenderPlan build(const Scene& scene);
};

struct PassTime {
  std::string pass;
  double ms = 0.0;
};

struct RenderStats {
  std::vector<PassTime> plan;
  std::uint64_t samples = 0;  ///< samples classified in the main cast
  std::uint64_t rays = 0;
  std::uint64_t rays_terminated_early = 0;
  std::uint64_t bricks_skipped = 0;
  std::uint64_t gradient_evaluations = 0;
  std::uint64_t samples_cut = 0;  ///< context samples removed by a cut-out
  std::uint64_t segments = 0;     ///< two-level segments composited
};

}  // namespace idv::importance
