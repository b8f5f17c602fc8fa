#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <variant>

#include "BlockStats.h"
#include "DvrKernel.h"
#include "PreparedScene.h"
#include "idv/core/Parallel.h"

namespace idv::importance::detail {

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

namespace {

/// The voxels of one volume as the renderer reads them, and the range of its finite values.
VolumeView valueView(const VolumeRef& ref, const Size3& n) {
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
            if (std::is_same_v<T, std::int16_t> || std::isfinite(f)) {  // int16: always finite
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
  return v;
}

/// Per object: its table (opacity corrected for the step), importance and whether it is focus.
void objectTables(const Scene& scene, PreparedScene& p) {
  const auto focus = scene.focusObjects();
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& obj = scene.objects[o];
    const VolumeView& v = p.views[static_cast<std::size_t>(obj.volume)];
    p.tables.emplace_back(scaledOpacity(obj.tf, obj.opacity_scale), v.lo, v.hi, p.step);
    p.importance.push_back(static_cast<float>(obj.importance));
    p.focus.push_back(std::find(focus.begin(), focus.end(), static_cast<int>(o)) != focus.end());
    // Summation: the volume's value range and its largest extent unless the object says.
    const Geometry& g = scene.geometry();
    const double lo = std::isnan(obj.summation_lo) ? static_cast<double>(v.lo) : obj.summation_lo;
    double hi = std::isnan(obj.summation_hi) ? static_cast<double>(v.hi) : obj.summation_hi;
    hi = hi > lo ? hi : lo + 1.0;
    double length = obj.summation_length_mm;
    if (!(length > 0.0)) {
      length = std::max({static_cast<double>(g.size().x) * g.spacing()[0],
                         static_cast<double>(g.size().y) * g.spacing()[1],
                         static_cast<double>(g.size().z) * g.spacing()[2]});
    }
    p.summation.push_back({static_cast<float>(lo), static_cast<float>(1.0 / (hi - lo)),
                           static_cast<float>(1.0 / length)});
  }
}

void objectMap(const Scene& scene, PreparedScene& p) {
  const Geometry& g = scene.geometry();
  const Size3 n = g.size();
  // Object map: every voxel belongs to the most important object whose source claims it.
  p.objects = Volume<std::uint8_t>(g, 0);
  std::vector<std::size_t> order(scene.objects.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  // Ties go to the more specific source: an inner organ as important as the body around it
  // keeps its voxels.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const SceneObject& x = scene.objects[a];
    const SceneObject& y = scene.objects[b];
    if (x.importance != y.importance) {
      return x.importance > y.importance;
    }
    return x.source.kind != ObjectSource::Kind::Everything &&
           y.source.kind == ObjectSource::Kind::Everything;
  });
  // Objects drawn from the label volume and the whole volume only (a detected chest: findings,
  // their context bands, the rest): the claiming object depends on the label value alone, a
  // table lookup per voxel instead of a walk over the objects.
  const bool byLabel = scene.labels != nullptr &&
                       std::all_of(scene.objects.begin(), scene.objects.end(), [](const auto& o) {
                         return o.source.kind == ObjectSource::Kind::Label ||
                                o.source.kind == ObjectSource::Kind::Everything;
                       });
  if (byLabel) {
    std::vector<std::uint8_t> claimant(std::size_t{65536}, 0);
    for (std::size_t l = 0; l < claimant.size(); ++l) {
      for (const std::size_t o : order) {
        const ObjectSource& s = scene.objects[o].source;
        if (s.kind == ObjectSource::Kind::Everything ||
            (s.label == 0 ? l != 0 : l == static_cast<std::size_t>(s.label))) {
          claimant[l] = static_cast<std::uint8_t>(o + 1);
          break;
        }
      }
    }
    const std::uint16_t* labels = scene.labels->voxels().data();
    std::uint8_t* objects = p.objects.data();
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
          const ObjectSource& s = scene.objects[o].source;
          bool claims = false;
          switch (s.kind) {
            case ObjectSource::Kind::Everything:
              claims = true;
              break;
            case ObjectSource::Kind::Label:
              claims = s.label == 0 ? scene.labels->voxels().at(i, j, k) != 0
                                    : scene.labels->voxels().at(i, j, k) == s.label;
              break;
            case ObjectSource::Kind::IntensityRange: {
              const float v =
                  p.views[static_cast<std::size_t>(scene.objects[o].volume)].voxel(i, j, k);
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
            p.objects.at(i, j, k) = static_cast<std::uint8_t>(o + 1);
            break;
          }
        }
      }
    }
  });
}

/// What a block of voxels holds (classifyBlock).
struct BlockClass {
  bool empty = true;
  bool focus = false;
  std::uint64_t visible = 0;
  std::uint8_t owner = 0;        // the object map's value on every voxel (0: none), 255 when mixed
  float top_importance = -1.0f;  // of the visible objects
};

/// Whether any object present in a block (present(o)) has non-zero opacity for the values
/// there (lo, hi per volume); which ones, whether a focus does and the top importance.
template <typename Present>
BlockClass classifyRanges(const Scene& scene, const PreparedScene& p, std::uint8_t owner,
                          const float* lo, const float* hi, Present present) {
  BlockClass c;
  c.owner = owner;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    if (!present(o)) {
      continue;
    }
    const auto v = static_cast<std::size_t>(scene.objects[o].volume);
    if (p.tables[o].maxOpacity(lo[v], hi[v]) > 0.0f) {
      c.empty = false;
      c.focus = c.focus || p.focus[o];
      c.top_importance = std::max(c.top_importance, p.importance[o]);
      if (o < 64) {
        c.visible |= std::uint64_t{1} << o;
      }
    }
  }
  return c;
}

/// Whether any object present among the voxels [i0, i1] x [j0, j1] x [k0, k1] (clipped to the
/// grid) has non-zero opacity for the values there, voxel by voxel (scenes of more objects than
/// BlockStats records). lo, hi (per volume) and present (per object) are the caller's scratch.
BlockClass classifyBlock(const Scene& scene, const PreparedScene& p, std::int64_t i0,
                         std::int64_t i1, std::int64_t j0, std::int64_t j1, std::int64_t k0,
                         std::int64_t k1, std::vector<float>& lo, std::vector<float>& hi,
                         std::vector<std::uint8_t>& present) {
  const Size3 n = scene.geometry().size();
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
      const std::uint8_t* objects = p.objects.data() + row;
      for (std::int64_t i = i0; i <= i1; ++i) {
        if (objects[i] != 0) {
          present[static_cast<std::size_t>(objects[i] - 1)] = 1;
        }
        owner = owner == -1 || owner == objects[i] ? objects[i] : 255;
      }
      for (std::size_t v = 0; v < p.views.size(); ++v) {
        float a = lo[v];
        float b = hi[v];
        if (p.views[v].i16 != nullptr) {
          const std::int16_t* x = p.views[v].i16 + row;
          for (std::int64_t i = i0; i <= i1; ++i) {
            a = std::min(a, static_cast<float>(x[i]));
            b = std::max(b, static_cast<float>(x[i]));
          }
        } else {
          const float* x = p.views[v].f32 + row;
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
  return classifyRanges(scene, p, static_cast<std::uint8_t>(std::max(owner, 0)), lo.data(),
                        hi.data(), [&](std::size_t o) { return present[o] != 0; });
}

/// The same from a block's statistics (BlockStats: values are object-map values).
BlockClass classifyStats(const Scene& scene, const PreparedScene& p, const BlockStats& s,
                         std::size_t block) {
  const std::uint64_t values = s.values[block];
  // One value on every voxel: it owns the block (0: none); several: 255.
  const auto owner =
      static_cast<std::uint8_t>(std::popcount(values) == 1 ? std::countr_zero(values) : 255);
  return classifyRanges(scene, p, owner, s.lo.data() + block * s.volumes,
                        s.hi.data() + block * s.volumes,
                        [&](std::size_t o) { return ((values >> (o + 1)) & 1U) != 0; });
}

/// The block statistics of `lattice`, or none when the scene has more objects than they record
/// (classifyBlock then reads each block's voxels).
std::optional<BlockStats> statsIfRecordable(const PreparedScene& p, std::size_t objects,
                                            const WindowLattice& lattice) {
  if (objects > kBlockStatsMaxValue) {
    return std::nullopt;
  }
  return blockStats(p.views, p.objects, lattice);
}

/// Bricks of kBrick^3 voxels: flags, visible objects, owner and top importance.
void brickGrid(const Scene& scene, PreparedScene& p) {
  const Size3 n = scene.geometry().size();
  const std::size_t nObj = scene.objects.size();
  p.bx = (n.x + kBrick - 1) / kBrick;
  p.by = (n.y + kBrick - 1) / kBrick;
  p.bz = (n.z + kBrick - 1) / kBrick;
  p.brickFlags.assign(static_cast<std::size_t>(p.bx * p.by * p.bz), 0);
  p.brickVisible.assign(p.brickFlags.size(), 0);
  p.brickObject.assign(p.brickFlags.size(), 0);
  p.brickTopImportance.assign(p.brickFlags.size(), -1.0f);
  // A brick is interior when every sample in it (positions 8b - 0.5 .. 8b + 7.5, plus rounding)
  // has its whole trilinear cell inside the grid, with one voxel to spare.
  auto interiorAxis = [](std::int64_t b, std::int64_t size) {
    return b * kBrick - 2 >= 0 && b * kBrick + kBrick + 1 < size;
  };
  // Each brick is classified over its voxels and a one-voxel border: 8b - 1 .. 8b + 8.
  const std::optional<BlockStats> stats =
      statsIfRecordable(p, nObj, {kBrick, -1, kBrick + 2, p.bx, p.by, p.bz});
  parallelFor(std::int64_t{0}, p.bz, [&](std::int64_t kb) {
    std::vector<float> lo(p.views.size());
    std::vector<float> hi(p.views.size());
    std::vector<std::uint8_t> present(nObj);
    for (std::int64_t jb = 0; jb < p.by; ++jb) {
      for (std::int64_t ib = 0; ib < p.bx; ++ib) {
        const BlockClass c =
            stats ? classifyStats(scene, p, *stats, stats->index(ib, jb, kb))
                  : classifyBlock(scene, p, ib * kBrick - 1, ib * kBrick + kBrick, jb * kBrick - 1,
                                  jb * kBrick + kBrick, kb * kBrick - 1, kb * kBrick + kBrick, lo,
                                  hi, present);
        const bool interior =
            interiorAxis(ib, n.x) && interiorAxis(jb, n.y) && interiorAxis(kb, n.z);
        p.brickFlags[static_cast<std::size_t>(ib + p.bx * (jb + p.by * kb))] =
            static_cast<std::uint8_t>((c.empty ? kBrickEmpty : 0) | (c.focus ? kBrickFocus : 0) |
                                      (interior ? kBrickInterior : 0));
        p.brickVisible[static_cast<std::size_t>(ib + p.bx * (jb + p.by * kb))] = c.visible;
        // The owner over the voxels and the one-voxel border, so a sample the brick walk
        // assigns to the brick within rounding of its faces still has its nearest voxel there.
        p.brickObject[static_cast<std::size_t>(ib + p.bx * (jb + p.by * kb))] = c.owner;
        p.brickTopImportance[static_cast<std::size_t>(ib + p.bx * (jb + p.by * kb))] =
            c.top_importance;
      }
    }
  });
}

void macroGrid(PreparedScene& p) {
  // Macro cells: what a ray crossing any of their bricks can meet.
  p.mx = (p.bx + kMacro - 1) / kMacro;
  p.my = (p.by + kMacro - 1) / kMacro;
  p.mz = (p.bz + kMacro - 1) / kMacro;
  p.macroVisible.assign(static_cast<std::size_t>(p.mx * p.my * p.mz), 0);
  p.macroFocus.assign(p.macroVisible.size(), 0);
  p.objectBoxes.assign(std::min<std::size_t>(p.importance.size(), 64), {});
  for (std::int64_t kb = 0; kb < p.bz; ++kb) {
    for (std::int64_t jb = 0; jb < p.by; ++jb) {
      for (std::int64_t ib = 0; ib < p.bx; ++ib) {
        const auto b = static_cast<std::size_t>(ib + p.bx * (jb + p.by * kb));
        const auto m =
            static_cast<std::size_t>(ib / kMacro + p.mx * (jb / kMacro + p.my * (kb / kMacro)));
        p.macroVisible[m] |= p.brickVisible[b];
        p.allVisible |= p.brickVisible[b];
        const std::int64_t brick[3] = {ib, jb, kb};
        for (std::uint64_t v = p.brickVisible[b]; v != 0; v &= v - 1) {
          PreparedScene::ObjectBox& box =
              p.objectBoxes[static_cast<std::size_t>(std::countr_zero(v))];
          for (int a = 0; a < 3; ++a) {
            const auto lo = static_cast<float>(brick[a] * kBrick) - 0.5f;
            box.lo[a] = std::min(box.lo[a], lo);
            box.hi[a] = std::max(box.hi[a], lo + static_cast<float>(kBrick));
          }
        }
        if (!(p.brickFlags[b] & kBrickEmpty) && (p.brickFlags[b] & kBrickFocus)) {
          p.macroFocus[m] = 1;
        }
      }
    }
  }
}

void cellGrid(const Scene& scene, PreparedScene& p) {
  const Size3 n = scene.geometry().size();
  const std::size_t nObj = scene.objects.size();
  // Fine cell blocks: block B holds the trilinear cells i in [4B, 4B + 3], whose voxels (and
  // nearest voxels) are 4B .. 4B + 4; transparent blocks inside visible bricks are not sampled.
  // A block's voxels lie inside the bordered range its brick (B / 2) was classified over, so a
  // block in an empty brick is empty without a look at its voxels.
  p.cx = (n.x + kCell - 1) / kCell;
  p.cy = (n.y + kCell - 1) / kCell;
  p.cz = (n.z + kCell - 1) / kCell;
  p.cellEmpty.assign(static_cast<std::size_t>(p.cx * p.cy * p.cz), 0);
  const std::optional<BlockStats> stats =
      statsIfRecordable(p, nObj, {kCell, 0, kCell + 1, p.cx, p.cy, p.cz});
  parallelFor(std::int64_t{0}, p.cz, [&](std::int64_t kc) {
    std::vector<float> lo(p.views.size());
    std::vector<float> hi(p.views.size());
    std::vector<std::uint8_t> present(nObj);
    for (std::int64_t jc = 0; jc < p.cy; ++jc) {
      for (std::int64_t ic = 0; ic < p.cx; ++ic) {
        static_assert(kBrick == 2 * kCell, "a cell block is half a brick");
        const auto brick = static_cast<std::size_t>(ic / 2 + p.bx * (jc / 2 + p.by * (kc / 2)));
        const bool empty = (p.brickFlags[brick] & kBrickEmpty) != 0 ||
                           (stats ? classifyStats(scene, p, *stats, stats->index(ic, jc, kc))
                                  : classifyBlock(scene, p, ic * kCell, ic * kCell + kCell,
                                                  jc * kCell, jc * kCell + kCell, kc * kCell,
                                                  kc * kCell + kCell, lo, hi, present))
                               .empty;
        p.cellEmpty[static_cast<std::size_t>(ic + p.cx * (jc + p.cy * kc))] = empty ? 1 : 0;
      }
    }
  });
}

/// Per volume the central differences cached brick by brick, when the plan shades with them
/// (those of `reuse` where they hold the same volume's voxels); and the index-to-LPS gradient
/// map.
void gradientCaches(const Scene& scene, const RenderPlan& plan,
                    const std::vector<VolumeGradients>& reuse, PreparedScene& p) {
  const Geometry& g = scene.geometry();
  p.gradients.resize(p.views.size());
  if (plan.gradients && !scene.effects.fast_gradients) {
    for (std::size_t v = 0; v < p.views.size(); ++v) {
      const VolumeView& view = p.views[v];
      std::shared_ptr<const void> owner = std::visit(
          [](const auto& vol) { return std::shared_ptr<const void>(vol); }, scene.volumes[v]);
      const auto same = std::find_if(reuse.begin(), reuse.end(), [&](const VolumeGradients& r) {
        return r.owner == owner && (r.i16 ? r.i16->holds(view, p.bx, p.by, p.bz)
                                          : r.f32 && r.f32->holds(view, p.bx, p.by, p.bz));
      });
      if (same != reuse.end()) {
        p.gradients[v] = *same;
        continue;
      }
      if (view.i16 != nullptr) {
        p.gradients[v].i16 =
            std::make_shared<detail::GradientBricks<std::int16_t>>(view, p.bx, p.by, p.bz);
      } else {
        p.gradients[v].f32 =
            std::make_shared<detail::GradientBricks<float>>(view, p.bx, p.by, p.bz);
      }
      p.gradients[v].owner = std::move(owner);
    }
  }
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c) {
      p.gradientToLps[3 * r + c] = g.direction()[3 * r + c] / g.spacing()[c];
    }
  }
}

void thinningRanks(const Scene& scene, PreparedScene& p) {
  const Geometry& g = scene.geometry();
  const Size3 n = g.size();
  const std::size_t nObj = scene.objects.size();
  // Volume thinning (Sec. 4.3): rank each voxel of a thinning object by gradient magnitude,
  // ties broken by curvature (|Laplacian|); a level S keeps the top fraction S.
  p.thinningRank.resize(nObj);
  for (std::size_t o = 0; o < nObj; ++o) {
    if (scene.objects[o].sparseness != Sparseness::Thinning) {
      continue;
    }
    const VolumeView& v = p.views[static_cast<std::size_t>(scene.objects[o].volume)];
    Volume<float> key(g, -1.0f);
    std::vector<float> keys;
    for (std::int64_t k = 0; k < n.z; ++k) {
      for (std::int64_t j = 0; j < n.y; ++j) {
        for (std::int64_t i = 0; i < n.x; ++i) {
          if (static_cast<std::size_t>(p.objects.at(i, j, k)) != o + 1) {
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
    p.thinningRank[o] = std::move(rank);
  }
}

}  // namespace

std::unique_ptr<PreparedScene> prepareScene(const Scene& scene, const RenderPlan& plan,
                                            const std::vector<VolumeGradients>& reuse) {
  auto prepared = std::make_unique<PreparedScene>();
  PreparedScene& p = *prepared;
  const Geometry& g = scene.geometry();
  p.step = static_cast<float>(scene.sample_distance_mm);
  for (const VolumeRef& ref : scene.volumes) {
    p.views.push_back(valueView(ref, g.size()));
  }
  objectTables(scene, p);
  objectMap(scene, p);
  brickGrid(scene, p);
  macroGrid(p);
  cellGrid(scene, p);
  gradientCaches(scene, plan, reuse, p);
  thinningRanks(scene, p);
  float range = 1.0f;
  for (const auto& v : p.views) {
    range = std::max(range, v.hi - v.lo);
  }
  const double minSpacing = std::min({g.spacing()[0], g.spacing()[1], g.spacing()[2]});
  p.gradientScale = static_cast<float>(minSpacing / (0.25 * static_cast<double>(range)));
  return prepared;
}

}  // namespace idv::importance::detail
