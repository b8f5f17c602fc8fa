#include <algorithm>
#include <cmath>

#include "GeneralRay.h"

namespace idv::importance::detail {

Vec3 CastSetup::wallNormal(std::size_t pix, double slope) const {
  const Vec3 u =
      static_cast<double>(cut.dir_x[pix]) * right + static_cast<double>(-cut.dir_y[pix]) * up;
  return normalized((1.0 / slope) * u + view);
}

void castGeneralRay(const FrameContext& fc, const CastSetup& setup, int x, int y, const IndexRay& r,
                    Rgba& acc, CastTargets& targets, Counters& c) {
  const PreparedScene& P = fc.P;
  const Scene& scene = fc.scene;
  const RenderOptions& options = fc.options;
  const CutoutBuffer& cut = setup.cut;
  const std::vector<float>& sparse = setup.sparse;
  const Compositing mode = setup.mode;
  const bool cutActive = setup.cut_active;
  const bool twoLevel = setup.two_level;
  const bool wantVisibility = setup.visibility;
  const bool localVp = setup.local_vpimc;
  const bool skip = options.skip_empty_space;
  const bool fastGradients = scene.effects.fast_gradients;
  const Vec3& viewDir = setup.view;
  const float step = P.step;
  const std::size_t nObj = scene.objects.size();
  const std::size_t pix = pixelIndex(x, y, fc.width());
  auto wallNormal = [&](std::size_t p) { return setup.wallNormal(p, scene.effects.cutout_slope); };
  // Brick skipping: advance t past the current brick when it is empty.
  auto brickExit = [](const IndexRay& ray, float t) { return t + distanceToBrickExit(ray, t); };
  const float cutDepth = cutActive ? cut.depth[pix] : -kInf;
  const bool mimp =
      cutActive && (mode == Compositing::MImPCylindrical || mode == Compositing::MImPConical);
  const float cutImportance = cutActive ? cut.importance[pix] : 0.0f;
  // Segment state for two-level rendering.
  int segObj = -1;
  Style segStyle = Style::DVR;
  Rgba seg{};
  float segMax = -kInf, segSumTau = 0.0f, segSumV = 0.0f, segPrev = -kInf, segLocal = -kInf;
  int segN = 0;
  bool segDone = false;
  float segS = 1.0f;
  auto closeSegment = [&]() {
    if (segObj < 0) {
      return;
    }
    const SceneObject& so = scene.objects[static_cast<std::size_t>(segObj)];
    Rgba out = seg;
    auto fromValue = [&](float v, float alpha) {
      const TfPoint tp = so.tf.evaluate(static_cast<double>(v));
      const float a = std::clamp(alpha, 0.0f, 1.0f) * segS;
      return Rgba{static_cast<float>(tp.r) * a, static_cast<float>(tp.g) * a,
                  static_cast<float>(tp.b) * a, a};
    };
    if (segStyle == Style::MIP && segN > 0) {
      out = fromValue(segMax,
                      static_cast<float>(so.tf.evaluate(static_cast<double>(segMax)).opacity));
    } else if (segStyle == Style::LocalMIP && segN > 0) {
      const float v = segLocal > -kInf ? segLocal : segMax;
      out = fromValue(v, static_cast<float>(so.tf.evaluate(static_cast<double>(v)).opacity));
    } else if (segStyle == Style::Summation && segN > 0) {
      out = fromValue(segSumV / static_cast<float>(segN), 1.0f - std::exp(-segSumTau));
    }
    if (wantVisibility) {
      targets.pixel_visibility[pix * nObj + static_cast<std::size_t>(segObj)] +=
          (1.0f - acc.a) * out.a;
    }
    compositeBehind(acc, out);
    ++c.segments;
    segObj = -1;
  };
  // Samples at t0 + (k + u) step; each stands for [t - step/2, t + step/2] clipped to the
  // volume, so the first and last carry their true lengths (opacity-corrected below).
  const float jitter = firstSampleOffset(options, x, y);
  float covered = r.t0;  // the samples' intervals tile [t0, t1] exactly
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): t is distance along the ray
  for (float t = r.t0 + jitter * step; t - 0.5f * step < r.t1; t += step) {
    const float px = r.ox + t * r.dx, py = r.oy + t * r.dy, pz = r.oz + t * r.dz;
    const std::size_t brick = P.brickIndex(px, py, pz);
    if (skip && (P.brickFlags[brick] & kBrickEmpty)) {
      if (twoLevel) {
        closeSegment();
      }
      const float te = brickExit(r, t);
      t += std::floor((te - t) / step) * step;
      covered = std::min(t + 0.5f * step, r.t1);  // empty space: nothing to composite
      ++c.skipped;
      continue;
    }
    if (skip && mimp && t < cutDepth && P.brickTopImportance[brick] < cutImportance) {
      // Leap the cut: every object visible in this brick is less important than the
      // cut, so its samples up to the brick's exit or the cut, whichever is first, are
      // cut. They are counted, not visited.
      if (twoLevel) {
        closeSegment();
      }
      const float target = std::min(brickExit(r, t), cutDepth);
      const float n = std::max(1.0f, std::ceil((target - t) / step));
      c.cut += static_cast<std::uint64_t>(n);
      t += (n - 1.0f) * step;  // the loop's step lands on the first sample past target
      covered = std::min(t + 0.5f * step, r.t1);
      continue;
    }
    ++c.samples;
    // Each sample stands for the ray from the end of the previous one to half a step
    // beyond it (clipped to the volume): first and last carry their true lengths.
    const float intervalEnd = std::min(t + 0.5f * step, r.t1);
    const float len = intervalEnd - covered;
    covered = intervalEnd;
    const std::uint8_t owner = P.brickObject[brick];
    const int o = owner == 255 ? P.objectAt(px, py, pz) : static_cast<int>(owner) - 1;
    if (o < 0) {
      if (twoLevel) {
        closeSegment();
      }
      continue;
    }
    const auto uo = static_cast<std::size_t>(o);
    const SceneObject& so = scene.objects[uo];
    // Level of sparseness of this sample.
    float S = 1.0f;
    const bool inFront = t < cutDepth && P.importance[uo] < cutImportance;
    if (mode == Compositing::MImPCylindrical || mode == Compositing::MImPConical) {
      if (inFront) {
        ++c.cut;
        if (twoLevel) {
          closeSegment();
        }
        continue;
      }
    } else if (mode == Compositing::AImCImage) {
      S = sparse[pix * nObj + uo];
    } else if (mode == Compositing::AImCObject) {
      S = inFront ? sparse[pix * nObj + uo] : 1.0f;
    }
    const bool toOccluder = localVp && inFront;
    Style style = so.style;
    if (so.sparseness == Sparseness::Style && mode != Compositing::None) {
      style = S < 0.5f ? so.sparse_style : so.style;
      S = 1.0f;
    }
    if (so.sparseness == Sparseness::ScreenDoor && S < 1.0f) {
      const int period = S <= 1e-3f ? 0 : std::max(1, static_cast<int>(std::lround(1.0f / S)));
      const long i = std::lround(px), j = std::lround(py), k = std::lround(pz);
      const int on = period == 0 ? 0 : (i % period == 0) + (j % period == 0) + (k % period == 0);
      if (on < 2) {
        continue;
      }
      S = 1.0f;
    }
    if (so.sparseness == Sparseness::Thinning && S < 1.0f) {
      // Keep the voxels whose gradient (then curvature) rank is in the top fraction S.
      const Size3& n3 = P.objects.size();
      const auto ri = std::clamp<std::int64_t>(std::lround(px), 0, n3.x - 1);
      const auto rj = std::clamp<std::int64_t>(std::lround(py), 0, n3.y - 1);
      const auto rk = std::clamp<std::int64_t>(std::lround(pz), 0, n3.z - 1);
      if (static_cast<float>(P.thinningRank[uo].at(ri, rj, rk)) < 255.0f * (1.0f - S)) {
        continue;
      }
      S = 1.0f;
    }
    if (S <= 0.0f) {
      continue;
    }
    const VolumeView& vol = P.views[static_cast<std::size_t>(so.volume)];
    float g3[3] = {0.0f, 0.0f, 0.0f};
    const bool wantFastGradient = fastGradients && (so.shaded || style == Style::Contour);
    const float v = vol.sample(px, py, pz, wantFastGradient ? g3 : nullptr);
    Rgba s = P.tables[uo].at(v);
    if (std::abs(len - step) > 1e-3f * step && s.a > 0.0f) {
      const float a2 = 1.0f - std::pow(1.0f - std::min(s.a, 0.999999f), len / step);
      const float f = a2 / s.a;
      s = {s.r * f, s.g * f, s.b * f, a2};
    }
    const bool needsGradient =
        (so.shaded && (style == Style::DVR || style == Style::Contour) && s.a > 0.0f) ||
        (style == Style::Contour && s.a > 0.0f);
    Vec3 normal{0, 0, 0};
    float gradMag = 0.0f;
    if (needsGradient) {
      ++c.gradients;
      if (!fastGradients) {
        // Central differences, cached per brick (prepare makes the cache whenever the
        // plan needs gradients and they are not the cell's own).
        float lanes[4];
        P.gradients[static_cast<std::size_t>(so.volume)].at(px, py, pz, lanes);
        g3[0] = lanes[1];
        g3[1] = lanes[2];
        g3[2] = lanes[3];
      }
      const Vec3 gl = P.gradientToLps * Vec3{static_cast<double>(g3[0]), static_cast<double>(g3[1]),
                                             static_cast<double>(g3[2])};
      gradMag = static_cast<float>(norm(gl));
      normal = gradMag > 1e-6f ? (1.0 / static_cast<double>(gradMag)) * gl : Vec3{0, 0, 0};
      // Just behind a cut-out wall the wall's normal takes over from the gradient.
      if (cutActive && so.shaded && P.importance[uo] < cutImportance &&
          cut.distance_px[pix] > 0.0f && std::isfinite(cutDepth) && t >= cutDepth &&
          static_cast<double>(t) < static_cast<double>(cutDepth) + scene.effects.wall_layer_mm) {
        const Vec3 wall = wallNormal(pix);
        const double w = static_cast<double>(t - cutDepth) / scene.effects.wall_layer_mm;
        normal = normalized((1.0 - w) * wall + w * normal);
      }
    }
    if (style == Style::Contour) {
      const float gn = std::min(1.0f, gradMag * P.gradientScale);
      const float m =
          static_cast<float>(so.contour_kgc + so.contour_kgs * std::pow(gn, so.contour_kge));
      const float a2 = std::clamp(s.a * m, 0.0f, 1.0f);
      const float f = s.a > 0.0f ? a2 / s.a : 0.0f;
      s = {s.r * f, s.g * f, s.b * f, a2};
    }
    if (so.shaded && (style == Style::DVR || style == Style::Contour) && s.a > 0.0f) {
      const double nl =
          std::max(0.0, dot(normal, viewDir));  // one-sided: N = -grad f faces the eye
      if (scene.effects.tone_shading) {
        const float k = static_cast<float>(0.5 * (1.0 + nl));
        const float br = s.r / s.a, bg = s.g / s.a, bb = s.b / s.a;
        s.r = s.a * (k * (0.3f + 0.5f * br) + (1 - k) * (0.25f * br));
        s.g = s.a * (k * (0.3f + 0.5f * bg) + (1 - k) * (0.25f * bg));
        s.b = s.a * (k * (0.5f * bb) + (1 - k) * (0.55f + 0.25f * bb));
      } else {
        detail::shadeWithNl(s, static_cast<float>(nl));  // the kernel's Phong model
      }
    }
    if (S < 1.0f) {
      if (so.sparseness == Sparseness::OpacitySaturation && s.a > 0.0f) {
        const float gray = 0.3f * s.r + 0.59f * s.g + 0.11f * s.b;
        s.r = gray + S * (s.r - gray);
        s.g = gray + S * (s.g - gray);
        s.b = gray + S * (s.b - gray);
      }
      s = {s.r * S, s.g * S, s.b * S, s.a * S};
    }
    if (toOccluder) {
      // Local VPImC: the occluding context, composited on its own (DVR) and rescaled
      // after the cast; it does not stop the ray.
      if (s.a > 0.0f) {
        Rgba& occ = targets.occluder[pix];
        targets.occluder_visibility[pix * nObj + uo] += (1.0f - occ.a) * s.a;
        compositeBehind(occ, s);
      }
      continue;
    }
    if (!twoLevel) {
      if (s.a <= 0.0f) {
        continue;
      }
      if (wantVisibility) {
        targets.pixel_visibility[pix * nObj + uo] += (1.0f - acc.a) * s.a;
      }
      compositeBehind(acc, s);
      if (acc.a >= kEarlyTerminationOpacity) {
        ++c.early;
        break;
      }
      continue;
    }
    // Two-level: a change of object or style closes the segment.
    if (o != segObj || style != segStyle) {
      closeSegment();
      segObj = o;
      segStyle = style;
      seg = {};
      segMax = -kInf;
      segSumTau = segSumV = 0.0f;
      segPrev = segLocal = -kInf;
      segN = 0;
      segDone = false;
      segS = S;
    }
    ++segN;
    switch (style) {
      case Style::DVR:
      case Style::Contour:
        if (s.a > 0.0f) {
          compositeBehind(seg, s);
        }
        break;
      case Style::MIP:
        segMax = std::max(segMax, v);
        break;
      case Style::Summation:
        segSumV += v;
        segSumTau +=
            -std::log(std::max(1e-6f, 1.0f - std::min(s.a / std::max(S, 1e-6f), 0.999999f)));
        break;
      case Style::LocalMIP:
        segMax = std::max(segMax, v);
        if (!segDone && segPrev > -kInf && v < segPrev &&
            static_cast<double>(segPrev) >= so.local_mip_threshold) {
          segLocal = segPrev;
          segDone = true;
        }
        segPrev = v;
        break;
    }
    if (acc.a + (1.0f - acc.a) * seg.a >= kEarlyTerminationOpacity) {
      closeSegment();
      ++c.early;
      break;
    }
  }
  if (twoLevel) {
    closeSegment();
  }
}

}  // namespace idv::importance::detail
