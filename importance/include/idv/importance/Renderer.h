// The importance-driven ray caster. Built from a Scene, it makes the scene's RenderPlan and
// runs only its passes; per-scene data (object map, transfer-function tables, brick grid) are
// prepared once and reused while only the camera changes. Rays are cast in 16 x 16 tiles over
// oneTBB, front to back with opacity correction and early termination at 0.99, skipping empty
// bricks of 8^3 voxels. Values: the volume's units; positions: LPS mm.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "idv/importance/Image.h"
#include "idv/importance/RenderPlan.h"
#include "idv/importance/Scene.h"

namespace idv::importance {

namespace detail {
struct PreparedScene;
struct VolumeGradients;
}  // namespace detail

struct RenderOptions {
  int downsample = 1;  ///< > 1: a coarse preview (progressive refinement)
  int threads = 2;
  const std::atomic<bool>* cancel = nullptr;  ///< set to abandon the frame (throws Cancelled)
  bool skip_empty_space = true;               ///< brick skipping (benchmarks turn it off)
  bool jitter = true;                         ///< per-pixel first-sample offset (anti-ringing)
  /// Every pixel through the general per-sample loop, never the specialised DVR kernel (tests
  /// compare the two on the modes they share).
  bool general_loop = false;
};

/// Per-pixel side results some tests and the visibility pass read.
struct RenderBuffers {
  std::vector<float> sparseness;  ///< pixels x objects: S_o of the importance pass (AImC)
  int objects = 0;
  std::vector<float> cut_depth;   ///< e_i per pixel (cut-out pass)
  std::vector<float> visibility;  ///< pixels x objects: per-pixel visibility (visibility pass)
};

/// What a click in the 3D view hits: the first visible sample of the most important object
/// on the pixel's ray.
struct PickResult {
  Vec3 lps{};           ///< mm
  int object = -1;      ///< index into Scene::objects
  double depth_mm = 0;  ///< distance along the ray from the camera
};

class Renderer {
 public:
  /// Validates the scene (InputError) and builds its plan.
  explicit Renderer(Scene scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  [[nodiscard]] const RenderPlan& plan() const { return plan_; }
  [[nodiscard]] const Scene& scene() const { return scene_; }

  /// New opacity scales, one per object (global VPImC): only the transfer-function tables are
  /// rebuilt, unless a scale turns 0 or leaves 0 (then the empty-space bricks change too).
  void setOpacityScales(const std::vector<double>& scales);

  /// Takes over `previous`'s cached central differences for the volumes both scenes render
  /// (the same volume objects): they depend on the voxels alone, so a new scene of the same
  /// study (another mode, transfer function or importance) does not build them again. Call
  /// before the first frame; the images are the same either way.
  void reuseGradients(const Renderer& previous);

  /// Walks the ray through pixel (x, y) of `camera` (pixel centres at integers) and returns
  /// the first sample, with corrected opacity >= `min_alpha`, of the most important object the
  /// ray meets; nullopt when the ray meets nothing visible.
  [[nodiscard]] std::optional<PickResult> pick(const Camera& camera, double x, double y,
                                               float min_alpha = 0.02f);

  /// Renders with `camera` (the scene's camera when null).
  RgbaImage render(const Camera* camera = nullptr, RenderStats* stats = nullptr,
                   const RenderOptions& options = {}, RenderBuffers* buffers = nullptr);

 private:
  struct Frame;
  void prepare(RenderStats* stats);

  Scene scene_;
  RenderPlan plan_;
  std::unique_ptr<detail::PreparedScene> prepared_;
  std::unique_ptr<Frame> frame_;  // per-frame buffers, reused by the next frame
  // Gradient caches handed over (reuseGradients, or kept across a re-prepare) for prepare.
  std::unique_ptr<std::vector<detail::VolumeGradients>> reuse_;
};

}  // namespace idv::importance
