// Private to importance/: the single-level DVR ray kernel (plain DVR and the importance modes
// that only cut or thin DVR objects) and the brick-walking helpers the renderer shares with it.
// Positions are continuous voxel indices; t is mm along the LPS ray.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "GradientBricks.h"
#include "IndexRay.h"
#include "PreparedScene.h"
#include "Sparseness.h"
#include "VolumeView.h"
#include "idv/importance/Compositing.h"
#include "idv/importance/TransferFunction.h"

namespace idv::importance::detail {

inline constexpr int kCell = 4;  ///< edge of the fine empty-cell grid inside bricks
inline constexpr float kInf = std::numeric_limits<float>::infinity();

struct Counters {
  std::uint64_t samples = 0, rays = 0, early = 0, skipped = 0, gradients = 0, cut = 0, segments = 0,
                cells = 0;
};

/// Distance along the ray from t to where it leaves the brick containing p(t) (>= 0).
inline float distanceToBrickExit(const IndexRay& r, float t) {
  const float p[3] = {r.ox + t * r.dx, r.oy + t * r.dy, r.oz + t * r.dz};
  const float d[3] = {r.dx, r.dy, r.dz};
  const float id[3] = {r.idx, r.idy, r.idz};
  float te = kInf;
  for (int a = 0; a < 3; ++a) {
    const float b = floorFast((p[a] + 0.5f) * (1.0f / kBrick));
    if (d[a] > 1e-12f) {
      te = std::min(te, ((b + 1) * kBrick - 0.5f - p[a]) * id[a]);
    } else if (d[a] < -1e-12f) {
      te = std::min(te, (b * kBrick - 0.5f - p[a]) * id[a]);
    }
  }
  return std::max(te, 0.0f);
}

/// Amanatides-Woo walk over a grid of cubic cells (`cell` voxels on a side; the brick grid by
/// default) along an index ray, from t = tStart (the ray's t0 by default): the current cell's
/// linear index and the t where the ray leaves it. `lo`/`hi` clamp the starting cell (a walk
/// started on a face, inside a coarser cell, stays in that cell whatever the rounding).
class BrickWalk {
 public:
  BrickWalk(const IndexRay& r, std::int64_t bx, std::int64_t by, std::int64_t bz, int cell = kBrick,
            float tStart = -1.0f, const std::int64_t* lo = nullptr,
            const std::int64_t* hi = nullptr)
      : nb_{bx, by, bz}, stride_{1, bx, bx * by} {
    const float o[3] = {r.ox, r.oy, r.oz};
    const float d[3] = {r.dx, r.dy, r.dz};
    const float id[3] = {r.idx, r.idy, r.idz};
    const float t0 = tStart >= 0.0f ? tStart : r.t0;
    const auto size = static_cast<float>(cell);
    std::int64_t linear = 0;
    for (int a = 0; a < 3; ++a) {
      const float pa = o[a] + t0 * d[a];
      b_[a] = std::clamp<std::int64_t>(
          static_cast<std::int64_t>(floorFast((pa + 0.5f) * (1.0f / size))),
          lo != nullptr ? lo[a] : 0, hi != nullptr ? hi[a] : nb_[a] - 1);
      linear += b_[a] * stride_[a];
      if (d[a] > 1e-12f) {
        dir_[a] = 1;
        tMax_[a] = t0 + (static_cast<float>(b_[a] + 1) * size - 0.5f - pa) * id[a];
        tDelta_[a] = size * id[a];
      } else if (d[a] < -1e-12f) {
        dir_[a] = -1;
        tMax_[a] = t0 + (static_cast<float>(b_[a]) * size - 0.5f - pa) * id[a];
        tDelta_[a] = -size * id[a];
      } else {
        dir_[a] = 0;
        tMax_[a] = kInf;
        tDelta_[a] = kInf;
      }
    }
    index_ = static_cast<std::size_t>(linear);
  }
  /// The current cell's coordinate along axis a (the last cell once next() returned false).
  [[nodiscard]] std::int64_t coord(int a) const { return b_[a]; }
  [[nodiscard]] std::size_t index() const { return index_; }
  /// t where the ray leaves the current brick.
  [[nodiscard]] float exit() const { return std::min(tMax_[0], std::min(tMax_[1], tMax_[2])); }
  /// Steps into the next brick; false when the ray leaves the grid.
  bool next() {
    // Constant axis indices let the compiler keep the walk's state in registers.
    if (tMax_[0] < tMax_[1]) {
      return tMax_[0] < tMax_[2] ? stepAxis<0>() : stepAxis<2>();
    }
    return tMax_[1] < tMax_[2] ? stepAxis<1>() : stepAxis<2>();
  }

 private:
  template <int A>
  bool stepAxis() {
    const std::int64_t to = b_[A] + dir_[A];
    if (to < 0 || to >= nb_[A]) {
      return false;  // the walk stays on the last cell it was in
    }
    b_[A] = to;
    index_ = static_cast<std::size_t>(static_cast<std::int64_t>(index_) + dir_[A] * stride_[A]);
    tMax_[A] += tDelta_[A];
    return true;
  }

  std::int64_t nb_[3];
  std::int64_t stride_[3];
  std::int64_t b_[3] = {0, 0, 0};
  float tMax_[3] = {kInf, kInf, kInf};
  float tDelta_[3] = {kInf, kInf, kInf};
  int dir_[3] = {0, 0, 0};
  std::size_t index_ = 0;
};

/// What importance compositing the kernel applies per sample.
enum class KernelMode { Plain, Cut, Sparse, SparseInFront };

struct KernelPixel {
  float cut_depth = -kInf;      // e_i of the cut-out buffer
  float cut_importance = 0.0f;  // objects less important than this are cut / thinned in front
  // MImP's importance tiers (tiers > 0): tier k cuts objects less important than
  // tier_importance[k] in front of tier_depth[k] (tier 0 is the focus's cut above).
  int tiers = 0;
  float tier_depth[4] = {-kInf, -kInf, -kInf, -kInf};
  float tier_importance[4] = {0, 0, 0, 0};
  const float* sparse = nullptr;  // S_o per object for this pixel
  // A shaded cut-out's wall (Sec. 4.2): just behind the cut, over wall_layer mm, a less
  // important object's normal blends from the wall's to its gradient's. The wall normal as a
  // gradient-space direction (see KernelLight) and its dot products with the light and the
  // half vector.
  bool wall = false;
  float wall_layer = 1.0f;
  float wall_x = 0, wall_y = 0, wall_z = 0;
  float wall_dot_light = 0;
  float wall_dot_half = 0;

  /// The depth before which samples of an object of this importance are cut (-inf: nowhere):
  /// the deepest cut of the tiers more important than it.
  [[nodiscard]] float cutFor(float importance) const {
    if (tiers == 0) {
      return importance < cut_importance ? cut_depth : -kInf;
    }
    float d = -kInf;
    for (int k = 0; k < tiers; ++k) {
      if (importance < tier_importance[k]) {
        d = std::max(d, tier_depth[k]);
      }
    }
    return d;
  }
};

/// Phong terms in index space, set up once per frame: N.L and N.H with the gradient mapped to
/// LPS (D diag(1/s)) folded into the light and half vectors and the norm weights.
struct KernelLight {
  float lx = 0, ly = 0, lz = 0;  // (D diag(1/s))^T light
  float hx = 0, hy = 0, hz = 0;  // (D diag(1/s))^T half vector (= light for a headlight)
  float wx = 1, wy = 1, wz = 1;  // 1 / s^2 per axis: |grad_LPS|^2 = sum w_a g_a^2
};

/// (D diag(1/s))^T d: a direction d (LPS) dotted with an index-space gradient g gives
/// (D diag(1/s) g) . d.
inline void gradientSpace(const Mat3& gradientToLps, const Vec3& d, float& x, float& y, float& z) {
  float* out[3] = {&x, &y, &z};
  for (std::size_t c = 0; c < 3; ++c) {
    double dotv = 0.0;
    for (std::size_t r = 0; r < 3; ++r) {
      dotv += gradientToLps[3 * r + c] * d[r];
    }
    *out[c] = static_cast<float>(dotv);
  }
}

/// `light` and `half` are unit LPS directions in the gradient's convention (a surface facing
/// the light has its gradient along it): the view direction for a headlight.
inline KernelLight kernelLight(const Mat3& gradientToLps, const Vec3& light, const Vec3& half) {
  KernelLight l;
  gradientSpace(gradientToLps, light, l.lx, l.ly, l.lz);
  gradientSpace(gradientToLps, half, l.hx, l.hy, l.hz);
  float* wv[3] = {&l.wx, &l.wy, &l.wz};
  for (std::size_t c = 0; c < 3; ++c) {
    double nn = 0.0;
    for (std::size_t r = 0; r < 3; ++r) {
      nn += gradientToLps[3 * r + c] * gradientToLps[3 * r + c];
    }
    *wv[c] = static_cast<float>(nn);  // columns of an orthonormal D scaled by 1/s are orthogonal
  }
  return l;
}

/// The renderer's one Phong model (the kernel and the general loop both shade through it):
/// ambient 0.3, diffuse 0.7 for N.L = nl, specular 0.2 (power 20, by squaring) for N.H = nh;
/// the premultiplied colour stays <= alpha so composited pixels stay within [0, 1].
[[gnu::always_inline]] inline void shadeWithNl(Rgba& s, float nl, float nh) {
  const float shade = 0.3f + 0.7f * nl;
  const float n2 = nh * nh;
  const float n4 = n2 * n2;
  const float n8 = n4 * n4;
  const float spec = 0.2f * (n8 * n8 * n4) * s.a;  // nh^20 by squaring, in float
  s.r = std::min(s.r * shade + spec, s.a);
  s.g = std::min(s.g * shade + spec, s.a);
  s.b = std::min(s.b * shade + spec, s.a);
}

/// Shades a premultiplied sample by its index-space gradient under the light.
[[gnu::always_inline]] inline void shadeSample(Rgba& s, float gx, float gy, float gz,
                                               const KernelLight& l) {
  const float gm2 = l.wx * gx * gx + l.wy * gy * gy + l.wz * gz * gz;
  const float gl = gx * l.lx + gy * l.ly + gz * l.lz;
  const float gh = gx * l.hx + gy * l.hy + gz * l.hz;
  shadeWithNl(s, gm2 > 1e-12f && gl > 0.0f ? gl / std::sqrt(gm2) : 0.0f,  // N = -grad f
              gm2 > 1e-12f && gh > 0.0f ? gh / std::sqrt(gm2) : 0.0f);
}

/// Shades a sample w = (t - cut depth) / wall layer into a cut-out's wall: its normal is
/// normalised((1 - w) wall + w n), n the gradient's unit normal (0 where it vanishes).
inline void shadeWallSample(Rgba& s, float gx, float gy, float gz, float w, const KernelLight& l,
                            const KernelPixel& kp) {
  const float gm2 = l.wx * gx * gx + l.wy * gy * gy + l.wz * gz * gz;
  float nv = 0.0f;  // n . light
  float nh = 0.0f;  // n . half vector
  float nw = 0.0f;  // n . wall
  float nn = 0.0f;  // |n|^2
  if (gm2 > 1e-12f) {
    const float inv = 1.0f / std::sqrt(gm2);
    nv = (gx * l.lx + gy * l.ly + gz * l.lz) * inv;
    nh = (gx * l.hx + gy * l.hy + gz * l.hz) * inv;
    nw = (gx * kp.wall_x + gy * kp.wall_y + gz * kp.wall_z) * inv;
    nn = 1.0f;
  }
  const float a = 1.0f - w;
  const float len2 = a * a + w * w * nn + 2.0f * a * w * nw;
  const float bv = a * kp.wall_dot_light + w * nv;
  const float bh = a * kp.wall_dot_half + w * nh;
  shadeWithNl(s, len2 > 1e-12f && bv > 0.0f ? bv / std::sqrt(len2) : 0.0f,
              len2 > 1e-12f && bh > 0.0f ? bh / std::sqrt(len2) : 0.0f);
}

/// Single-level DVR along one ray: the same sample lattice, classification and compositing as
/// the general loop, without its per-sample mode branches. The ray walks brick by brick: empty
/// bricks (and, when cutting, context bricks wholly in front of the cut) are jumped; inside a
/// brick the owner, the table and whether every trilinear cell is interior are fixed, and
/// samples whose 4^3 cell block is transparent are not classified. Shaded samples take the
/// cell's own gradient (`grads` null) or the central differences cached per brick in `grads`.
template <typename T, bool Shaded, KernelMode M>
void castDvrRay(const IndexRay& r, float step, float jitter, const VolumeView& vol, const T* data,
                const PreparedScene& P, const KernelLight& light, bool skip,
                const GradientBricks<T>* grads, const KernelPixel& kp, Rgba& acc, Counters& c) {
  // Local accumulators: writes through the caller's references could alias the tables and
  // force reloads on every sample.
  Rgba acc_ = acc;
  Counters c_{};
  const std::int64_t nx = vol.nx, ny = vol.ny, nz = vol.nz;
  const std::size_t sy = static_cast<std::size_t>(nx), sz = static_cast<std::size_t>(nx * ny);
  const std::int64_t cx = P.cx, cy = P.cy;
  const std::uint8_t* cellEmpty = skip ? P.cellEmpty.data() : nullptr;
  const float half = 0.5f * step;
  const float t1 = r.t1;
  float covered = r.t0;
  float t = r.t0 + jitter * step;
  const T* gradBlock = nullptr;  // the current brick's (value, gradient) block, once needed
  std::int64_t gi0 = 0, gj0 = 0, gk0 = 0;  // the block's first voxel

  // One sample at t; true when the ray is opaque and stops.
  auto sampleAt = [&](auto interiorTag, int owner, const TfTable* table) -> bool {
    constexpr bool Interior = decltype(interiorTag)::value;
    const float px = r.ox + t * r.dx, py = r.oy + t * r.dy, pz = r.oz + t * r.dz;
    const float intervalEnd = std::min(t + half, t1);
    const float len = intervalEnd - covered;
    covered = intervalEnd;
    const float fx = floorFast(px), fy = floorFast(py), fz = floorFast(pz);
    const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy),
               k = static_cast<std::int64_t>(fz);
    const bool inside =
        Interior || (i >= 0 && j >= 0 && k >= 0 && i + 1 < nx && j + 1 < ny && k + 1 < nz);
    if (inside && cellEmpty != nullptr &&
        cellEmpty[static_cast<std::size_t>((i >> 2) + cx * ((j >> 2) + cy * (k >> 2)))]) {
      ++c_.cells;  // the cell block's values are transparent for every object in it
      return false;
    }
    ++c_.samples;
    const int o = owner == 255 ? P.objectAt(px, py, pz) : owner - 1;
    if (o < 0) {
      return false;
    }
    float S = 1.0f;
    if constexpr (M == KernelMode::Cut) {
      if (t < kp.cutFor(P.importance[static_cast<std::size_t>(o)])) {
        ++c_.cut;
        return false;
      }
    } else if constexpr (M == KernelMode::Sparse) {
      S = kp.sparse[o];
    } else if constexpr (M == KernelMode::SparseInFront) {
      if (t < kp.cut_depth && P.importance[static_cast<std::size_t>(o)] < kp.cut_importance) {
        S = kp.sparse[o];
      }
    }
    // Trilinear on the native type; the eight values also give the cell's own gradient.
    float v = 0.0f;
    float q8[8];
    bool haveCell = false;  // q8 holds the sample's cell (its own gradient needs no lookups)
    float lanes[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // value, central differences (brick block)
    const float u = px - fx, w1 = py - fy, w2 = pz - fz;
    if (Shaded && grads != nullptr) {
      if (gradBlock == nullptr) {
        gradBlock = grads->block(gi0, gj0, gk0);
      }
      std::int64_t li = i - (gi0 * kBrick - 1), lj = j - (gj0 * kBrick - 1),
                   lk = k - (gk0 * kBrick - 1);
      if constexpr (!Interior) {
        // Samples overhanging the box (or rounding at the grid's faces) keep to the block.
        constexpr std::int64_t kLast = GradientBricks<T>::kEdge - 2;
        li = std::clamp<std::int64_t>(li, 0, kLast);
        lj = std::clamp<std::int64_t>(lj, 0, kLast);
        lk = std::clamp<std::int64_t>(lk, 0, kLast);
      }
      grads->lanes(gradBlock, li, lj, lk, u, w1, w2, lanes);
      v = lanes[0];
    } else if (inside) {
      loadCell(data + static_cast<std::size_t>(i + nx * (j + ny * k)), sy, sz, q8);
      haveCell = true;
      v = interpolateCell(q8, u, w1, w2);
    } else {
      v = vol.sample(px, py, pz);
    }
    const TfTable& tab = table != nullptr ? *table : P.tables[static_cast<std::size_t>(o)];
    const std::size_t entry = tab.index(v);
    Rgba s = tab.entry(entry);
    if (s.a <= 0.0f) {
      return false;
    }
    if (std::abs(len - step) > 1e-3f * step) {
      const float a2 = 1.0f - std::pow(1.0f - std::min(s.a, 0.999999f), len / step);
      const float f = a2 / s.a;
      s = {s.r * f, s.g * f, s.b * f, a2};
    }
    if constexpr (Shaded) {
      ++c_.gradients;
      float g3[3];
      if (haveCell) {
        // The trilinear cell's own derivative: the same eight voxels, no neighbours.
        (void)interpolateCell(q8, u, w1, w2, g3);
      } else if (grads == nullptr) {
        (void)vol.sample(px, py, pz, g3);
      } else {
        // Central differences (per voxel, cached per brick), interpolated with the value.
        g3[0] = lanes[1];
        g3[1] = lanes[2];
        g3[2] = lanes[3];
      }
      // Only pixels with a wall pay for its depth test (no division per sample elsewhere).
      const float w = kp.wall ? (t - kp.cut_depth) / kp.wall_layer : -1.0f;
      if (w >= 0.0f && w < 1.0f && P.importance[static_cast<std::size_t>(o)] < kp.cut_importance) {
        shadeWallSample(s, g3[0], g3[1], g3[2], w, light, kp);
      } else {
        shadeSample(s, g3[0], g3[1], g3[2], light);
      }
    }
    if constexpr (M != KernelMode::Plain && M != KernelMode::Cut) {
      if (S < 1.0f) {
        // S on the reference opacity (Sec. 4.1): the same image at any sampling distance.
        // A full-length sample has its table entry's opacity: its reference opacity is the
        // table's (two powers per sample otherwise).
        if (std::abs(len - step) <= 1e-3f * step && step == tab.stepMm()) {
          scaleFromReferenceOpacity(s, S, tab.referenceOpacity(entry), tab.stepOverReference());
        } else {
          const float sampleLen = std::abs(len - step) > 1e-3f * step ? len : step;
          scaleReferenceOpacity(s, S, sampleLen / tab.referenceMm());
        }
      }
    }
    compositeBehind(acc_, s);
    if (acc_.a >= kEarlyTerminationOpacity) {
      ++c_.early;
      return true;
    }
    return false;
  };

  // Brick by brick (Amanatides-Woo): a brick's flags, owner and exit once, then its samples.
  // Over skipped bricks t stays behind; it catches up with the lattice at the next brick that
  // is sampled, so a run of empty bricks costs a flag test each.
  const float invStep = 1.0f / step;
  // Lattice samples t0 + (k + jitter) step in [a, b), for the count of leapt ones.
  const auto latticeSamples = [&](float a, float b) -> std::uint64_t {
    const auto first = [&](float x) { return std::ceil((x - r.t0) * invStep - jitter); };
    const float n = first(b) - first(a);
    return n > 0.0f ? static_cast<std::uint64_t>(n) : 0;
  };
  BrickWalk walk(r, P.bx, P.by, P.bz);
  bool inGrid = true;
  float tEnter = r.t0;  // where the ray entered the current brick
  while (t - half < t1) {
    const std::size_t b = walk.index();
    const std::uint8_t flags = P.brickFlags[b];
    const std::uint8_t owner = P.brickObject[b];
    // Past the grid's last brick only samples overhanging the box remain; they stay with it.
    const float brickEnd = inGrid ? walk.exit() : kInf;
    // Every object visible in the brick is less important than the cut: in front of the cut
    // its samples are cut whatever the objects mix (context bands, several organs).
    bool cutBelow = false;
    bool cutWhole = false;
    float brickCut = -kInf;  // every object visible in the brick is cut before this depth
    if constexpr (M == KernelMode::Cut) {
      brickCut = kp.cutFor(P.brickTopImportance[b]);
      cutBelow = brickCut > -kInf;
      // Wholly in front of the cut: the ray leaps the brick; its lattice samples count as cut.
      cutWhole = brickEnd < brickCut;
    }
    if (skip && ((flags & kBrickEmpty) || cutWhole)) {
      if (cutWhole && !(flags & kBrickEmpty)) {
        c_.cut += latticeSamples(std::max(tEnter, t), brickEnd);
      }
      ++c_.skipped;
      if (!inGrid || !walk.next()) {
        break;  // the remaining samples lie in this brick (or overhang it)
      }
      tEnter = brickEnd;
      continue;
    }
    // Moves t to the first lattice sample at or past `target` (truncation is floor: the gap is
    // > 0); the samples passed are consumed. Returns how many were passed.
    auto advanceTo = [&](float target) {
      float steps = static_cast<float>(static_cast<std::int64_t>((target - t) * invStep));
      if (t + steps * step < target) {
        steps += 1.0f;
      }
      t += steps * step;
      covered = std::min(t - half, t1);
      return static_cast<std::uint64_t>(steps);
    };
    if (t < tEnter) {
      advanceTo(tEnter);  // catch up after skipped bricks
    }
    if constexpr (M == KernelMode::Cut) {
      // Its samples in front of the cut are cut: pass them at once.
      if (cutBelow) {
        const float tCut = std::min(brickCut, brickEnd);
        if (t < tCut) {
          c_.cut += advanceTo(tCut);
        }
      }
    }
    if (t < brickEnd && t - half < t1) {
      if constexpr (Shaded) {
        gradBlock = nullptr;
        gi0 = walk.coord(0);
        gj0 = walk.coord(1);
        gk0 = walk.coord(2);
      }
      const TfTable* table =
          owner != 255 && owner != 0 ? &P.tables[static_cast<std::size_t>(owner - 1)] : nullptr;
      auto run = [&](auto interiorTag) {
        do {
          if (sampleAt(interiorTag, owner, table)) {
            return true;
          }
          t += step;
        } while (t < brickEnd && t - half < t1);
        return false;
      };
      if ((flags & kBrickInterior) ? run(std::true_type{}) : run(std::false_type{})) {
        break;  // opaque
      }
    }
    if (inGrid) {
      inGrid = walk.next();
      tEnter = brickEnd;
    }
  }
  acc = acc_;
  c.samples += c_.samples;
  c.skipped += c_.skipped;
  c.early += c_.early;
  c.gradients += c_.gradients;
  c.cut += c_.cut;
  c.cells += c_.cells;
}

}  // namespace idv::importance::detail
