#include <algorithm>
#include <cmath>

#include "GeneralRay.h"
#include "Sparseness.h"

namespace idv::importance::detail {

namespace {

/// What one object's ray segment gathered in one style (two-level rendering, Sec. 3.3).
struct StyleAccumulator {
  Style style = Style::DVR;
  Rgba dvr{};           // DVR, Contour: composited front to back
  float max = -kInf;    // MIP, LocalMIP
  float prev = -kInf;   // LocalMIP: the previous value
  float local = -kInf;  // LocalMIP: the first local maximum above the threshold
  bool done = false;
  float integral = 0.0f;  // Summation: the normalised value times the length, mm
  int n = 0;

  void start(Style s) {
    *this = StyleAccumulator{};
    style = s;
  }

  /// One sample: `s` its colour in this style (DVR-like styles), `v` its value, `len` the mm
  /// of ray it stands for.
  void add(const Rgba& s, float v, float len, const SceneObject& so, const SummationMap& sum) {
    ++n;
    switch (style) {
      case Style::DVR:
      case Style::Contour:
        if (s.a > 0.0f) {
          compositeBehind(dvr, s);
        }
        break;
      case Style::MIP:
        max = std::max(max, v);
        break;
      case Style::Summation:
        integral += std::clamp((v - sum.lo) * sum.inv_range, 0.0f, 1.0f) * len;
        break;
      case Style::LocalMIP:
        max = std::max(max, v);
        if (!done && prev > -kInf && v < prev &&
            static_cast<double>(prev) >= so.local_mip_threshold) {
          local = prev;
          done = true;
        }
        prev = v;
        break;
    }
  }

  /// The segment's premultiplied colour. DVR-like styles: their composite. MIP and local MIP:
  /// the transfer function at the value chosen, its opacity times S. Summation: the integral
  /// over the normalising length, I in [0, 1], as grey (I, I, I) with opacity I, or the
  /// transfer function's colour at the value I maps back to; times S.
  [[nodiscard]] Rgba result(const SceneObject& so, const SummationMap& sum, float S) const {
    if (style == Style::DVR || style == Style::Contour || n == 0) {
      return dvr;
    }
    auto fromValue = [&](float value, float alpha) {
      const TfPoint tp = so.tf.evaluate(static_cast<double>(value));
      const float a = std::clamp(alpha, 0.0f, 1.0f) * S;
      return Rgba{static_cast<float>(tp.r) * a, static_cast<float>(tp.g) * a,
                  static_cast<float>(tp.b) * a, a};
    };
    if (style == Style::Summation) {
      const float i = std::clamp(integral * sum.inv_length, 0.0f, 1.0f);
      if (so.summation_grey) {
        const float a = i * S;
        return {a, a, a, a};
      }
      return fromValue(sum.lo + i / sum.inv_range, i);
    }
    const float value = style == Style::LocalMIP && local > -kInf ? local : max;
    return fromValue(value, static_cast<float>(so.tf.evaluate(static_cast<double>(value)).opacity));
  }
};

}  // namespace

void setPixelCut(KernelPixel& kp, const CutoutBuffer& cut, const std::vector<CutoutBuffer>& tiers,
                 std::size_t pix) {
  kp.cut_depth = cut.depth[pix];
  kp.cut_importance = cut.importance[pix];
  if (tiers.empty()) {
    kp.tiers = 0;
    return;
  }
  kp.tiers = static_cast<int>(std::min<std::size_t>(tiers.size() + 1, 4));
  kp.tier_depth[0] = kp.cut_depth;
  kp.tier_importance[0] = kp.cut_importance;
  for (int k = 1; k < kp.tiers; ++k) {
    const CutoutBuffer& c = tiers[static_cast<std::size_t>(k - 1)];
    kp.tier_depth[k] = c.depth[pix];
    kp.tier_importance[k] = c.importance[pix];
  }
}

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
  KernelPixel tiers;  // MImP: the cut per importance (one tier, or nested tiers)
  if (mimp) {
    setPixelCut(tiers, cut, setup.tier_cuts, pix);
  }
  // Segment state for two-level rendering: the object, its style and, for Style sparseness
  // between the two styles, the sparse style's weight and its own accumulator.
  int segObj = -1;
  Style segStyle = Style::DVR;
  float segS = 1.0f;
  float segBlend = 0.0f;
  StyleAccumulator dense;
  StyleAccumulator sparseAcc;
  auto closeSegment = [&]() {
    if (segObj < 0) {
      return;
    }
    const auto so = static_cast<std::size_t>(segObj);
    Rgba out = dense.result(scene.objects[so], P.summation[so], segS);
    if (segBlend > 0.0f) {
      const Rgba other = sparseAcc.result(scene.objects[so], P.summation[so], segS);
      const float w = segBlend;
      out = {(1.0f - w) * out.r + w * other.r, (1.0f - w) * out.g + w * other.g,
             (1.0f - w) * out.b + w * other.b, (1.0f - w) * out.a + w * other.a};
    }
    if (wantVisibility) {
      targets.pixel_visibility[pix * nObj + so] += (1.0f - acc.a) * out.a;
    }
    compositeBehind(acc, out);
    ++c.segments;
    segObj = -1;
  };
  // A summation segment runs on over empty bricks (they add nothing to its integral, and
  // splitting it would composite its parts instead of adding them).
  auto closeAtEmptySpace = [&]() {
    if (twoLevel && !(segObj >= 0 && segStyle == Style::Summation && segBlend == 0.0f)) {
      closeSegment();
    }
  };
  float doorS = -1.0f;  // the screen door's plane fraction for the last S seen on this ray
  float doorQ = 1.0f;
  // Samples at t0 + (k + u) step; each stands for [t - step/2, t + step/2] clipped to the
  // volume, so the first and last carry their true lengths (opacity-corrected below).
  const float jitter = firstSampleOffset(options, x, y);
  float covered = r.t0;  // the samples' intervals tile [t0, t1] exactly
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): t is distance along the ray
  for (float t = r.t0 + jitter * step; t - 0.5f * step < r.t1; t += step) {
    const float px = r.ox + t * r.dx, py = r.oy + t * r.dy, pz = r.oz + t * r.dz;
    const std::size_t brick = P.brickIndex(px, py, pz);
    if (skip && (P.brickFlags[brick] & kBrickEmpty)) {
      closeAtEmptySpace();
      const float te = brickExit(r, t);
      t += std::floor((te - t) / step) * step;
      covered = std::min(t + 0.5f * step, r.t1);  // empty space: nothing to composite
      ++c.skipped;
      continue;
    }
    const float brickCut = mimp ? tiers.cutFor(P.brickTopImportance[brick]) : -kInf;
    if (skip && mimp && t < brickCut) {
      // Leap the cut: every object visible in this brick is less important than the
      // cut, so its samples up to the brick's exit or the cut, whichever is first, are
      // cut. They are counted, not visited.
      if (twoLevel) {
        closeSegment();
      }
      const float target = std::min(brickExit(r, t), brickCut);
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
    const bool inFront = mimp ? t < tiers.cutFor(P.importance[uo])
                              : t < cutDepth && P.importance[uo] < cutImportance;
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
    // Style as a level of sparseness: the dense style, the sparse one, or both blended.
    Style style = so.style;
    float blend = 0.0f;
    if (so.sparseness == Sparseness::Style && mode != Compositing::None) {
      blend = sparseStyleWeight(S);
      if (blend >= 1.0f) {
        style = so.sparse_style;
        blend = 0.0f;
      }
      S = 1.0f;
    }
    if (so.sparseness == Sparseness::ScreenDoor && S < 1.0f) {
      if (S != doorS) {
        doorS = S;
        doorQ = screenDoorPlaneFraction(S);
      }
      if (!screenDoorKeeps(std::lround(px), std::lround(py), std::lround(pz), doorQ)) {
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
    const Style other = blend > 0.0f ? so.sparse_style : style;  // the blend's second style
    const auto dvrLike = [](Style st) { return st == Style::DVR || st == Style::Contour; };
    const VolumeView& vol = P.views[static_cast<std::size_t>(so.volume)];
    float g3[3] = {0.0f, 0.0f, 0.0f};
    const bool contour = style == Style::Contour || other == Style::Contour;
    const bool wantFastGradient = fastGradients && (so.shaded || contour);
    const float v = vol.sample(px, py, pz, wantFastGradient ? g3 : nullptr);
    const TfTable& table = P.tables[uo];
    Rgba s = table.at(v);
    const float sampleLen = std::abs(len - step) > 1e-3f * step ? len : step;
    if (sampleLen != step && s.a > 0.0f) {
      const float a2 = 1.0f - std::pow(1.0f - std::min(s.a, 0.999999f), len / step);
      const float f = a2 / s.a;
      s = {s.r * f, s.g * f, s.b * f, a2};
    }
    const bool needsGradient =
        s.a > 0.0f && ((so.shaded && (dvrLike(style) || dvrLike(other))) || contour);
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
    // The sample in one style: contours modulate its opacity (Eq. 3.4), DVR-like styles are
    // shaded (Phong, or cool-to-warm over the whole N.L range [-1, 1]).
    const auto styled = [&](Style st) {
      Rgba q = s;
      if (st == Style::Contour) {
        const float gn = std::min(1.0f, gradMag * P.gradientScale);
        const float m =
            static_cast<float>(so.contour_kgc + so.contour_kgs * std::pow(gn, so.contour_kge));
        const float a2 = std::clamp(q.a * m, 0.0f, 1.0f);
        const float f = q.a > 0.0f ? a2 / q.a : 0.0f;
        q = {q.r * f, q.g * f, q.b * f, a2};
      }
      if (so.shaded && dvrLike(st) && q.a > 0.0f) {
        const double nl = dot(normal, setup.light);  // N = -grad f faces the eye
        if (scene.effects.tone_shading) {
          const float k = static_cast<float>(0.5 * (1.0 + nl));
          const float br = q.r / q.a, bg = q.g / q.a, bb = q.b / q.a;
          q.r = q.a * (k * (0.3f + 0.5f * br) + (1 - k) * (0.25f * br));
          q.g = q.a * (k * (0.3f + 0.5f * bg) + (1 - k) * (0.25f * bg));
          q.b = q.a * (k * (0.5f * bb) + (1 - k) * (0.55f + 0.25f * bb));
        } else {
          // The kernel's Phong model; one-sided: faces turned away get the ambient term.
          detail::shadeWithNl(q, static_cast<float>(std::max(0.0, nl)),
                              static_cast<float>(std::max(0.0, dot(normal, setup.half))));
        }
      }
      return q;
    };
    Rgba sd = styled(style);
    if (S < 1.0f && sd.a > 0.0f) {
      if (so.sparseness == Sparseness::OpacitySaturation) {
        const float gray = 0.3f * sd.r + 0.59f * sd.g + 0.11f * sd.b;
        sd.r = gray + S * (sd.r - gray);
        sd.g = gray + S * (sd.g - gray);
        sd.b = gray + S * (sd.b - gray);
      }
      // S on the reference opacity (Sec. 4.1): the same image at any sampling distance.
      scaleReferenceOpacity(sd, S, sampleLen / table.referenceMm());
    }
    if (toOccluder) {
      // Local VPImC: the occluding context, composited on its own (DVR) and rescaled
      // after the cast; it does not stop the ray.
      if (sd.a > 0.0f) {
        Rgba& occ = targets.occluder[pix];
        targets.occluder_visibility[pix * nObj + uo] += (1.0f - occ.a) * sd.a;
        compositeBehind(occ, sd);
      }
      continue;
    }
    if (!twoLevel) {
      if (sd.a <= 0.0f) {
        continue;
      }
      if (wantVisibility) {
        targets.pixel_visibility[pix * nObj + uo] += (1.0f - acc.a) * sd.a;
      }
      compositeBehind(acc, sd);
      if (acc.a >= kEarlyTerminationOpacity) {
        ++c.early;
        break;
      }
      continue;
    }
    // Two-level: a change of object, style or blend closes the segment.
    if (o != segObj || style != segStyle || blend != segBlend) {
      closeSegment();
      segObj = o;
      segStyle = style;
      segBlend = blend;
      segS = S;
      dense.start(style);
      sparseAcc.start(other);
    }
    dense.add(sd, v, len, so, P.summation[uo]);
    if (blend > 0.0f) {
      sparseAcc.add(styled(other), v, len, so, P.summation[uo]);
    }
    const float segAlpha = (1.0f - blend) * dense.dvr.a + blend * sparseAcc.dvr.a;
    if (acc.a + (1.0f - acc.a) * segAlpha >= kEarlyTerminationOpacity) {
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
