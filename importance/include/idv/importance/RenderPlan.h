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

/// The passes of a frame, in the order they run (Renderer::render calls one unit per pass).
enum class Pass {
  Prepare,     ///< object map, tables, brick and cell grids, gradient caches (cached)
  Footprint,   ///< where the focus (AImC: every object) projects, and its last hit
  Cutout,      ///< cut depth e_i of Eq. 4.2, wall directions, distance to the footprint
  Importance,  ///< levels of sparseness S_o of Eq. 4.1 per pixel and object
  MainCast,    ///< the rays: classification, importance compositing, two-level segments
  VpimcLocal,  ///< the occluding context rescaled to its target opacity (Eq. 5.1)
  Visibility,  ///< each object's visibility (Sec. 5.1)
  Halo,        ///< image-space halo around the footprint
  Labels,      ///< the focus objects' labels and leaders (full-size frames; previews skip it)
};

/// The pass's name as `idv render --stats` prints it ("prepare", "main_cast", ...).
[[nodiscard]] const char* passName(Pass pass);

struct RenderPlan {
  std::vector<Pass> passes;            ///< in execution order
  std::vector<int> focus;              ///< focus object indices
  bool gradients = false;              ///< some object is shaded or uses a gradient-based style
  bool two_level = false;              ///< objects differ in local compositing
  bool footprint_all_objects = false;  ///< image-space AImC needs every object's footprint
  bool cut_depth = false;              ///< a cut-out depth buffer is needed
  bool visibility = false;             ///< per-object visibility is accumulated (Sec. 5.1)
  /// MImP's importance tiers (Sec. 4.2, nested cut-aways), most important first: each
  /// distinct importance above the lowest (at most effects.max_cut_tiers <= kMaxCutTiers, the
  /// most important) cuts the
  /// less important objects in front of the objects at its level and above. Empty when the
  /// scene has one level above its lowest: the focus's cut alone.
  std::vector<float> cut_tiers;
  static constexpr std::size_t kMaxCutTiers = 4;

  [[nodiscard]] bool has(Pass pass) const;
  static RenderPlan build(const Scene& scene);
};

struct PassTime {
  Pass pass = Pass::Prepare;
  double ms = 0.0;
};

/// Visibility of one object (Sec. 5.1): the sum over pixels of its opacity contributions after
/// what lies in front; projected_area counts the pixels it contributes to.
struct ObjectVisibility {
  std::string name;
  double importance = 0.0;
  double visibility = 0.0;
  std::int64_t projected_area = 0;
  double normalised_visibility = 0.0;  ///< visibility / projected_area (0 without area)
};

/// What local VPImC did (Eq. 5.1): the occluding context's average opacity over the focus
/// footprint, its target S_o and the factor applied.
struct LocalVpimcStats {
  double alpha_avg = 0.0;
  double target = 0.0;
  double scale = 1.0;  ///< S_o / alpha_avg; 1 when alpha_avg is 0 or the footprint is empty
  std::int64_t footprint_pixels = 0;
};

/// One MImP importance tier of a frame: its importance and the pixels of its footprint.
struct CutTier {
  double importance = 0.0;
  std::int64_t footprint_pixels = 0;
};

struct RenderStats {
  std::vector<PassTime> plan;
  std::uint64_t samples = 0;  ///< samples classified in the main cast
  std::uint64_t rays = 0;
  std::uint64_t rays_terminated_early = 0;
  std::uint64_t bricks_skipped = 0;
  std::uint64_t cells_skipped = 0;  ///< samples in transparent 4^3 cell blocks, not classified
  std::uint64_t gradient_evaluations = 0;
  std::uint64_t gradient_bricks_built = 0;  ///< bricks whose central differences this frame built
  std::uint64_t samples_cut = 0;            ///< context samples removed by a cut-out
  std::uint64_t segments = 0;               ///< two-level segments composited
  std::vector<ObjectVisibility> objects;    ///< when the plan has the visibility pass
  LocalVpimcStats local_vpimc;              ///< when the plan has the vpimc_local pass
  std::vector<CutTier> cut_tiers;           ///< MImP with importance tiers, most important first
  int labels = 0;                           ///< labels drawn (the labels pass)
};

}  // namespace idv::importance
