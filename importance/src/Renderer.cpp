#include "idv/importance/Renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "DvrKernel.h"
#include "IndexRay.h"
#include "VolumeView.h"
#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"
#include "idv/importance/CutoutBuffer.h"

namespace idv::importance {

namespace {

/// The transfer function with its opacity multiplied by `scale` (clamped to 1).
TransferFunction scaledOpacity(const TransferFunction& tf, double scale) {
  if (scale == 1.0) {
    return tf;
  }
  std::vector<TfPoint> points = tf.points();
  for (TfPoint& p : points) {
    p.opacity = std::clamp(p.opacity * scale, 0.0, 1.0);
  }
  return {points, tf.referenceMm()};
}

using detail::IndexRay;
using detail::PixelRays;
using detail::toIndexRay;
using detail::VolumeView;

using detail::castDvrRay;
using detail::Counters;
using detail::distanceToBrickExit;
using detail::kBrick;
using detail::kCell;
using detail::KernelLight;
using detail::KernelMode;
using detail::KernelPixel;
using detail::kInf;

constexpr int kTile = 16;
constexpr int kMacro = 4;  // bricks per macro cell edge (coverage rays)

/// A fixed per-pixel offset in [0, 1) for the first sample (interleaved sampling): it turns
/// the rings of a sampling lattice aligned across rays into fine, repeatable noise.
float pixelJitter(int x, int y) {
  std::uint32_t h =
      static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffu) / 65536.0f;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct Renderer::Prepared {
  Volume<std::uint8_t> objects;  // 0 = none, else object index + 1
  std::vector<VolumeView> views;
  std::vector<TfTable> tables;
  std::vector<float> importance;
  std::vector<bool> focus;
  std::int64_t bx = 0, by = 0, bz = 0;
  std::vector<std::uint8_t> brickFlags;  // bit 0: empty, bit 1: holds a visible focus object,
                                         // bit 2: every sample's trilinear cell is interior
  std::int64_t cx = 0, cy = 0, cz = 0;
  std::vector<std::uint8_t> cellEmpty;      // per 4^3 cell block (voxels 4B..4B+4): transparent
  std::vector<std::uint64_t> brickVisible;  // objects (first 64) with non-zero opacity in the brick
  std::int64_t mx = 0, my = 0, mz = 0;      // macro cells of kMacro^3 bricks
  std::vector<std::uint64_t> macroVisible;  // OR of their bricks' visible objects
  std::vector<std::uint8_t> macroFocus;     // 1 when one of their bricks holds a visible focus
  std::uint64_t allVisible = 0;             // objects visible in some brick
  std::vector<std::uint8_t> brickObject;  // object index + 1 when one object owns the whole brick,
                                          // 0 when none does, 255 when objects mix
  std::vector<float> brickTopImportance;  // the most important object visible in the brick
                                          // (-1 when none): a cut of higher importance leaps it
  float step = 0.5f;
  std::vector<Volume<std::uint8_t>> thinningRank;  // per object (empty unless it thins)
  Mat3 gradientToLps = identity3();                // D * diag(1/s)
  // Per volume: central differences cached brick by brick (null unless something is shaded
  // or uses contours with central differences).
  std::vector<detail::VolumeGradients> gradients;
  float gradientScale = 1.0f;  // normalises |grad| for Eq. 3.4

  [[nodiscard]] std::size_t brickIndex(float x, float y, float z) const {
    const auto i =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((x + 0.5f) / kBrick), 0, bx - 1);
    const auto j =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((y + 0.5f) / kBrick), 0, by - 1);
    const auto k =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((z + 0.5f) / kBrick), 0, bz - 1);
    return static_cast<std::size_t>(i + bx * (j + by * k));
  }
  /// The nearest voxel index along an axis of n voxels, clamped to the grid: floor(x + 0.5)
  /// (std::lround, a library call, was 7% of a frame in the sample loop).
  static std::int64_t nearest(float x, std::int64_t n) {
    const float f = x + 0.5f;
    if (!(f >= 0.0f)) {
      return 0;  // below the grid, or NaN
    }
    const float top = static_cast<float>(n - 1);
    return f >= top ? n - 1 : static_cast<std::int64_t>(f);
  }
  [[nodiscard]] int objectAt(float x, float y, float z) const {
    const Size3& n = objects.size();
    return static_cast<int>(objects.at(nearest(x, n.x), nearest(y, n.y), nearest(z, n.z))) - 1;
  }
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
  auto p = std::make_unique<Prepared>();
  const Geometry& g = scene_.geometry();
  const Size3 n = g.size();
  p->step = static_cast<float>(scene_.sample_distance_mm);
  for (const VolumeRef& ref : scene_.volumes) {
    VolumeView v;
    std::visit(
        [&](const auto& vol) {
          using T = typename std::decay_t<decltype(*vol)>::value_type;
          if constexpr (std::is_same_v<T, std::int16_t>) {
            v.i16 = vol->data();
          } else {
            v.f32 = vol->data();
          }
          // The value range of the finite voxels (NaN and infinities would make the transfer-
          // function table's range undefined); non-finite samples map to the table's ends.
          // Slice by slice in parallel (a serial pass was 120 ms of a 512x512x133 prepare).
          const Size3 vn = vol->size();
          std::vector<float> sliceLo(static_cast<std::size_t>(vn.z),
                                     std::numeric_limits<float>::max());
          std::vector<float> sliceHi(static_cast<std::size_t>(vn.z),
                                     std::numeric_limits<float>::lowest());
          parallelFor(std::int64_t{0}, vn.z, [&](std::int64_t k) {
            float a = std::numeric_limits<float>::max();
            float b = std::numeric_limits<float>::lowest();
            for (const T x : vol->slice(k)) {
              const auto f = static_cast<float>(x);
              if constexpr (std::is_same_v<T, std::int16_t>) {
                a = std::min(a, f);  // always finite
                b = std::max(b, f);
              } else if (std::isfinite(f)) {
                a = std::min(a, f);
                b = std::max(b, f);
              }
            }
            sliceLo[static_cast<std::size_t>(k)] = a;
            sliceHi[static_cast<std::size_t>(k)] = b;
          });
          const float lo = sliceLo.empty() ? std::numeric_limits<float>::max()
                                           : *std::min_element(sliceLo.begin(), sliceLo.end());
          const float hi = sliceHi.empty() ? std::numeric_limits<float>::lowest()
                                           : *std::max_element(sliceHi.begin(), sliceHi.end());
          v.lo = lo <= hi ? lo : 0.0f;
          v.hi = lo <= hi ? hi : 0.0f;
        },
        ref);
    v.nx = n.x;
    v.ny = n.y;
    v.nz = n.z;
    p->views.push_back(v);
  }
  const auto focus = scene_.focusObjects();
  for (std::size_t o = 0; o < scene_.objects.size(); ++o) {
    const SceneObject& obj = scene_.objects[o];
    const VolumeView& v = p->views[static_cast<std::size_t>(obj.volume)];
    p->tables.emplace_back(scaledOpacity(obj.tf, obj.opacity_scale), v.lo, v.hi, p->step);
    p->importance.push_back(static_cast<float>(obj.importance));
    p->focus.push_back(std::find(focus.begin(), focus.end(), static_cast<int>(o)) != focus.end());
  }
  // Object map: every voxel belongs to the most important object whose source claims it.
  p->objects = Volume<std::uint8_t>(g, 0);
  std::vector<std::size_t> order(scene_.objects.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  // Ties go to the more specific source: an inner organ as important as the body around it
  // keeps its voxels.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const SceneObject& x = scene_.objects[a];
    const SceneObject& y = scene_.objects[b];
    if (x.importance != y.importance) {
      return x.importance > y.importance;
    }
    return x.source.kind != ObjectSource::Kind::Everything &&
           y.source.kind == ObjectSource::Kind::Everything;
  });
  // Objects drawn from the label volume and the whole volume only (a detected chest: findings,
  // their context bands, the rest): the claiming object depends on the label value alone, a
  // table lookup per voxel instead of a walk over the objects.
  const bool byLabel = scene_.labels != nullptr &&
                       std::all_of(scene_.objects.begin(), scene_.objects.end(), [](const auto& o) {
                         return o.source.kind == ObjectSource::Kind::Label ||
                                o.source.kind == ObjectSource::Kind::Everything;
                       });
  if (byLabel) {
    std::vector<std::uint8_t> claimant(std::size_t{65536}, 0);
    for (std::size_t l = 0; l < claimant.size(); ++l) {
      for (const std::size_t o : order) {
        const ObjectSource& s = scene_.objects[o].source;
        if (s.kind == ObjectSource::Kind::Everything ||
            (s.label == 0 ? l != 0 : l == static_cast<std::size_t>(s.label))) {
          claimant[l] = static_cast<std::uint8_t>(o + 1);
          break;
        }
      }
    }
    const std::uint16_t* labels = scene_.labels->voxels().data();
    std::uint8_t* objects = p->objects.data();
    const auto plane = static_cast<std::size_t>(n.x * n.y);
    parallelFor(std::int64_t{0}, n.z, [&](std::int64_t k) {
      const std::size_t at = static_cast<std::size_t>(k) * plane;
      for (std::size_t v = at; v < at + plane; ++v) {
        objects[v] = claimant[labels[v]];
      }
    });
  }
  parallelFor(std::int64_t{0}, byLabel ? 0 : n.z, [&](std::int64_t k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        Vec3 lps{};
        bool haveLps = false;
        for (std::size_t o : order) {
          const ObjectSource& s = scene_.objects[o].source;
          bool claims = false;
          switch (s.kind) {
            case ObjectSource::Kind::Everything:
              claims = true;
              break;
            case ObjectSource::Kind::Label:
              claims = s.label == 0 ? scene_.labels->voxels().at(i, j, k) != 0
                                    : scene_.labels->voxels().at(i, j, k) == s.label;
              break;
            case ObjectSource::Kind::IntensityRange: {
              const float v =
                  p->views[static_cast<std::size_t>(scene_.objects[o].volume)].voxel(i, j, k);
              claims = static_cast<double>(v) >= s.lo && static_cast<double>(v) <= s.hi;
              break;
            }
            default: {
              if (!haveLps) {
                lps = g.indexToLps(Index3{i, j, k});
                haveLps = true;
              }
              if (s.kind == ObjectSource::Kind::Sphere) {
                claims = norm(lps - s.a) <= s.radius_mm;
              } else if (s.kind == ObjectSource::Kind::Box) {
                claims = lps[0] >= std::min(s.a[0], s.b[0]) && lps[0] <= std::max(s.a[0], s.b[0]) &&
                         lps[1] >= std::min(s.a[1], s.b[1]) && lps[1] <= std::max(s.a[1], s.b[1]) &&
                         lps[2] >= std::min(s.a[2], s.b[2]) && lps[2] <= std::max(s.a[2], s.b[2]);
              } else {
                const Vec3 ab = s.b - s.a;
                const double len2 = dot(ab, ab);
                const double t = len2 > 0 ? dot(lps - s.a, ab) / len2 : 0.0;
                claims = t >= 0.0 && t <= 1.0 && norm(lps - (s.a + t * ab)) <= s.radius_mm;
              }
            }
          }
          if (claims) {
            p->objects.at(i, j, k) = static_cast<std::uint8_t>(o + 1);
            break;
          }
        }
      }
    }
  });
  // Brick grid over voxels plus a one-voxel border (trilinear and nearest lookups reach it).
  p->bx = (n.x + kBrick - 1) / kBrick;
  p->by = (n.y + kBrick - 1) / kBrick;
  p->bz = (n.z + kBrick - 1) / kBrick;
  p->brickFlags.assign(static_cast<std::size_t>(p->bx * p->by * p->bz), 0);
  p->brickVisible.assign(p->brickFlags.size(), 0);
  p->brickObject.assign(p->brickFlags.size(), 0);
  p->brickTopImportance.assign(p->brickFlags.size(), -1.0f);
  const std::size_t nObj = scene_.objects.size();
  // Whether any object present among the voxels [i0, i1] x [j0, j1] x [k0, k1] (clipped to the
  // grid) has non-zero opacity for the values there; which ones, and whether a focus does.
  struct BlockClass {
    bool empty = true;
    bool focus = false;
    std::uint64_t visible = 0;
    std::uint8_t owner = 0;  // the object map's value on every voxel (0: none), 255 when mixed
    float top_importance = -1.0f;  // of the visible objects
  };
  auto classify = [&](std::int64_t i0, std::int64_t i1, std::int64_t j0, std::int64_t j1,
                      std::int64_t k0, std::int64_t k1, std::vector<float>& lo,
                      std::vector<float>& hi, std::vector<std::uint8_t>& present) {
    std::fill(lo.begin(), lo.end(), kInf);
    std::fill(hi.begin(), hi.end(), -kInf);
    std::fill(present.begin(), present.end(), std::uint8_t{0});
    i0 = std::max<std::int64_t>(0, i0);
    i1 = std::min(n.x - 1, i1);
    int owner = -1;
    // Row by row on raw pointers: this runs over every voxel about three times per prepare.
    for (std::int64_t k = std::max<std::int64_t>(0, k0); k <= std::min(n.z - 1, k1); ++k) {
      for (std::int64_t j = std::max<std::int64_t>(0, j0); j <= std::min(n.y - 1, j1); ++j) {
        const auto row = static_cast<std::size_t>(n.x * (j + n.y * k));
        const std::uint8_t* objects = p->objects.data() + row;
        for (std::int64_t i = i0; i <= i1; ++i) {
          if (objects[i] != 0) {
            present[static_cast<std::size_t>(objects[i] - 1)] = 1;
          }
          owner = owner == -1 || owner == objects[i] ? objects[i] : 255;
        }
        for (std::size_t v = 0; v < p->views.size(); ++v) {
          float a = lo[v];
          float b = hi[v];
          if (p->views[v].i16 != nullptr) {
            const std::int16_t* x = p->views[v].i16 + row;
            for (std::int64_t i = i0; i <= i1; ++i) {
              a = std::min(a, static_cast<float>(x[i]));
              b = std::max(b, static_cast<float>(x[i]));
            }
          } else {
            const float* x = p->views[v].f32 + row;
            for (std::int64_t i = i0; i <= i1; ++i) {
              a = std::min(a, x[i]);  // NaN voxels leave the range unchanged
              b = std::max(b, x[i]);
            }
          }
          lo[v] = a;
          hi[v] = b;
        }
      }
    }
    BlockClass c;
    c.owner = static_cast<std::uint8_t>(std::max(owner, 0));
    for (std::size_t o = 0; o < nObj; ++o) {
      if (!present[o]) {
        continue;
      }
      const auto v = static_cast<std::size_t>(scene_.objects[o].volume);
      if (p->tables[o].maxOpacity(lo[v], hi[v]) > 0.0f) {
        c.empty = false;
        c.focus = c.focus || p->focus[o];
        c.top_importance = std::max(c.top_importance, p->importance[o]);
        if (o < 64) {
          c.visible |= std::uint64_t{1} << o;
        }
      }
    }
    return c;
  };
  // A brick is interior when every sample in it (positions 8b - 0.5 .. 8b + 7.5, plus rounding)
  // has its whole trilinear cell inside the grid, with one voxel to spare.
  auto interiorAxis = [](std::int64_t b, std::int64_t size) {
    return b * kBrick - 2 >= 0 && b * kBrick + kBrick + 1 < size;
  };
  parallelFor(std::int64_t{0}, p->bz, [&](std::int64_t kb) {
    std::vector<float> lo(p->views.size());
    std::vector<float> hi(p->views.size());
    std::vector<std::uint8_t> present(nObj);
    for (std::int64_t jb = 0; jb < p->by; ++jb) {
      for (std::int64_t ib = 0; ib < p->bx; ++ib) {
        const BlockClass c =
            classify(ib * kBrick - 1, ib * kBrick + kBrick, jb * kBrick - 1, jb * kBrick + kBrick,
                     kb * kBrick - 1, kb * kBrick + kBrick, lo, hi, present);
        const bool interior =
            interiorAxis(ib, n.x) && interiorAxis(jb, n.y) && interiorAxis(kb, n.z);
        p->brickFlags[static_cast<std::size_t>(ib + p->bx * (jb + p->by * kb))] =
            static_cast<std::uint8_t>((c.empty ? 1 : 0) | (c.focus ? 2 : 0) | (interior ? 4 : 0));
        p->brickVisible[static_cast<std::size_t>(ib + p->bx * (jb + p->by * kb))] = c.visible;
        // The owner over the voxels and the one-voxel border, so a sample the brick walk
        // assigns to the brick within rounding of its faces still has its nearest voxel there.
        p->brickObject[static_cast<std::size_t>(ib + p->bx * (jb + p->by * kb))] = c.owner;
        p->brickTopImportance[static_cast<std::size_t>(ib + p->bx * (jb + p->by * kb))] =
            c.top_importance;
      }
    }
  });
  // Macro cells: what a ray crossing any of their bricks can meet.
  p->mx = (p->bx + kMacro - 1) / kMacro;
  p->my = (p->by + kMacro - 1) / kMacro;
  p->mz = (p->bz + kMacro - 1) / kMacro;
  p->macroVisible.assign(static_cast<std::size_t>(p->mx * p->my * p->mz), 0);
  p->macroFocus.assign(p->macroVisible.size(), 0);
  for (std::int64_t kb = 0; kb < p->bz; ++kb) {
    for (std::int64_t jb = 0; jb < p->by; ++jb) {
      for (std::int64_t ib = 0; ib < p->bx; ++ib) {
        const auto b = static_cast<std::size_t>(ib + p->bx * (jb + p->by * kb));
        const auto m =
            static_cast<std::size_t>(ib / kMacro + p->mx * (jb / kMacro + p->my * (kb / kMacro)));
        p->macroVisible[m] |= p->brickVisible[b];
        p->allVisible |= p->brickVisible[b];
        if (!(p->brickFlags[b] & 1) && (p->brickFlags[b] & 2)) {
          p->macroFocus[m] = 1;
        }
      }
    }
  }
  // Fine cell blocks: block B holds the trilinear cells i in [4B, 4B + 3], whose voxels (and
  // nearest voxels) are 4B .. 4B + 4; transparent blocks inside visible bricks are not sampled.
  // A block's voxels lie inside the bordered range its brick (B / 2) was classified over, so a
  // block in an empty brick is empty without a look at its voxels.
  p->cx = (n.x + kCell - 1) / kCell;
  p->cy = (n.y + kCell - 1) / kCell;
  p->cz = (n.z + kCell - 1) / kCell;
  p->cellEmpty.assign(static_cast<std::size_t>(p->cx * p->cy * p->cz), 0);
  parallelFor(std::int64_t{0}, p->cz, [&](std::int64_t kc) {
    std::vector<float> lo(p->views.size());
    std::vector<float> hi(p->views.size());
    std::vector<std::uint8_t> present(nObj);
    for (std::int64_t jc = 0; jc < p->cy; ++jc) {
      for (std::int64_t ic = 0; ic < p->cx; ++ic) {
        static_assert(kBrick == 2 * kCell, "a cell block is half a brick");
        const auto brick = static_cast<std::size_t>(ic / 2 + p->bx * (jc / 2 + p->by * (kc / 2)));
        const bool empty = (p->brickFlags[brick] & 1) != 0 ||
                           classify(ic * kCell, ic * kCell + kCell, jc * kCell, jc * kCell + kCell,
                                    kc * kCell, kc * kCell + kCell, lo, hi, present)
                               .empty;
        p->cellEmpty[static_cast<std::size_t>(ic + p->cx * (jc + p->cy * kc))] = empty ? 1 : 0;
      }
    }
  });
  p->gradients.resize(p->views.size());
  if (plan_.gradients && !scene_.effects.fast_gradients) {
    for (std::size_t v = 0; v < p->views.size(); ++v) {
      if (p->views[v].i16 != nullptr) {
        p->gradients[v].i16 = std::make_unique<detail::GradientBricks<std::int16_t>>(
            p->views[v], p->bx, p->by, p->bz);
      } else {
        p->gradients[v].f32 =
            std::make_unique<detail::GradientBricks<float>>(p->views[v], p->bx, p->by, p->bz);
      }
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      p->gradientToLps[static_cast<std::size_t>(3 * r + c)] =
          g.direction()[static_cast<std::size_t>(3 * r + c)] /
          g.spacing()[static_cast<std::size_t>(c)];
    }
  }
  // Volume thinning (Sec. 4.3): rank each voxel of a thinning object by gradient magnitude,
  // ties broken by curvature (|Laplacian|); a level S keeps the top fraction S.
  p->thinningRank.resize(nObj);
  for (std::size_t o = 0; o < nObj; ++o) {
    if (scene_.objects[o].sparseness != Sparseness::Thinning) {
      continue;
    }
    const VolumeView& v = p->views[static_cast<std::size_t>(scene_.objects[o].volume)];
    Volume<float> key(g, -1.0f);
    std::vector<float> keys;
    for (std::int64_t k = 0; k < n.z; ++k) {
      for (std::int64_t j = 0; j < n.y; ++j) {
        for (std::int64_t i = 0; i < n.x; ++i) {
          if (static_cast<std::size_t>(p->objects.at(i, j, k)) != o + 1) {
            continue;
          }
          const float gx = v.voxel(i + 1, j, k) - v.voxel(i - 1, j, k);
          const float gy = v.voxel(i, j + 1, k) - v.voxel(i, j - 1, k);
          const float gz = v.voxel(i, j, k + 1) - v.voxel(i, j, k - 1);
          const float lap = v.voxel(i + 1, j, k) + v.voxel(i - 1, j, k) + v.voxel(i, j + 1, k) +
                            v.voxel(i, j - 1, k) + v.voxel(i, j, k + 1) + v.voxel(i, j, k - 1) -
                            6.0f * v.voxel(i, j, k);
          const float kv = std::sqrt(gx * gx + gy * gy + gz * gz) + 1e-3f * std::abs(lap);
          key.at(i, j, k) = kv;
          keys.push_back(kv);
        }
      }
    }
    std::sort(keys.begin(), keys.end());
    Volume<std::uint8_t> rank(g, 0);
    for (std::size_t q = 0; q < key.voxelCount(); ++q) {
      const float kv = key.data()[q];
      if (kv < 0.0f || keys.empty()) {
        continue;
      }
      const auto pos =
          static_cast<double>(std::upper_bound(keys.begin(), keys.end(), kv) - keys.begin());
      rank.data()[q] = static_cast<std::uint8_t>(
          std::clamp(std::lround(255.0 * pos / static_cast<double>(keys.size())), 1L, 255L));
    }
    p->thinningRank[o] = std::move(rank);
  }
  float range = 1.0f;
  for (const auto& v : p->views) {
    range = std::max(range, v.hi - v.lo);
  }
  const double minSpacing = std::min({g.spacing()[0], g.spacing()[1], g.spacing()[2]});
  p->gradientScale = static_cast<float>(minSpacing / (0.25 * static_cast<double>(range)));
  prepared_ = std::move(p);
  if (stats != nullptr) {
    stats->plan.push_back({"prepare", msSince(t0)});
  }
}

namespace {

/// Footprint of the focus (depth of first and last visible hit) and, for AImC, the set of
/// objects each ray meets with non-zero opacity.
struct Footprint {
  FootprintDepth depth;
  std::vector<std::uint64_t> coverage;  // at half resolution
  int coverage_width = 0;
  int coverage_height = 0;
};

}  // namespace

/// The per-frame buffers (footprint, cut-out, levels of sparseness), kept for the next frame:
/// vectors that keep their capacity keep their pages, where fresh multi-megabyte buffers would
/// be faulted in again on every frame (measured: 21 -> 3 ms for a 512^2 cut-out).
struct Renderer::Frame {
  Footprint fp;
  std::vector<std::uint8_t> focusCandidate;
  CutoutBuffer cut;
  CutoutWorkspace cutWork;
  std::vector<float> smooth;
  std::vector<float> weight, half, sparse;
};

namespace {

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

}  // namespace

namespace {

/// Calls fn(x0, x1, y0, y1, farthest) for the pixel rectangle each brick holding a visible
/// focus object projects to (clipped to the image) and the distance of its farthest corner.
template <typename PreparedT, typename Fn>
void forEachFocusBrickRect(const PreparedT& P, const Geometry& g, const Camera& camera, Fn fn) {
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
        if (!(P.brickFlags[static_cast<std::size_t>(ib + P.bx * (jb + P.by * kb))] & 2)) {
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

}  // namespace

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
    prepared_.reset();
    return;
  }
  for (std::size_t o = 0; o < scales.size(); ++o) {
    const SceneObject& obj = scene_.objects[o];
    const VolumeView& v = prepared_->views[static_cast<std::size_t>(obj.volume)];
    prepared_->tables[o] =
        TfTable(scaledOpacity(obj.tf, obj.opacity_scale), static_cast<double>(v.lo),
                static_cast<double>(v.hi), prepared_->step);
  }
}

std::optional<PickResult> Renderer::pick(const Camera& camera, double x, double y,
                                         float min_alpha) {
  if (!prepared_) {
    prepare(nullptr);
  }
  const Prepared& P = *prepared_;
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
    st.plan.push_back({"prepare", 0.0});  // cached: only the camera changed
  }
  const Prepared& P = *prepared_;
  Camera camera = cameraIn != nullptr ? *cameraIn : scene_.camera;
  camera.validate();
  const int ds = std::max(1, options.downsample);
  camera.width = std::max(1, camera.width / ds);
  camera.height = std::max(1, camera.height / ds);
  const int W = camera.width;
  const int H = camera.height;
  const Geometry& g = scene_.geometry();
  const float step = P.step;
  const PixelRays rays(camera, g);  // after the downsampled size is set
  const std::size_t nObj = scene_.objects.size();
  const bool skip = options.skip_empty_space;

  // Brick skipping: advance t past the current brick when it is empty (or holds no focus).
  auto brickExit = [](const IndexRay& r, float t) { return t + distanceToBrickExit(r, t); };

  // ---- footprint -------------------------------------------------------------------------
  if (!frame_) {
    frame_ = std::make_unique<Frame>();
  }
  Frame& frame = *frame_;
  Footprint& fp = frame.fp;
  fp.coverage.clear();
  fp.coverage_width = fp.coverage_height = 0;
  const bool brickFootprint =
      plan_.has("footprint") && scene_.effects.fast_cutout && !plan_.footprint_all_objects;
  if (brickFootprint) {
    // Fast approximate footprint (Sec. 4.4): the focus bricks' boxes, projected; their
    // farthest corner gives the last hit.
    const auto t0 = std::chrono::steady_clock::now();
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
    forEachFocusBrickRect(P, g, camera, [&](int xa, int xb, int ya, int yb, float dmax) {
      for (int y = ya; y <= yb; ++y) {
        for (int x = xa; x <= xb; ++x) {
          float& f = fp.depth.last_hit[static_cast<std::size_t>(x + W * y)];
          f = std::isfinite(f) ? std::max(f, dmax) : dmax;
          fp.depth.importance[static_cast<std::size_t>(x + W * y)] = focusImportance;
        }
      }
    });
    st.plan.push_back({"footprint", msSince(t0)});
  } else if (plan_.has("footprint")) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    fp.depth.width = W;
    fp.depth.height = H;
    fp.depth.last_hit.assign(n, kInf);
    fp.depth.importance.assign(n, 0.0f);
    const bool needCoverage = plan_.footprint_all_objects;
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
            P.views[static_cast<std::size_t>(scene_.objects[uo].volume)].sample(px, py, pz);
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
            if (!(f & 1) && (f & 2)) {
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
        // whole. A coverage ray (it records no depth) ends once it has met every object
        // visible anywhere.
        detail::BrickWalk macro(r, P.mx, P.my, P.mz, kBrick * kMacro);
        const std::int64_t nb[3] = {P.bx, P.by, P.bz};
        float t = r.t0;
        while (t < r.t1) {
          const std::size_t mi = macro.index();
          const float tm = std::min(macro.exit(), r.t1);
          if (coverage && cover == P.allVisible) {
            break;
          }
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
    // Focus depth at full resolution, only where a focus brick projects (one pixel margin),
    // and only when a cut-out (or halo) will read it: image-space AImC needs coverage alone.
    const bool needDepth = plan_.has("cutout");
    std::vector<std::uint8_t>& focusCandidate = frame.focusCandidate;
    focusCandidate.assign(n, skip || !needDepth ? 0 : 1);
    if (skip && needDepth) {
      forEachFocusBrickRect(P, g, camera, [&](int xa, int xb, int ya, int yb, float) {
        for (int y = std::max(0, ya - 1); y <= std::min(H - 1, yb + 1); ++y) {
          for (int x = std::max(0, xa - 1); x <= std::min(W - 1, xb + 1); ++x) {
            focusCandidate[static_cast<std::size_t>(x + W * y)] = 1;
          }
        }
      });
    }
    forEachTile(W, H, options.threads, options.cancel, [&](int x0, int y0, int x1, int y1) {
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = static_cast<std::size_t>(x + W * y);
          if (!focusCandidate[i]) {
            continue;
          }
          float last = kInf;
          float imp = 0.0f;
          std::uint64_t cover = 0;
          castFootprintRay(rays.at(x, y), options.jitter ? pixelJitter(x, y) : 0.5f, false, last,
                           imp, cover);
          fp.depth.last_hit[i] = last;
          fp.depth.importance[i] = imp;
        }
      }
    });
    // Object coverage for AImC at half resolution: the footprints are dilated and averaged
    // into smooth weights anyway (Sec. 4.2), so one ray per 2 x 2 pixels is enough.
    if (needCoverage) {
      fp.coverage_width = (W + 1) / 2;
      fp.coverage_height = (H + 1) / 2;
      fp.coverage.assign(static_cast<std::size_t>(fp.coverage_width) *
                             static_cast<std::size_t>(fp.coverage_height),
                         0);
      forEachTile(fp.coverage_width, fp.coverage_height, options.threads, options.cancel,
                  [&](int x0, int y0, int x1, int y1) {
                    for (int y = y0; y < y1; ++y) {
                      for (int x = x0; x < x1; ++x) {
                        float last = kInf;
                        float imp = 0.0f;
                        std::uint64_t cover = 0;
                        castFootprintRay(rays.at(2.0 * x + 0.5, 2.0 * y + 0.5),
                                         options.jitter ? pixelJitter(x, y) : 0.5f, true, last, imp,
                                         cover);
                        fp.coverage[static_cast<std::size_t>(x + fp.coverage_width * y)] = cover;
                      }
                    }
                  });
    }
    st.plan.push_back({"footprint", msSince(t0)});
  }

  // ---- cut-out ---------------------------------------------------------------------------
  CutoutBuffer& cut = frame.cut;
  if (plan_.has("cutout")) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool conical = scene_.compositing != Compositing::MImPCylindrical &&
                         scene_.compositing != Compositing::VPImCLocal;
    buildCutout(fp.depth, camera, conical, scene_.effects.cutout_slope, cut, frame.cutWork);
    if (scene_.effects.fast_cutout) {
      // Smooth the blocky brick cut (Sec. 4.4) with a 5 x 5 box over the finite depths.
      std::vector<float>& smooth = frame.smooth;
      smooth = cut.depth;
      for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
          if (!std::isfinite(cut.depth[cut.index(x, y)])) {
            continue;
          }
          float sum = 0.0f;
          int count = 0;
          for (int dy = -2; dy <= 2; ++dy) {
            for (int dx = -2; dx <= 2; ++dx) {
              const float e =
                  cut.depth[cut.index(std::clamp(x + dx, 0, W - 1), std::clamp(y + dy, 0, H - 1))];
              if (std::isfinite(e)) {
                sum += e;
                ++count;
              }
            }
          }
          smooth[cut.index(x, y)] = sum / static_cast<float>(count);
        }
      }
      cut.depth.swap(smooth);
    }
    st.plan.push_back({"cutout", msSince(t0)});
    if (buffers != nullptr) {
      buffers->cut_depth = cut.depth;
    }
  }
  const bool cutActive = plan_.cut_depth;

  // ---- importance (levels of sparseness, Eq. 4.1) -----------------------------------------
  std::vector<float>& sparse = frame.sparse;
  sparse.clear();
  if (plan_.has("importance")) {
    const auto t0 = std::chrono::steady_clock::now();
    // On the half-resolution coverage grid, then copied to every pixel of each 2 x 2 block.
    const int cw = fp.coverage_width;
    const int ch = fp.coverage_height;
    const std::size_t nc = static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch);
    std::vector<float>& weight = frame.weight;
    weight.assign(nc * nObj, 0.0f);
    const bool image = scene_.compositing == Compositing::AImCImage;
    const double r = std::max(0.5, 0.5 * scene_.effects.footprint_dilation_px);  // half-res pixels
    for (std::size_t o = 0; o < nObj; ++o) {
      std::vector<bool> seed(nc);
      bool any = false;
      for (std::size_t i = 0; i < nc; ++i) {
        seed[i] = (fp.coverage[i] >> o) & 1u;
        any = any || seed[i];
      }
      if (!any) {
        continue;
      }
      if (!image) {
        for (std::size_t i = 0; i < nc; ++i) {
          weight[i * nObj + o] = seed[i] ? 1.0f : 0.0f;
        }
        continue;
      }
      // Dilated footprint with a linear fall-off: weights fall smoothly from 1 to 0.
      const auto nearest = nearestSeed(cw, ch, seed);
      for (std::size_t i = 0; i < nc; ++i) {
        const int sd = nearest[i];
        if (sd < 0) {
          continue;
        }
        const double dx = static_cast<double>(static_cast<int>(i) % cw - sd % cw);
        const double dy = static_cast<double>(static_cast<int>(i) / cw - sd / cw);
        weight[i * nObj + o] =
            static_cast<float>(std::clamp(1.0 - std::sqrt(dx * dx + dy * dy) / r, 0.0, 1.0));
      }
    }
    std::vector<float>& half = frame.half;
    half.assign(nc * nObj, 1.0f);
    for (std::size_t i = 0; i < nc; ++i) {
      double sum = 0.0;
      for (std::size_t o = 0; o < nObj; ++o) {
        sum += static_cast<double>(P.importance[o] * weight[i * nObj + o]);
      }
      if (sum <= 0.0) {
        continue;  // no importance on this ray: every object stays dense (S = 1)
      }
      for (std::size_t o = 0; o < nObj; ++o) {
        const float w = weight[i * nObj + o];
        half[i * nObj + o] =
            w > 0.0f ? static_cast<float>(static_cast<double>(P.importance[o] * w) / sum) : 1.0f;
      }
    }
    const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    sparse.resize(n * nObj);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const std::size_t src = static_cast<std::size_t>(x / 2 + cw * (y / 2)) * nObj;
        std::copy_n(half.begin() + static_cast<std::ptrdiff_t>(src), nObj,
                    sparse.begin() +
                        static_cast<std::ptrdiff_t>(static_cast<std::size_t>(x + W * y) * nObj));
      }
    }
    st.plan.push_back({"importance", msSince(t0)});
    if (buffers != nullptr) {
      buffers->sparseness = sparse;
      buffers->objects = static_cast<int>(nObj);
    }
  }

  // ---- main cast -------------------------------------------------------------------------
  RgbaImage image(W, H);
  const auto tMain = std::chrono::steady_clock::now();
  Vec3 right;
  Vec3 up;
  camera.basis(right, up);
  const Vec3 viewDir = camera.viewDirection();
  const KernelLight light = detail::kernelLight(P.gradientToLps, viewDir);
  // The cut-out wall's normal at a pixel (LPS): the cone's slope along the direction to the
  // nearest footprint pixel; the kernel and the general loop both blend it in behind the cut.
  auto wallNormal = [&](std::size_t pix) {
    const Vec3 u =
        static_cast<double>(cut.dir_x[pix]) * right + static_cast<double>(-cut.dir_y[pix]) * up;
    return normalized((1.0 / scene_.effects.cutout_slope) * u + viewDir);
  };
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
  const bool twoLevel = plan_.two_level;
  const bool fastGradients = scene_.effects.fast_gradients;
  const Compositing mode = plan_.focus.empty() || scene_.compositing == Compositing::VPImCGlobal
                               ? Compositing::None
                               : scene_.compositing;
  // Visibility (Sec. 5.1): per pixel and object, the opacity the object adds after what lies
  // in front. Local VPImC (Eq. 5.1) composites the context in front of the focus separately
  // (occluder) and rescales it after the cast.
  const bool wantVisibility = plan_.visibility;
  const bool localVp = mode == Compositing::VPImCLocal;
  const std::size_t nPix = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  std::vector<float> pixelVis(wantVisibility ? nPix * nObj : 0, 0.0f);
  std::vector<float> occVis(localVp ? nPix * nObj : 0, 0.0f);
  std::vector<Rgba> occluder(localVp ? nPix : 0);
  // Plain DVR runs the dedicated kernel: one volume, one shading choice, no importance effect.
  const bool kernelShaded = scene_.objects.front().shaded;
  // The kernel covers DVR-style objects with opacity sparseness (shaded cut-out walls
  // included); every other style or scheme takes the general loop.
  bool plainDvr = !twoLevel && !scene_.effects.tone_shading && !wantVisibility && !localVp &&
                  !options.general_loop;
  for (const SceneObject& o : scene_.objects) {
    plainDvr = plainDvr && o.style == Style::DVR && o.volume == scene_.objects.front().volume &&
               o.shaded == kernelShaded &&
               (mode == Compositing::None || o.sparseness == Sparseness::Opacity);
  }
  const VolumeView& kernelVolume = P.views[static_cast<std::size_t>(scene_.objects.front().volume)];
  const detail::VolumeGradients& kernelGradients =
      P.gradients[static_cast<std::size_t>(scene_.objects.front().volume)];
  forEachTile(W, H, options.threads, options.cancel, [&](int x0, int y0, int x1, int y1) {
    Counters c;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const std::size_t pix = static_cast<std::size_t>(x + W * y);
        const IndexRay r = rays.at(x, y);
        Rgba acc{};
        ++c.rays;
        if (!r.hit) {
          image.pixels[pix] = acc;
          continue;
        }
        if (plainDvr) {
          const float jit = options.jitter ? pixelJitter(x, y) : 0.5f;
          KernelPixel kp;
          if (cutActive) {
            kp.cut_depth = cut.depth[pix];
            kp.cut_importance = cut.importance[pix];
            // Shaded: the wall just behind the cut takes the wall's normal (general loop: the
            // same blend in double precision).
            if (kernelShaded && cut.distance_px[pix] > 0.0f && std::isfinite(kp.cut_depth)) {
              const Vec3 wall = wallNormal(pix);
              kp.wall = true;
              kp.wall_layer = static_cast<float>(scene_.effects.wall_layer_mm);
              detail::gradientSpace(P.gradientToLps, wall, kp.wall_x, kp.wall_y, kp.wall_z);
              kp.wall_dot_view = static_cast<float>(dot(wall, viewDir));
            }
          }
          if (!sparse.empty()) {
            kp.sparse = &sparse[pix * nObj];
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
                run(tag, shadedTag, std::integral_constant<KernelMode, KernelMode::Sparse>{});
                break;
              case Compositing::AImCObject:
                run(tag, shadedTag,
                    std::integral_constant<KernelMode, KernelMode::SparseInFront>{});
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
          image.pixels[pix] = acc;
          continue;
        }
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
          const SceneObject& so = scene_.objects[static_cast<std::size_t>(segObj)];
          Rgba out = seg;
          auto fromValue = [&](float v, float alpha) {
            const TfPoint tp = so.tf.evaluate(static_cast<double>(v));
            const float a = std::clamp(alpha, 0.0f, 1.0f) * segS;
            return Rgba{static_cast<float>(tp.r) * a, static_cast<float>(tp.g) * a,
                        static_cast<float>(tp.b) * a, a};
          };
          if (segStyle == Style::MIP && segN > 0) {
            out = fromValue(
                segMax, static_cast<float>(so.tf.evaluate(static_cast<double>(segMax)).opacity));
          } else if (segStyle == Style::LocalMIP && segN > 0) {
            const float v = segLocal > -kInf ? segLocal : segMax;
            out = fromValue(v, static_cast<float>(so.tf.evaluate(static_cast<double>(v)).opacity));
          } else if (segStyle == Style::Summation && segN > 0) {
            out = fromValue(segSumV / static_cast<float>(segN), 1.0f - std::exp(-segSumTau));
          }
          if (wantVisibility) {
            pixelVis[pix * nObj + static_cast<std::size_t>(segObj)] += (1.0f - acc.a) * out.a;
          }
          compositeBehind(acc, out);
          ++c.segments;
          segObj = -1;
        };
        // Samples at t0 + (k + u) step; each stands for [t - step/2, t + step/2] clipped to the
        // volume, so the first and last carry their true lengths (opacity-corrected below).
        const float jitter = options.jitter ? pixelJitter(x, y) : 0.5f;
        float covered = r.t0;  // the samples' intervals tile [t0, t1] exactly
        // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): t is distance along the ray
        for (float t = r.t0 + jitter * step; t - 0.5f * step < r.t1; t += step) {
          const float px = r.ox + t * r.dx, py = r.oy + t * r.dy, pz = r.oz + t * r.dz;
          const std::size_t brick = P.brickIndex(px, py, pz);
          if (skip && (P.brickFlags[brick] & 1)) {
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
          const SceneObject& so = scene_.objects[uo];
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
            const int period =
                S <= 1e-3f ? 0 : std::max(1, static_cast<int>(std::lround(1.0f / S)));
            const long i = std::lround(px), j = std::lround(py), k = std::lround(pz);
            const int on =
                period == 0 ? 0 : (i % period == 0) + (j % period == 0) + (k % period == 0);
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
            const Vec3 gl =
                P.gradientToLps * Vec3{static_cast<double>(g3[0]), static_cast<double>(g3[1]),
                                       static_cast<double>(g3[2])};
            gradMag = static_cast<float>(norm(gl));
            normal = gradMag > 1e-6f ? (1.0 / static_cast<double>(gradMag)) * gl : Vec3{0, 0, 0};
            // Just behind a cut-out wall the wall's normal takes over from the gradient.
            if (cutActive && so.shaded && P.importance[uo] < cutImportance &&
                cut.distance_px[pix] > 0.0f && std::isfinite(cutDepth) && t >= cutDepth &&
                static_cast<double>(t) <
                    static_cast<double>(cutDepth) + scene_.effects.wall_layer_mm) {
              const Vec3 wall = wallNormal(pix);
              const double w = static_cast<double>(t - cutDepth) / scene_.effects.wall_layer_mm;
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
            if (scene_.effects.tone_shading) {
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
              Rgba& occ = occluder[pix];
              occVis[pix * nObj + uo] += (1.0f - occ.a) * s.a;
              compositeBehind(occ, s);
            }
            continue;
          }
          if (!twoLevel) {
            if (s.a <= 0.0f) {
              continue;
            }
            if (wantVisibility) {
              pixelVis[pix * nObj + uo] += (1.0f - acc.a) * s.a;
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
        image.pixels[pix] = acc;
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
  st.plan.push_back({"main_cast", msSince(tMain)});

  // ---- local VPImC (Eq. 5.1) ---------------------------------------------------------------
  if (localVp) {
    const auto t0 = std::chrono::steady_clock::now();
    // S_o of Eq. 4.1 for the context in front of the focus: I_c / (I_c + I_f), with the most
    // important context and focus objects.
    double focusI = 0.0;
    double contextI = 0.0;
    for (std::size_t o = 0; o < nObj; ++o) {
      (P.focus[o] ? focusI : contextI) =
          std::max(P.focus[o] ? focusI : contextI, static_cast<double>(P.importance[o]));
    }
    LocalVpimcStats& lv = st.local_vpimc;
    lv.target = focusI + contextI > 0.0 ? contextI / (focusI + contextI) : 1.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < nPix; ++i) {
      if (cut.depth[i] > -kInf) {
        sum += static_cast<double>(occluder[i].a);
        ++lv.footprint_pixels;
      }
    }
    lv.alpha_avg = lv.footprint_pixels > 0 ? sum / static_cast<double>(lv.footprint_pixels) : 0.0;
    // alpha_avg = 0 (a transparent occluder) or no footprint: nothing to rescale.
    lv.scale = lv.alpha_avg > 0.0 ? lv.target / lv.alpha_avg : 1.0;
    for (std::size_t i = 0; i < nPix; ++i) {
      Rgba occ = occluder[i];
      if (occ.a <= 0.0f) {
        continue;
      }
      const float a2 = std::min(1.0f, static_cast<float>(static_cast<double>(occ.a) * lv.scale));
      const float f = a2 / occ.a;
      occ = {occ.r * f, occ.g * f, occ.b * f, a2};
      if (wantVisibility) {
        for (std::size_t o = 0; o < nObj; ++o) {
          pixelVis[i * nObj + o] = f * occVis[i * nObj + o] + (1.0f - a2) * pixelVis[i * nObj + o];
        }
      }
      Rgba out = occ;
      compositeBehind(out, image.pixels[i]);
      image.pixels[i] = out;
    }
    st.plan.push_back({"vpimc_local", msSince(t0)});
  }

  // ---- visibility (Sec. 5.1) ---------------------------------------------------------------
  if (wantVisibility) {
    const auto t0 = std::chrono::steady_clock::now();
    st.objects.resize(nObj);
    for (std::size_t o = 0; o < nObj; ++o) {
      ObjectVisibility& ov = st.objects[o];
      ov.name = scene_.objects[o].name;
      ov.importance = scene_.objects[o].importance;
      double v = 0.0;
      std::int64_t area = 0;
      for (std::size_t i = 0; i < nPix; ++i) {
        const float pv = pixelVis[i * nObj + o];
        v += static_cast<double>(pv);
        area += pv > 0.0f ? 1 : 0;
      }
      ov.visibility = v;
      ov.projected_area = area;
      ov.normalised_visibility = area > 0 ? v / static_cast<double>(area) : 0.0;
    }
    st.plan.push_back({"visibility", msSince(t0)});
    if (buffers != nullptr) {
      buffers->visibility = pixelVis;
      buffers->objects = static_cast<int>(nObj);
    }
  }

  // ---- halo ------------------------------------------------------------------------------
  if (plan_.has("halo")) {
    const auto t0 = std::chrono::steady_clock::now();
    const float width = static_cast<float>(scene_.effects.halo_width_px / ds);
    const auto& hc = scene_.effects.halo_rgb;
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      const float d = cut.distance_px[i];
      if (d > 0.0f && d <= width) {
        const float w = 0.85f * (1.0f - d / width);
        Rgba& p = image.pixels[i];
        p = {p.r * (1 - w) + static_cast<float>(hc[0]) * w,
             p.g * (1 - w) + static_cast<float>(hc[1]) * w,
             p.b * (1 - w) + static_cast<float>(hc[2]) * w, p.a * (1 - w) + w};
      }
    }
    st.plan.push_back({"halo", msSince(t0)});
  }
  st.samples = aSamples;
  st.rays = aRays;
  st.rays_terminated_early = aEarly;
  st.bricks_skipped = aSkipped;
  st.gradient_evaluations = aGrad;
  st.samples_cut = aCut;
  st.cells_skipped = aCells;
  st.segments = aSeg;
  st.gradient_bricks_built = gradientBricksBuilt() - builtBefore;
  return image;
}

}  // namespace idv::importance
