// Private to importance/: the passes of one frame (RenderPlan's Pass), each a unit with its
// inputs and outputs explicit. Renderer::render calls those its plan names, in order:
// footprint -> cut-out -> importance -> main cast -> local VPImC -> visibility -> halo.
// Pixels are the frame's (downsampled) pixels; depths are mm along the ray.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "DvrKernel.h"
#include "IndexRay.h"
#include "PreparedScene.h"
#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"
#include "idv/importance/CutoutBuffer.h"
#include "idv/importance/Image.h"
#include "idv/importance/RenderPlan.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/Scene.h"

namespace idv::importance::detail {

/// What every pass of a frame reads: the scene, its plan and prepared data, the camera at the
/// frame's size and its pixel rays, the options.
struct FrameContext {
  const Scene& scene;
  const RenderPlan& plan;
  const PreparedScene& P;
  const Camera& camera;  ///< at the frame's size (downsampled for a preview)
  const PixelRays& rays;
  const RenderOptions& options;

  [[nodiscard]] int width() const { return camera.width; }
  [[nodiscard]] int height() const { return camera.height; }
  [[nodiscard]] std::size_t pixels() const {
    return static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  }
};

/// A fixed per-pixel offset in [0, 1) for the first sample (interleaved sampling): it turns
/// the rings of a sampling lattice aligned across rays into fine, repeatable noise.
inline float pixelJitter(int x, int y) {
  std::uint32_t h =
      static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffu) / 65536.0f;
}

/// The first sample's offset for pixel (x, y): jittered, or the middle of the step.
inline float firstSampleOffset(const RenderOptions& options, int x, int y) {
  return options.jitter ? pixelJitter(x, y) : 0.5f;
}

/// Index of pixel (x, y) in a row-major image `width` pixels wide.
inline std::size_t pixelIndex(int x, int y, int width) {
  return static_cast<std::size_t>(x) +
         static_cast<std::size_t>(width) * static_cast<std::size_t>(y);
}

inline constexpr int kTile = 16;

/// fn(x0, y0, x1, y1) over 16 x 16 tiles of a w x h image in parallel; throws Cancelled when
/// `cancel` is set.
template <typename Fn>
void forEachTile(int w, int h, int threads, const std::atomic<bool>* cancel, Fn fn) {
  const int tx = (w + kTile - 1) / kTile;
  const int ty = (h + kTile - 1) / kTile;
  parallelFor(
      0, tx * ty,
      [&](int t) {
        if (cancel != nullptr && cancel->load()) {
          return;
        }
        const int x0 = (t % tx) * kTile;
        const int y0 = (t / tx) * kTile;
        fn(x0, y0, std::min(w, x0 + kTile), std::min(h, y0 + kTile));
      },
      std::max(1, threads));
  if (cancel != nullptr && cancel->load()) {
    throw Cancelled();
  }
}

/// A rectangle of the half-resolution grid, [x0, x1] x [y0, y1] (empty when x0 > x1).
struct PixelWindow {
  int x0 = std::numeric_limits<int>::max();
  int y0 = std::numeric_limits<int>::max();
  int x1 = -1;
  int y1 = -1;

  [[nodiscard]] bool empty() const { return x0 > x1 || y0 > y1; }
  void add(int x, int y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  void add(const PixelWindow& w) {
    if (!w.empty()) {
      add(w.x0, w.y0);
      add(w.x1, w.y1);
    }
  }
  /// Grown by d on every side, clipped to a w x h grid.
  [[nodiscard]] PixelWindow grown(int d, int w, int h) const {
    if (empty()) {
      return *this;
    }
    return {std::max(0, x0 - d), std::max(0, y0 - d), std::min(w - 1, x1 + d),
            std::min(h - 1, y1 + d)};
  }
  [[nodiscard]] PixelWindow intersected(const PixelWindow& o) const {
    return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
  }
};

/// Image-space AImC's fall-off radius in half-resolution pixels (weights fall linearly from 1
/// to 0 over it), and how far a footprint's weights reach: that radius rounded up (0 for the
/// other modes, whose weights are the footprint alone).
inline double fallOffRadius(const Scene& scene) {
  return std::max(0.5, 0.5 * scene.effects.footprint_dilation_px);
}
inline int fallOffReach(const Scene& scene) {
  return scene.compositing == Compositing::AImCImage
             ? static_cast<int>(std::ceil(fallOffRadius(scene)))
             : 0;
}

/// Where objects' weights can overlap on the half-resolution grid (cw x ch) when each object's
/// footprint lies in footprints[o] (empty: none): per object the part of its footprint, grown by
/// `reach`, that another's grown footprint's box meets. Outside these windows a pixel has at
/// most one object of weight above 0, and its levels of sparseness are all 1.
inline std::vector<PixelWindow> overlapWindows(const std::vector<PixelWindow>& footprints,
                                               int reach, int cw, int ch) {
  const std::size_t n = footprints.size();
  std::vector<PixelWindow> reaches(n);
  for (std::size_t o = 0; o < n; ++o) {
    reaches[o] = footprints[o].grown(reach, cw, ch);
  }
  std::vector<PixelWindow> needed(n);
  for (std::size_t o = 0; o < n; ++o) {
    PixelWindow others;
    for (std::size_t q = 0; q < n; ++q) {
      if (q != o) {
        others.add(reaches[q]);
      }
    }
    needed[o] = reaches[o].intersected(others);
  }
  return needed;
}

/// Footprint of the focus (depth of its last visible hit, its importance) and, for AImC, the
/// set of objects each ray meets with non-zero opacity.
struct Footprint {
  FootprintDepth depth;
  /// MImP's lower importance tiers (plan.cut_tiers[1..]): the last visible hit of the objects
  /// at each tier's level and above (tier 0 is `depth`, the focus's).
  std::vector<FootprintDepth> tiers;
  std::vector<std::uint64_t> coverage;  ///< at half resolution, one bit per object
  int coverage_width = 0;
  int coverage_height = 0;
};

/// Footprint pass: the focus bricks' projected boxes (fast cut-out, Sec. 4.4) or rays over the
/// focus bricks; coverage rays at half resolution when AImC needs every object's footprint.
/// `candidates` is scratch (pixels a focus brick projects to).
void footprintPass(const FrameContext& f, Footprint& fp, std::vector<std::uint8_t>& candidates);

/// One cut-out buffer's scratch: buildCutout's temporaries and the smoothing's output.
struct CutoutScratch {
  CutoutWorkspace work;
  std::vector<float> smooth;
};

/// Cut-out pass (Eq. 4.2): the cut depth, importance, wall direction and distance per pixel;
/// a 5 x 5 smoothing of the blocky brick cut with the fast cut-out. The focus's buffer and
/// each importance tier's are built in parallel, one scratch each.
void cutoutPass(const FrameContext& f, const Footprint& fp, CutoutBuffer& cut,
                std::vector<CutoutBuffer>& tierCuts, std::vector<CutoutScratch>& scratch);

/// The fast cut-out's smoothing of a blocky brick cut (Sec. 4.4): every finite depth becomes
/// the mean of the finite depths in its 5 x 5 box (indices clamped to the image); infinite ones
/// stay. `smooth` and the workspace's row sums are scratch.
void smoothCut(CutoutBuffer& cut, std::vector<float>& smooth, CutoutWorkspace& work);

/// Scratch of the importance pass, kept between frames.
struct SparsenessWork {
  std::vector<float> weight;
  std::vector<float> half;
  std::vector<bool> seed;
  std::vector<int> nearest, row;  // the nearest-seed transform's output and scratch
  // The full-resolution levels' grid and the half-resolution window last written there (every
  // level outside it is 1).
  int written_width = 0;
  int written_height = 0;
  PixelWindow written;
};

/// Importance pass (Eq. 4.1): S_o per pixel and object (pixels x objects) from the coverage,
/// dilated with a linear fall-off for image-space AImC.
void importancePass(const FrameContext& f, const Footprint& fp, SparsenessWork& work,
                    std::vector<float>& sparse);

/// What the main cast writes: the image and, when asked, per-pixel visibility and the
/// occluding context local VPImC rescales.
struct CastTargets {
  RgbaImage image;
  std::vector<float> pixel_visibility;     ///< pixels x objects (visibility pass)
  std::vector<float> occluder_visibility;  ///< pixels x objects (local VPImC)
  std::vector<Rgba> occluder;              ///< per pixel (local VPImC)
};

/// Main cast: every pixel's ray, through the DVR kernel when the scene allows it, else the
/// general per-sample loop (styles, sparseness schemes, two-level segments, visibility, local
/// VPImC's occluder). `cut` is read when the plan has a cut depth or a halo; `sparse` when
/// it has the importance pass. Adds its counters to `st`.
void mainCastPass(const FrameContext& f, const CutoutBuffer& cut,
                  const std::vector<CutoutBuffer>& tierCuts, const std::vector<float>& sparse,
                  CastTargets& out, RenderStats& st);

/// Local VPImC (Eq. 5.1): the occluding context over the footprint rescaled to S_o and
/// composited over the image; visibility follows.
void localVpimcPass(const FrameContext& f, const CutoutBuffer& cut, CastTargets& out,
                    LocalVpimcStats& stats);

/// Visibility pass (Sec. 5.1): per object the sum of its per-pixel visibility and its area.
std::vector<ObjectVisibility> visibilityPass(const FrameContext& f, const CastTargets& out);

/// Halo pass: a band of `halo_width_px` around the footprint blended towards the halo colour.
void haloPass(const FrameContext& f, const CutoutBuffer& cut, int downsample, RgbaImage& image);

}  // namespace idv::importance::detail
