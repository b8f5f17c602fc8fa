#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "GeneralRay.h"

namespace idv::importance::detail {

void mainCastPass(const FrameContext& f, const CutoutBuffer& cut,
                  const std::vector<CutoutBuffer>& tierCuts, const std::vector<float>& sparse,
                  CastTargets& out, RenderStats& st) {
  const PreparedScene& P = f.P;
  const Scene& scene = f.scene;
  const RenderPlan& plan = f.plan;
  const Camera& camera = f.camera;
  const RenderOptions& options = f.options;
  const PixelRays& rays = f.rays;
  const int W = f.width();
  const int H = f.height();
  const float step = P.step;
  const std::size_t nObj = scene.objects.size();
  const bool skip = options.skip_empty_space;
  const bool cutActive = plan.cut_depth;
  out.image = RgbaImage(W, H);
  Vec3 right;
  Vec3 up;
  camera.basis(right, up);
  const Vec3 viewDir = camera.viewDirection();
  // The light: the view direction turned by the scene's azimuth and elevation (a headlight by
  // default; positive azimuth places it to the right, positive elevation above); the specular
  // term's half vector between it and the view.
  const double az = scene.effects.light_azimuth_deg * std::numbers::pi / 180.0;
  const double el = scene.effects.light_elevation_deg * std::numbers::pi / 180.0;
  const bool headlight = az == 0.0 && el == 0.0;
  const Vec3 lightDir =
      headlight ? viewDir
                : normalized(std::cos(el) * (std::cos(az) * viewDir - std::sin(az) * right) -
                             std::sin(el) * up);
  const Vec3 halfDir = headlight ? viewDir : normalized(lightDir + viewDir);
  const KernelLight light = detail::kernelLight(P.gradientToLps, lightDir, halfDir);
  auto gradientBricksBuilt = [&P] {
    std::uint64_t n = 0;
    for (const detail::VolumeGradients& vg : P.gradients) {
      n += vg.built();
    }
    return n;
  };
  const std::uint64_t builtBefore = gradientBricksBuilt();  // cached by earlier frames
  std::atomic<std::uint64_t> aSamples{0}, aRays{0}, aEarly{0}, aSkipped{0}, aGrad{0}, aCut{0},
      aCells{0}, aSeg{0};
  const bool twoLevel = plan.two_level;
  const Compositing mode = plan.focus.empty() || scene.compositing == Compositing::VPImCGlobal
                               ? Compositing::None
                               : scene.compositing;
  // Visibility (Sec. 5.1): per pixel and object, the opacity the object adds after what lies
  // in front. Local VPImC (Eq. 5.1) composites the context in front of the focus separately
  // (occluder) and rescales it after the cast.
  const bool wantVisibility = plan.visibility;
  const bool localVp = mode == Compositing::VPImCLocal;
  const std::size_t nPix = f.pixels();
  out.pixel_visibility.assign(wantVisibility ? nPix * nObj : 0, 0.0f);
  out.occluder_visibility.assign(localVp ? nPix * nObj : 0, 0.0f);
  out.occluder.assign(localVp ? nPix : 0, Rgba{});
  // MImP's importance tiers (nested cut-aways); the other modes cut at the focus alone.
  const bool mimpTiers = mode == Compositing::MImPCylindrical || mode == Compositing::MImPConical;
  const std::vector<CutoutBuffer> noTiers;
  const CastSetup setup{mode,
                        cutActive,
                        cut,
                        mimpTiers ? tierCuts : noTiers,
                        sparse,
                        twoLevel,
                        wantVisibility,
                        localVp,
                        right,
                        up,
                        viewDir,
                        lightDir,
                        halfDir};
  // Plain DVR runs the dedicated kernel: one volume, one shading choice, no importance effect.
  const bool kernelShaded = scene.objects.front().shaded;
  // The kernel covers DVR-style objects with opacity sparseness (shaded cut-out walls
  // included); every other style or scheme takes the general loop.
  bool plainDvr = !twoLevel && !scene.effects.tone_shading && !wantVisibility && !localVp &&
                  !options.general_loop;
  for (const SceneObject& o : scene.objects) {
    plainDvr = plainDvr && o.style == Style::DVR && o.volume == scene.objects.front().volume &&
               o.shaded == kernelShaded &&
               (mode == Compositing::None || o.sparseness == Sparseness::Opacity);
  }
  const VolumeView& kernelVolume = P.views[static_cast<std::size_t>(scene.objects.front().volume)];
  const detail::VolumeGradients& kernelGradients =
      P.gradients[static_cast<std::size_t>(scene.objects.front().volume)];
  forEachTile(W, H, options.threads, options.cancel, [&](int x0, int y0, int x1, int y1) {
    Counters c;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const std::size_t pix = pixelIndex(x, y, W);
        const IndexRay r = rays.at(x, y);
        Rgba acc{};
        ++c.rays;
        if (!r.hit) {
          out.image.pixels[pix] = acc;
          continue;
        }
        if (plainDvr) {
          const float jit = firstSampleOffset(options, x, y);
          KernelPixel kp;
          if (cutActive) {
            setPixelCut(kp, cut, mimpTiers ? tierCuts : noTiers, pix);
            // Shaded: the wall just behind the cut takes the wall's normal (general loop: the
            // same blend in double precision).
            if (kernelShaded && cut.distance_px[pix] > 0.0f && std::isfinite(kp.cut_depth)) {
              const Vec3 wall = setup.wallNormal(pix, scene.effects.cutout_slope);
              kp.wall = true;
              kp.wall_layer = static_cast<float>(scene.effects.wall_layer_mm);
              detail::gradientSpace(P.gradientToLps, wall, kp.wall_x, kp.wall_y, kp.wall_z);
              kp.wall_dot_light = static_cast<float>(dot(wall, lightDir));
              kp.wall_dot_half = static_cast<float>(dot(wall, halfDir));
            }
          }
          // A pixel whose levels are all 1 composites as plain DVR does (and takes its loop).
          bool allDense = true;
          if (!sparse.empty()) {
            kp.sparse = &sparse[pix * nObj];
            for (std::size_t o = 0; o < nObj; ++o) {
              allDense = allDense && kp.sparse[o] >= 1.0f;
            }
          }
          auto run = [&](auto tag, auto shadedTag, auto modeTag) {
            using T = decltype(tag);
            const T* d = nullptr;
            if constexpr (std::is_same_v<T, std::int16_t>) {
              d = kernelVolume.i16;
            } else {
              d = kernelVolume.f32;
            }
            castDvrRay<T, decltype(shadedTag)::value, decltype(modeTag)::value>(
                r, step, jit, kernelVolume, d, P, light, skip, kernelGradients.get<T>(), kp, acc,
                c);
          };
          auto withMode = [&](auto tag, auto shadedTag) {
            switch (mode) {
              case Compositing::MImPCylindrical:
              case Compositing::MImPConical:
                run(tag, shadedTag, std::integral_constant<KernelMode, KernelMode::Cut>{});
                break;
              case Compositing::AImCImage:
              case Compositing::AImCObject:
                if (allDense) {
                  run(tag, shadedTag, std::integral_constant<KernelMode, KernelMode::Plain>{});
                } else if (mode == Compositing::AImCImage) {
                  run(tag, shadedTag, std::integral_constant<KernelMode, KernelMode::Sparse>{});
                } else {
                  run(tag, shadedTag,
                      std::integral_constant<KernelMode, KernelMode::SparseInFront>{});
                }
                break;
              case Compositing::None:
              case Compositing::VPImCLocal:   // never here: local VPImC takes the general loop
              case Compositing::VPImCGlobal:  // plain casts between opacity updates
                run(tag, shadedTag, std::integral_constant<KernelMode, KernelMode::Plain>{});
                break;
            }
          };
          auto withShading = [&](auto tag) {
            kernelShaded ? withMode(tag, std::true_type{}) : withMode(tag, std::false_type{});
          };
          kernelVolume.i16 != nullptr ? withShading(std::int16_t{}) : withShading(float{});
          out.image.pixels[pix] = acc;
          continue;
        }
        castGeneralRay(f, setup, x, y, r, acc, out, c);
        out.image.pixels[pix] = acc;
      }
    }
    aSamples += c.samples;
    aRays += c.rays;
    aEarly += c.early;
    aSkipped += c.skipped;
    aGrad += c.gradients;
    aCut += c.cut;
    aCells += c.cells;
    aSeg += c.segments;
  });
  st.samples = aSamples;
  st.rays = aRays;
  st.rays_terminated_early = aEarly;
  st.bricks_skipped = aSkipped;
  st.gradient_evaluations = aGrad;
  st.samples_cut = aCut;
  st.cells_skipped = aCells;
  st.segments = aSeg;
  st.gradient_bricks_built = gradientBricksBuilt() - builtBefore;
}

}  // namespace idv::importance::detail
