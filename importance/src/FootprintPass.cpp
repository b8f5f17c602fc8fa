#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "FramePasses.h"

namespace idv::importance::detail {

namespace {

/// Calls fn(x0, x1, y0, y1, farthest) for the pixel rectangle each brick with keep(brick)
/// projects to (clipped to the image) and the distance of its farthest corner.
template <typename Keep, typename Fn>
void forEachBrickRect(const PreparedScene& P, const Geometry& g, const Camera& camera, Keep keep,
                      Fn fn) {
  Vec3 right;
  Vec3 up;
  camera.basis(right, up);
  const Vec3 view = camera.viewDirection();
  const int W = camera.width;
  const int H = camera.height;
  const double h = camera.parallel
                       ? camera.parallel_scale_mm
                       : std::tan(0.5 * camera.view_angle_deg * 3.14159265358979323846 / 180.0);
  const double aspect = static_cast<double>(W) / H;
  for (std::int64_t kb = 0; kb < P.bz; ++kb) {
    for (std::int64_t jb = 0; jb < P.by; ++jb) {
      for (std::int64_t ib = 0; ib < P.bx; ++ib) {
        if (!keep(static_cast<std::size_t>(ib + P.bx * (jb + P.by * kb)))) {
          continue;
        }
        double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30, dmax = -1e30;
        for (int corner = 0; corner < 8; ++corner) {
          const Vec3 ijk{static_cast<double>(ib * kBrick) - 0.5 + ((corner & 1) ? kBrick : 0),
                         static_cast<double>(jb * kBrick) - 0.5 + ((corner & 2) ? kBrick : 0),
                         static_cast<double>(kb * kBrick) - 0.5 + ((corner & 4) ? kBrick : 0)};
          const Vec3 rel = g.indexToLps(ijk) - camera.position;
          const double depth = dot(rel, view);
          const double scale = camera.parallel ? 1.0 : 1.0 / std::max(depth, 1e-6);
          const double px = (dot(rel, right) * scale / (h * aspect) + 1.0) * 0.5 * W - 0.5;
          const double py = (1.0 - dot(rel, up) * scale / h) * 0.5 * H - 0.5;
          xmin = std::min(xmin, px);
          xmax = std::max(xmax, px);
          ymin = std::min(ymin, py);
          ymax = std::max(ymax, py);
          dmax = std::max(dmax, camera.parallel ? depth : norm(rel));
        }
        const int x0 = std::max(0, static_cast<int>(std::ceil(xmin)));
        const int x1 = std::min(W - 1, static_cast<int>(std::floor(xmax)));
        const int y0 = std::max(0, static_cast<int>(std::ceil(ymin)));
        const int y1 = std::min(H - 1, static_cast<int>(std::floor(ymax)));
        if (x0 <= x1 && y0 <= y1) {
          fn(x0, x1, y0, y1, static_cast<float>(dmax));
        }
      }
    }
  }
}

/// How far (voxels) an object's box is widened for the rays that may meet it.
constexpr float kBoxMargin = 1.0f;

/// Whether the ray's segment [t0, t1] crosses `box` widened by a voxel (rounding in the brick
/// walk cannot reach past that); tOut is where it leaves the widened box.
bool rayCrossesBox(const IndexRay& r, const PreparedScene::ObjectBox& box, float& tOut) {
  const float o[3] = {r.ox, r.oy, r.oz};
  const float d[3] = {r.dx, r.dy, r.dz};
  float t0 = r.t0;
  float t1 = r.t1;
  for (int a = 0; a < 3; ++a) {
    const float lo = box.lo[a] - kBoxMargin;
    const float hi = box.hi[a] + kBoxMargin;
    if (!(lo <= hi)) {
      return false;  // visible nowhere
    }
    if (std::abs(d[a]) < 1e-12f) {
      if (o[a] < lo || o[a] > hi) {
        return false;
      }
      continue;
    }
    float ta = (lo - o[a]) / d[a];
    float tb = (hi - o[a]) / d[a];
    if (ta > tb) {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  tOut = t1;
  return t0 <= t1;
}

/// The largest exit of the objects in `objects` (-inf when there are none).
float latestExit(std::uint64_t objects, const std::array<float, 64>& exitAt) {
  float last = -kInf;
  for (std::uint64_t v = objects; v != 0; v &= v - 1) {
    last = std::max(last, exitAt[static_cast<std::size_t>(std::countr_zero(v))]);
  }
  return last;
}

/// The half-resolution pixels (cw x ch; pixel x's ray is full-resolution 2x + 0.5) whose
/// coverage the importance pass can read. An object can be met only by rays crossing its box of
/// visible bricks widened as rayCrossesBox widens it, so its footprint lies in that box's
/// projection (the box is convex: the rectangle of its corners' projections bounds it). Levels
/// of sparseness differ from 1 only in the overlap windows of these bounds, and their weights
/// read coverage at most the fall-off reach from there: those pixels are wanted, the others
/// keep coverage 0 (which changes no level: the overlap windows from the coverage lie inside
/// these, and every seed within reach of them is wanted).
std::vector<std::uint8_t> coverageWanted(const FrameContext& fc, int cw, int ch) {
  const PreparedScene& P = fc.P;
  const Scene& scene = fc.scene;
  const Geometry& g = scene.geometry();
  const std::size_t nObj = std::min<std::size_t>(scene.objects.size(), P.objectBoxes.size());
  const PixelWindow all{0, 0, cw - 1, ch - 1};
  std::vector<PixelWindow> bounds(scene.objects.size());
  for (std::size_t o = 0; o < nObj; ++o) {
    const PreparedScene::ObjectBox& box = P.objectBoxes[o];
    if (!(box.lo[0] <= box.hi[0])) {
      continue;  // visible nowhere: never met
    }
    PixelWindow w;
    bool behind = false;
    for (int corner = 0; corner < 8; ++corner) {
      const auto side = [&](int a, bool high) {
        return static_cast<double>(high ? box.hi[a] + kBoxMargin : box.lo[a] - kBoxMargin);
      };
      const Vec3 ijk{side(0, (corner & 1) != 0), side(1, (corner & 2) != 0),
                     side(2, (corner & 4) != 0)};
      const auto px = fc.camera.project(g.indexToLps(ijk));
      if (!px) {
        behind = true;  // a corner at or behind the eye: the box may cover the whole image
        break;
      }
      // Full-resolution pixel p is half-resolution (p - 0.5) / 2; a pixel of margin for
      // rounding.
      const double hx = ((*px)[0] - 0.5) / 2.0;
      const double hy = ((*px)[1] - 0.5) / 2.0;
      w.add(static_cast<int>(std::clamp(std::floor(hx) - 1.0, -1.0, static_cast<double>(cw))),
            static_cast<int>(std::clamp(std::floor(hy) - 1.0, -1.0, static_cast<double>(ch))));
      w.add(static_cast<int>(std::clamp(std::ceil(hx) + 1.0, -1.0, static_cast<double>(cw))),
            static_cast<int>(std::clamp(std::ceil(hy) + 1.0, -1.0, static_cast<double>(ch))));
    }
    bounds[o] = behind ? all : w.intersected(all);
  }
  const int reach = fallOffReach(scene);
  std::vector<std::uint8_t> wanted(static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch), 0);
  for (const PixelWindow& need : overlapWindows(bounds, reach, cw, ch)) {
    if (need.empty()) {
      continue;
    }
    const PixelWindow w = need.grown(reach, cw, ch);
    for (int y = w.y0; y <= w.y1; ++y) {
      std::fill_n(wanted.begin() + static_cast<std::ptrdiff_t>(pixelIndex(w.x0, y, cw)),
                  w.x1 - w.x0 + 1, std::uint8_t{1});
    }
  }
  return wanted;
}

/// ... for each brick holding a visible focus object.
template <typename Fn>
void forEachFocusBrickRect(const PreparedScene& P, const Geometry& g, const Camera& camera, Fn fn) {
  forEachBrickRect(
      P, g, camera, [&P](std::size_t b) { return (P.brickFlags[b] & kBrickFocus) != 0; }, fn);
}

/// Fast footprint (Sec. 4.4) into `d`: the boxes of the bricks with keep(brick), projected;
/// their farthest corner gives the last hit, `level` the importance.
template <typename Keep>
void boxFootprint(const PreparedScene& P, const Geometry& g, const Camera& camera, Keep keep,
                  float level, FootprintDepth& d) {
  const int W = camera.width;
  forEachBrickRect(P, g, camera, keep, [&](int xa, int xb, int ya, int yb, float dmax) {
    for (int y = ya; y <= yb; ++y) {
      for (int x = xa; x <= xb; ++x) {
        float& f = d.last_hit[pixelIndex(x, y, W)];
        f = std::isfinite(f) ? std::max(f, dmax) : dmax;
        d.importance[pixelIndex(x, y, W)] = level;
      }
    }
  });
}

/// MImP's lower importance tiers (plan.cut_tiers[1..]): per pixel the last hit of the objects
/// at each tier's level and above, from their bricks' projected boxes (the fast cut-out of
/// Sec. 4.4, smoothed by the cut-out pass) unless effects.exact_tier_footprints: then rays
/// over those bricks. On the
/// detected chest the context bands are tiers that fill the lungs, and exact rays were a
/// second cast (conical MImP 1.37 -> 1.96x plain DVR on LIDC-IDRI-0001).
void tierFootprints(const FrameContext& fc, Footprint& fp, std::vector<std::uint8_t>& candidate) {
  const PreparedScene& P = fc.P;
  const Scene& scene = fc.scene;
  const std::vector<float>& tiers = fc.plan.cut_tiers;
  const int W = fc.width();
  const int H = fc.height();
  const std::size_t n = fc.pixels();
  const float step = P.step;
  const std::size_t m = tiers.size() - 1;  // lower tiers
  const float lowest = tiers.back();
  fp.tiers.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    fp.tiers[k].width = W;
    fp.tiers[k].height = H;
    fp.tiers[k].last_hit.assign(n, kInf);
    fp.tiers[k].importance.assign(n, 0.0f);
  }
  const Geometry& g = scene.geometry();
  if (!scene.effects.exact_tier_footprints) {
    for (std::size_t k = 0; k < m; ++k) {
      const float level = tiers[k + 1];
      boxFootprint(
          P, g, fc.camera,
          [&](std::size_t b) {
            return !(P.brickFlags[b] & kBrickEmpty) && P.brickTopImportance[b] >= level;
          },
          level, fp.tiers[k]);
    }
    return;
  }
  const auto tiered = [&](std::size_t b) {
    return !(P.brickFlags[b] & kBrickEmpty) && P.brickTopImportance[b] >= lowest;
  };
  candidate.assign(n, 0);
  forEachBrickRect(P, g, fc.camera, tiered, [&](int xa, int xb, int ya, int yb, float) {
    for (int y = std::max(0, ya - 1); y <= std::min(H - 1, yb + 1); ++y) {
      for (int x = std::max(0, xa - 1); x <= std::min(W - 1, xb + 1); ++x) {
        candidate[pixelIndex(x, y, W)] = 1;
      }
    }
  });
  forEachTile(W, H, fc.options.threads, fc.options.cancel, [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const std::size_t pix = pixelIndex(x, y, W);
        const IndexRay r = fc.rays.at(x, y);
        if (!candidate[pix] || !r.hit) {
          continue;
        }
        const float jitter = firstSampleOffset(fc.options, x, y);
        float last[RenderPlan::kMaxCutTiers] = {kInf, kInf, kInf, kInf};
        BrickWalk walk(r, P.bx, P.by, P.bz);
        float t = r.t0;
        while (t < r.t1) {
          const std::size_t bi = walk.index();
          const float tNext = std::min(walk.exit(), r.t1);
          if (tiered(bi)) {
            const float k0 = std::ceil((t - r.t0) / step - jitter);
            // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): t in mm on the ray
            for (float ts = r.t0 + (std::max(k0, 0.0f) + jitter) * step; ts < tNext; ts += step) {
              const float px = r.ox + ts * r.dx, py = r.oy + ts * r.dy, pz = r.oz + ts * r.dz;
              const int o = P.objectAt(px, py, pz);
              if (o < 0 || P.importance[static_cast<std::size_t>(o)] < lowest) {
                continue;
              }
              const auto uo = static_cast<std::size_t>(o);
              const float v =
                  P.views[static_cast<std::size_t>(scene.objects[uo].volume)].sample(px, py, pz);
              if (P.tables[uo].at(v).a <= 0.0f) {
                continue;
              }
              for (std::size_t k = 0; k < m; ++k) {
                if (P.importance[uo] >= tiers[k + 1]) {
                  last[k] = ts;
                }
              }
            }
          }
          t = tNext;
          if (!walk.next()) {
            break;
          }
        }
        for (std::size_t k = 0; k < m; ++k) {
          fp.tiers[k].last_hit[pix] = last[k];
          fp.tiers[k].importance[pix] = std::isfinite(last[k]) ? tiers[k + 1] : 0.0f;
        }
      }
    }
  });
}

}  // namespace

void footprintPass(const FrameContext& fc, Footprint& fp,
                   std::vector<std::uint8_t>& focusCandidate) {
  const PreparedScene& P = fc.P;
  const Scene& scene = fc.scene;
  const RenderPlan& plan = fc.plan;
  const Camera& camera = fc.camera;
  const RenderOptions& options = fc.options;
  const PixelRays& rays = fc.rays;
  const Geometry& g = scene.geometry();
  const int W = fc.width();
  const int H = fc.height();
  const float step = P.step;
  const std::size_t nObj = scene.objects.size();
  const bool skip = options.skip_empty_space;
  fp.coverage.clear();
  fp.coverage_width = fp.coverage_height = 0;
  const bool brickFootprint = scene.effects.fast_cutout && !plan.footprint_all_objects;
  if (brickFootprint) {
    // Fast approximate footprint (Sec. 4.4): the focus bricks' boxes, projected; their
    // farthest corner gives the last hit.
    const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    fp.depth.width = W;
    fp.depth.height = H;
    fp.depth.last_hit.assign(n, kInf);
    fp.depth.importance.assign(n, 0.0f);
    float focusImportance = 0.0f;
    for (std::size_t o = 0; o < nObj; ++o) {
      if (P.focus[o]) {
        focusImportance = std::max(focusImportance, P.importance[o]);
      }
    }
    boxFootprint(
        P, g, camera, [&P](std::size_t b) { return (P.brickFlags[b] & kBrickFocus) != 0; },
        focusImportance, fp.depth);
  } else {
    const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    // Focus depth at full resolution only when a cut-out (or halo) will read it: AImC needs
    // coverage alone.
    const bool needDepth = plan.has(Pass::Cutout);
    fp.depth.width = W;
    fp.depth.height = H;
    fp.depth.last_hit.assign(needDepth ? n : 0, kInf);
    fp.depth.importance.assign(needDepth ? n : 0, 0.0f);
    const bool needCoverage = plan.footprint_all_objects;
    // One ray: the focus's last visible hit and (coverage rays) the objects it meets; outside
    // focus bricks coverage is taken per brick (the objects visible in it) and the ray jumps.
    auto castFootprintRay = [&](const IndexRay& r, float jitter, bool coverage, float& last,
                                float& imp, std::uint64_t& cover) {
      if (!r.hit) {
        return;
      }
      auto sampleAt = [&](float t) {
        const float px = r.ox + t * r.dx, py = r.oy + t * r.dy, pz = r.oz + t * r.dz;
        const int o = P.objectAt(px, py, pz);
        if (o < 0) {
          return;
        }
        const auto uo = static_cast<std::size_t>(o);
        if (!coverage && !P.focus[uo]) {
          return;  // a depth ray looks for the focus only
        }
        const float v =
            P.views[static_cast<std::size_t>(scene.objects[uo].volume)].sample(px, py, pz);
        if (P.tables[uo].at(v).a <= 0.0f) {
          return;
        }
        if (coverage) {
          cover |= (std::uint64_t{1} << uo);
        }
        if (P.focus[uo]) {
          last = t;
          imp = std::max(imp, P.importance[uo]);
        }
      };
      if (skip) {
        // Brick DDA (Amanatides-Woo): visit the bricks along the ray in [t, tEnd); sample
        // only inside bricks with a visible focus, take the others' coverage from their masks.
        auto walkBricks = [&](detail::BrickWalk& walk, float t, float tEnd) {
          while (t < tEnd) {
            const std::size_t bi = walk.index();
            const float tNext = std::min(walk.exit(), tEnd);
            const std::uint8_t f = P.brickFlags[bi];
            if (!(f & kBrickEmpty) && (f & kBrickFocus)) {
              // Lattice samples t0 + (k + jitter) step inside [t, tNext). A coverage ray only
              // learns which objects it meets: it stops sampling a brick once it has met every
              // object visible there (no sample can add another).
              const std::uint64_t want = coverage ? P.brickVisible[bi] : 0;
              if (!coverage || (cover & want) != want) {
                const float k0 = std::ceil((t - r.t0) / step - jitter);
                // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): t in mm on the ray
                for (float ts = r.t0 + (std::max(k0, 0.0f) + jitter) * step; ts < tNext;
                     ts += step) {
                  sampleAt(ts);
                  if (coverage && (cover & want) == want) {
                    break;
                  }
                }
              }
            } else if (coverage) {
              cover |= P.brickVisible[bi];
            }
            t = tNext;
            if (!walk.next()) {
              break;
            }
          }
        };
        // Macro cells (4^3 bricks) first: a cell without a visible focus cannot change the
        // focus depth, nor one whose visible objects the ray has all met its coverage: passed
        // whole. A coverage ray (it records no depth) can only meet the objects whose boxes it
        // crosses: it ends once it has met them all or has passed the last box of those it has
        // not met.
        std::uint64_t possible = P.allVisible;
        std::array<float, 64> exitAt{};
        float lastExit = r.t1;
        if (coverage) {
          possible = 0;
          for (std::uint64_t v = P.allVisible; v != 0; v &= v - 1) {
            const auto o = static_cast<std::size_t>(std::countr_zero(v));
            float tOut = 0.0f;
            if (o < P.objectBoxes.size() && rayCrossesBox(r, P.objectBoxes[o], tOut)) {
              possible |= std::uint64_t{1} << o;
              exitAt[o] = tOut;
            }
          }
          lastExit = latestExit(possible, exitAt);
        }
        detail::BrickWalk macro(r, P.mx, P.my, P.mz, kBrick * kMacro);
        const std::int64_t nb[3] = {P.bx, P.by, P.bz};
        float t = r.t0;
        while (t < r.t1) {
          const std::size_t mi = macro.index();
          const float tm = std::min(macro.exit(), r.t1);
          if (coverage) {
            if ((cover & possible) == possible || t > lastExit) {
              break;
            }
          }
          const std::uint64_t coverBefore = cover;
          if (coverage ? (cover | P.macroVisible[mi]) != cover : P.macroFocus[mi] != 0) {
            std::int64_t lo[3];
            std::int64_t hi[3];
            for (int a = 0; a < 3; ++a) {
              lo[a] = macro.coord(a) * kMacro;
              hi[a] = std::min(lo[a] + kMacro - 1, nb[a] - 1);
            }
            detail::BrickWalk walk(r, P.bx, P.by, P.bz, kBrick, t, lo, hi);
            walkBricks(walk, t, tm);
          }
          if (coverage && cover != coverBefore) {
            lastExit = latestExit(possible & ~cover, exitAt);
          }
          t = tm;
          if (!macro.next()) {
            break;
          }
        }
        return;
      }
      // Without skipping (benchmarks of the skipping itself): every sample.
      // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): t is distance along the ray
      for (float t = r.t0 + jitter * step; t < r.t1; t += step) {
        sampleAt(t);
      }
    };
    // The focus depth where a focus brick projects (one pixel margin).
    focusCandidate.assign(needDepth ? n : 0, skip ? 0 : 1);
    if (skip && needDepth) {
      forEachFocusBrickRect(P, g, camera, [&](int xa, int xb, int ya, int yb, float) {
        for (int y = std::max(0, ya - 1); y <= std::min(H - 1, yb + 1); ++y) {
          for (int x = std::max(0, xa - 1); x <= std::min(W - 1, xb + 1); ++x) {
            focusCandidate[pixelIndex(x, y, W)] = 1;
          }
        }
      });
    }
    if (needDepth) {
      forEachTile(W, H, options.threads, options.cancel, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y) {
          for (int x = x0; x < x1; ++x) {
            const std::size_t i = pixelIndex(x, y, W);
            if (!focusCandidate[i]) {
              continue;
            }
            float last = kInf;
            float imp = 0.0f;
            std::uint64_t cover = 0;
            castFootprintRay(rays.at(x, y), firstSampleOffset(options, x, y), false, last, imp,
                             cover);
            fp.depth.last_hit[i] = last;
            fp.depth.importance[i] = imp;
          }
        }
      });
    }
    // Object coverage for AImC at half resolution: the footprints are dilated and averaged
    // into smooth weights anyway (Sec. 4.2), so one ray per 2 x 2 pixels is enough.
    if (needCoverage) {
      fp.coverage_width = (W + 1) / 2;
      fp.coverage_height = (H + 1) / 2;
      fp.coverage.assign(static_cast<std::size_t>(fp.coverage_width) *
                             static_cast<std::size_t>(fp.coverage_height),
                         0);
      // Only where the importance pass reads coverage: around the pixels where two objects'
      // footprints (inside their boxes' projections) can overlap.
      const std::vector<std::uint8_t> wanted =
          coverageWanted(fc, fp.coverage_width, fp.coverage_height);
      forEachTile(fp.coverage_width, fp.coverage_height, options.threads, options.cancel,
                  [&](int x0, int y0, int x1, int y1) {
                    for (int y = y0; y < y1; ++y) {
                      for (int x = x0; x < x1; ++x) {
                        if (!wanted[pixelIndex(x, y, fp.coverage_width)]) {
                          continue;
                        }
                        float last = kInf;
                        float imp = 0.0f;
                        std::uint64_t cover = 0;
                        castFootprintRay(rays.at(2.0 * x + 0.5, 2.0 * y + 0.5),
                                         firstSampleOffset(options, x, y), true, last, imp, cover);
                        fp.coverage[pixelIndex(x, y, fp.coverage_width)] = cover;
                      }
                    }
                  });
    }
  }
  if (plan.cut_tiers.size() > 1) {
    tierFootprints(fc, fp, focusCandidate);
  } else {
    fp.tiers.clear();
  }
}

}  // namespace idv::importance::detail
