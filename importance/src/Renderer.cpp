#include "idv/importance/Renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <variant>

#include "FramePasses.h"
#include "IndexRay.h"
#include "PreparedScene.h"
#include "idv/core/Errors.h"
#include "idv/importance/LabelDrawing.h"
#include "idv/importance/LabelLayout.h"

namespace idv::importance {

namespace {

using detail::IndexRay;
using detail::toIndexRay;
using detail::VolumeView;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Runs one pass and records its time.
template <typename Fn>
void timed(RenderStats& st, Pass pass, Fn fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  st.plan.push_back({pass, msSince(t0)});
}

}  // namespace

/// The per-frame buffers (footprint, cut-out, levels of sparseness, cast targets), kept for the
/// next frame: vectors that keep their capacity keep their pages, where fresh multi-megabyte
/// buffers would be faulted in again on every frame (measured: 21 -> 3 ms for a 512^2 cut-out).
struct Renderer::Frame {
  detail::Footprint fp;
  std::vector<std::uint8_t> focusCandidate;
  CutoutBuffer cut;
  std::vector<CutoutBuffer> tierCuts;             // MImP's lower importance tiers
  std::vector<detail::CutoutScratch> cutScratch;  // per cut-out buffer (focus, then tiers)
  detail::SparsenessWork sparseWork;
  std::vector<float> sparse;
  detail::CastTargets cast;
  std::optional<std::vector<LabelRequest>> labels;  // the focus objects' centres, found once
};

Renderer::Renderer(Scene scene) : scene_(std::move(scene)) {
  scene_.validate();
  plan_ = RenderPlan::build(scene_);
  if (plan_.footprint_all_objects && scene_.objects.size() > 64) {
    throw InputError("scene: average importance compositing supports at most 64 objects");
  }
}

Renderer::~Renderer() = default;

void Renderer::prepare(RenderStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  prepared_ =
      reuse_ ? detail::prepareScene(scene_, plan_, *reuse_) : detail::prepareScene(scene_, plan_);
  reuse_.reset();
  if (stats != nullptr) {
    stats->plan.push_back({Pass::Prepare, msSince(t0)});
  }
}

void Renderer::setOpacityScales(const std::vector<double>& scales) {
  if (scales.size() != scene_.objects.size()) {
    throw InputError("setOpacityScales: one scale per object (" +
                     std::to_string(scene_.objects.size()) + "), got " +
                     std::to_string(scales.size()));
  }
  bool crossesZero = false;
  for (std::size_t o = 0; o < scales.size(); ++o) {
    if (!(scales[o] >= 0.0) || !std::isfinite(scales[o])) {
      throw InputError("setOpacityScales: scales must be finite and >= 0");
    }
    crossesZero = crossesZero || ((scales[o] == 0.0) != (scene_.objects[o].opacity_scale == 0.0));
    scene_.objects[o].opacity_scale = scales[o];
  }
  if (!prepared_) {
    return;
  }
  if (crossesZero) {
    // The empty-space grids change; the gradients (of the same voxels) do not.
    reuse_ = std::make_unique<std::vector<detail::VolumeGradients>>(prepared_->gradients);
    prepared_.reset();
    return;
  }
  for (std::size_t o = 0; o < scales.size(); ++o) {
    const SceneObject& obj = scene_.objects[o];
    const VolumeView& v = prepared_->views[static_cast<std::size_t>(obj.volume)];
    prepared_->tables[o] =
        TfTable(detail::scaledOpacity(obj.tf, obj.opacity_scale), static_cast<double>(v.lo),
                static_cast<double>(v.hi), prepared_->step);
  }
}

void Renderer::reuseGradients(const Renderer& previous) {
  const std::vector<detail::VolumeGradients>* from =
      previous.prepared_ ? &previous.prepared_->gradients : previous.reuse_.get();
  if (from == nullptr || prepared_) {
    return;
  }
  // Only the caches of this scene's volumes: another study's would keep its voxels alive.
  auto kept = std::make_unique<std::vector<detail::VolumeGradients>>();
  for (const detail::VolumeGradients& g : *from) {
    const bool ours = std::any_of(scene_.volumes.begin(), scene_.volumes.end(), [&](const auto& v) {
      return std::visit([&](const auto& vol) { return g.owner.get() == vol.get(); }, v);
    });
    if (ours && (g.i16 || g.f32)) {
      kept->push_back(g);
    }
  }
  if (!kept->empty()) {
    reuse_ = std::move(kept);
  }
}

std::optional<PickResult> Renderer::pick(const Camera& camera, double x, double y,
                                         float min_alpha) {
  if (!prepared_) {
    prepare(nullptr);
  }
  const detail::PreparedScene& P = *prepared_;
  const Geometry& g = scene_.geometry();
  const Ray ray = camera.ray(x, y);
  const IndexRay r = toIndexRay(g, ray);
  if (!r.hit) {
    return std::nullopt;
  }
  std::optional<PickResult> best;
  float bestImportance = -1.0f;
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): t is distance along the ray
  for (float t = r.t0; t < r.t1; t += P.step) {
    const float ix = r.ox + t * r.dx;
    const float iy = r.oy + t * r.dy;
    const float iz = r.oz + t * r.dz;
    const int o = P.objectAt(ix, iy, iz);
    if (o < 0 || P.importance[static_cast<std::size_t>(o)] <= bestImportance) {
      continue;
    }
    const SceneObject& so = scene_.objects[static_cast<std::size_t>(o)];
    const float v = P.views[static_cast<std::size_t>(so.volume)].sample(ix, iy, iz);
    if (P.tables[static_cast<std::size_t>(o)].at(v).a < min_alpha) {
      continue;
    }
    bestImportance = P.importance[static_cast<std::size_t>(o)];
    best = PickResult{g.indexToLps(Vec3{static_cast<double>(ix), static_cast<double>(iy),
                                        static_cast<double>(iz)}),
                      o, static_cast<double>(t)};
  }
  return best;
}

RgbaImage Renderer::render(const Camera* cameraIn, RenderStats* stats, const RenderOptions& options,
                           RenderBuffers* buffers) {
  RenderStats local;
  RenderStats& st = stats != nullptr ? *stats : local;
  st = RenderStats{};
  if (!prepared_) {
    prepare(&st);
  } else {
    st.plan.push_back({Pass::Prepare, 0.0});  // cached: only the camera changed
  }
  Camera camera = cameraIn != nullptr ? *cameraIn : scene_.camera;
  camera.validate();
  const int ds = std::max(1, options.downsample);
  camera.width = std::max(1, camera.width / ds);
  camera.height = std::max(1, camera.height / ds);
  const detail::PixelRays rays(camera, scene_.geometry());  // after the downsampled size is set
  const detail::FrameContext f{scene_, plan_, *prepared_, camera, rays, options};
  if (!frame_) {
    frame_ = std::make_unique<Frame>();
  }
  Frame& fr = *frame_;

  if (plan_.has(Pass::Footprint)) {
    timed(st, Pass::Footprint, [&] { detail::footprintPass(f, fr.fp, fr.focusCandidate); });
  }
  if (plan_.has(Pass::Cutout)) {
    timed(st, Pass::Cutout,
          [&] { detail::cutoutPass(f, fr.fp, fr.cut, fr.tierCuts, fr.cutScratch); });
    // MImP's importance tiers: each tier's importance and footprint.
    for (std::size_t k = 0; k < plan_.cut_tiers.size(); ++k) {
      const FootprintDepth& d = k == 0 ? fr.fp.depth : fr.fp.tiers[k - 1];
      const auto pixels = std::count_if(d.last_hit.begin(), d.last_hit.end(),
                                        [](float h) { return std::isfinite(h); });
      st.cut_tiers.push_back(
          {static_cast<double>(plan_.cut_tiers[k]), static_cast<std::int64_t>(pixels)});
    }
    if (buffers != nullptr) {
      buffers->cut_depth = fr.cut.depth;
    }
  }
  if (!plan_.has(Pass::Importance)) {
    fr.sparse.clear();  // the main cast reads no levels of sparseness
  } else {
    timed(st, Pass::Importance,
          [&] { detail::importancePass(f, fr.fp, fr.sparseWork, fr.sparse); });
    if (buffers != nullptr) {
      buffers->sparseness = fr.sparse;
      buffers->objects = static_cast<int>(scene_.objects.size());
    }
  }
  timed(st, Pass::MainCast,
        [&] { detail::mainCastPass(f, fr.cut, fr.tierCuts, fr.sparse, fr.cast, st); });
  if (plan_.has(Pass::VpimcLocal)) {
    timed(st, Pass::VpimcLocal,
          [&] { detail::localVpimcPass(f, fr.cut, fr.cast, st.local_vpimc); });
  }
  if (plan_.has(Pass::Visibility)) {
    timed(st, Pass::Visibility, [&] { st.objects = detail::visibilityPass(f, fr.cast); });
    if (buffers != nullptr) {
      buffers->visibility = fr.cast.pixel_visibility;
      buffers->objects = static_cast<int>(scene_.objects.size());
    }
  }
  if (plan_.has(Pass::Halo)) {
    timed(st, Pass::Halo, [&] { detail::haloPass(f, fr.cut, ds, fr.cast.image); });
  }
  if (plan_.has(Pass::Labels) && ds == 1) {  // text on a preview would be unreadable
    timed(st, Pass::Labels, [&] {
      if (!fr.labels) {
        fr.labels = focusLabels(scene_);
      }
      // Around what the picture shows (the volume's box may fill the image).
      const PixelBox avoid =
          contentBox(fr.cast.image).value_or(projectedBox(camera, scene_.geometry()));
      const std::vector<PlacedLabel> placed =
          layoutLabels(*fr.labels, camera, avoid, labelTextSize());
      drawLabels(fr.cast.image, placed);
      st.labels = static_cast<int>(placed.size());
    });
  }
  return std::move(fr.cast.image);
}

}  // namespace idv::importance
