#include "idv/detection/LungMask.h"

#include <itkConnectedComponentImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "idv/core/ItkView.h"
#include "idv/core/Parallel.h"
#include "idv/detection/BallMorphology.h"
#include "idv/detection/DistanceMap.h"

namespace idv::detection {
namespace {

using Mask = Volume<std::uint8_t>;
using Labels = Volume<std::uint32_t>;
using MaskImage = itk::Image<std::uint8_t, 3>;
using LabelImage = itk::Image<std::uint32_t, 3>;

/// Mean HU over f x f x fz blocks: the working grid (noise falls by sqrt(f f fz)).
FloatVolume blockMean(const CtVolume& ct, std::int64_t f, std::int64_t fz, Geometry& coarse) {
  const Geometry& g = ct.geometry();
  const Size3 n{(g.size().x + f - 1) / f, (g.size().y + f - 1) / f, (g.size().z + fz - 1) / fz};
  const double c = 0.5 * static_cast<double>(f - 1);
  const double cz = 0.5 * static_cast<double>(fz - 1);
  coarse =
      Geometry(n,
               {g.spacing()[0] * static_cast<double>(f), g.spacing()[1] * static_cast<double>(f),
                g.spacing()[2] * static_cast<double>(fz)},
               g.indexToLps(Vec3{c, c, cz}), g.direction());
  FloatVolume out(coarse);
  parallelFor(std::int64_t{0}, n.z, [&](std::int64_t kk) {
    for (std::int64_t jj = 0; jj < n.y; ++jj) {
      for (std::int64_t ii = 0; ii < n.x; ++ii) {
        double sum = 0.0;
        int count = 0;
        for (std::int64_t k = kk * fz; k < std::min(g.size().z, (kk + 1) * fz); ++k) {
          for (std::int64_t j = jj * f; j < std::min(g.size().y, (jj + 1) * f); ++j) {
            for (std::int64_t i = ii * f; i < std::min(g.size().x, (ii + 1) * f); ++i) {
              sum += std::clamp(static_cast<double>(ct.at(i, j, k)), -1024.0, 3071.0);
              ++count;
            }
          }
        }
        out.at(ii, jj, kk) = static_cast<float>(sum / count);
      }
    }
  });
  return out;
}

/// Face-connected components of a binary mask (ITK); labels 1..count.
Labels components(Mask& mask, std::uint32_t& count) {
  auto filter = itk::ConnectedComponentImageFilter<MaskImage, LabelImage>::New();
  filter->SetInput(asItkImage(mask));
  filter->SetFullyConnected(false);
  filter->Update();
  count = static_cast<std::uint32_t>(filter->GetObjectCount());
  Labels out(mask.geometry());
  std::copy_n(filter->GetOutput()->GetBufferPointer(), out.voxelCount(), out.data());
  return out;
}

struct ComponentStats {
  std::int64_t voxels = 0;
  bool touches_border = false;
  double sum_x = 0.0;      ///< LPS x, for the centroid
  double top_z = -1e300;   ///< most superior LPS z reached
  double top_sum_x = 0.0;  ///< x centroid on that slice
  std::int64_t top_count = 0;
};

std::vector<ComponentStats> statistics(const Labels& labels, std::uint32_t count) {
  std::vector<ComponentStats> s(count + 1);
  const Geometry& g = labels.geometry();
  for (std::int64_t k = 0; k < g.size().z; ++k) {
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        const std::uint32_t l = labels.at(i, j, k);
        if (l == 0) {
          continue;
        }
        ComponentStats& c = s[l];
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        ++c.voxels;
        c.sum_x += p[0];
        if (i == 0 || j == 0 || i == g.size().x - 1 || j == g.size().y - 1) {
          c.touches_border = true;
        }
        if (p[2] > c.top_z + 1e-6) {
          c.top_z = p[2];
          c.top_sum_x = 0.0;
          c.top_count = 0;
        }
        if (std::abs(p[2] - c.top_z) <= 1e-6) {
          c.top_sum_x += p[0];
          ++c.top_count;
        }
      }
    }
  }
  return s;
}

/// Removes the trachea and main bronchi: the eroded lumen (< airway threshold) component that
/// reaches furthest superior near the midline, dilated back. Returns false when none is found.
bool removeTrachea(Mask& air, const FloatVolume& hu, const LungMaskOptions& o, double midline_x) {
  const Geometry& g = air.geometry();
  Mask dark(g);
  parallelFor(std::size_t{0}, dark.voxelCount(), [&](std::size_t v) {
    dark.data()[v] =
        air.data()[v] != 0 && static_cast<double>(hu.data()[v]) < o.airway_threshold_hu ? 1 : 0;
  });
  const Index3 r{std::max<std::int64_t>(1, std::lround(o.airway_core_mm / g.spacing()[0])),
                 std::max<std::int64_t>(1, std::lround(o.airway_core_mm / g.spacing()[1])), 0};
  Mask core = erodeBall(dark, r);
  std::uint32_t count = 0;
  Labels cc = components(core, count);
  const std::vector<ComponentStats> stats = statistics(cc, count);
  const double voxel_ml = g.voxelVolumeMm3() / 1000.0;
  std::uint32_t best = 0;
  for (std::uint32_t l = 1; l <= count; ++l) {
    const ComponentStats& s = stats[l];
    if (s.touches_border || static_cast<double>(s.voxels) * voxel_ml < 1.0 || s.top_count == 0) {
      continue;
    }
    const double top_x = s.top_sum_x / static_cast<double>(s.top_count);
    if (std::abs(top_x - midline_x) > 30.0) {
      continue;
    }
    if (best == 0 || s.top_z > stats[best].top_z) {
      best = l;
    }
  }
  if (best == 0) {
    return false;
  }
  Mask trachea(g);
  parallelFor(std::size_t{0}, trachea.voxelCount(),
              [&](std::size_t v) { trachea.data()[v] = cc.data()[v] == best ? 1 : 0; });
  const Index3 grow{r.i + 1, r.j + 1, 1};
  Mask wide = dilateBall(trachea, grow);
  parallelFor(std::size_t{0}, air.voxelCount(), [&](std::size_t v) {
    if (wide.data()[v] != 0) {
      air.data()[v] = 0;
    }
  });
  return true;
}

/// Per slice, fills 4-connected holes of label `l` up to `max_pixels` pixels.
void fillHoles(Mask& lung, std::uint8_t l, std::int64_t max_pixels) {
  const Size3 n = lung.size();
  parallelFor(std::int64_t{0}, n.z, [&](std::int64_t k) {
    std::vector<std::int32_t> seen(static_cast<std::size_t>(n.x * n.y), 0);
    std::vector<std::int64_t> stack;
    std::vector<std::int64_t> region;
    std::uint8_t* s = lung.data() + static_cast<std::size_t>(k * n.x * n.y);
    std::int32_t mark = 0;
    for (std::int64_t start = 0; start < n.x * n.y; ++start) {
      if (s[start] == l || seen[static_cast<std::size_t>(start)] != 0) {
        continue;
      }
      ++mark;
      bool border = false;
      region.clear();
      stack.assign(1, start);
      seen[static_cast<std::size_t>(start)] = mark;
      while (!stack.empty()) {
        const std::int64_t p = stack.back();
        stack.pop_back();
        region.push_back(p);
        const std::int64_t i = p % n.x;
        const std::int64_t j = p / n.x;
        if (i == 0 || j == 0 || i == n.x - 1 || j == n.y - 1) {
          border = true;
        }
        const std::int64_t nb[4] = {i > 0 ? p - 1 : -1, i < n.x - 1 ? p + 1 : -1,
                                    j > 0 ? p - n.x : -1, j < n.y - 1 ? p + n.x : -1};
        for (const std::int64_t q : nb) {
          if (q >= 0 && s[q] != l && seen[static_cast<std::size_t>(q)] == 0) {
            seen[static_cast<std::size_t>(q)] = mark;
            stack.push_back(q);
          }
        }
      }
      if (!border && static_cast<std::int64_t>(region.size()) <= max_pixels) {
        for (const std::int64_t p : region) {
          if (s[p] == 0) {
            s[p] = l;
          }
        }
      }
    }
  });
}

/// Closing of label `l` with a ball of radius r mm: two signed distance maps (ITK, Maurer) on
/// the label's bounding box. Only background voxels are added.
void closeLabel(Mask& lung, std::uint8_t l, double radius_mm) {
  const Geometry& g = lung.geometry();
  IndexBox box{{g.size().x, g.size().y, g.size().z}, {0, 0, 0}};
  for (std::int64_t k = 0; k < g.size().z; ++k) {
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        if (lung.at(i, j, k) == l) {
          box.lo = {std::min(box.lo.i, i), std::min(box.lo.j, j), std::min(box.lo.k, k)};
          box.hi = {std::max(box.hi.i, i + 1), std::max(box.hi.j, j + 1),
                    std::max(box.hi.k, k + 1)};
        }
      }
    }
  }
  if (box.empty()) {
    return;
  }
  const Index3 margin{static_cast<std::int64_t>(std::ceil(radius_mm / g.spacing()[0])) + 2,
                      static_cast<std::int64_t>(std::ceil(radius_mm / g.spacing()[1])) + 2,
                      static_cast<std::int64_t>(std::ceil(radius_mm / g.spacing()[2])) + 2};
  // The margin may leave the grid: the box is padded with background beyond it.
  const IndexBox padded{{box.lo.i - margin.i, box.lo.j - margin.j, box.lo.k - margin.k},
                        {box.hi.i + margin.i, box.hi.j + margin.j, box.hi.k + margin.k}};
  const Geometry pg(
      padded.size(), g.spacing(),
      g.indexToLps(Vec3{static_cast<double>(padded.lo.i), static_cast<double>(padded.lo.j),
                        static_cast<double>(padded.lo.k)}),
      g.direction());
  Mask crop(pg, 0);
  for (std::int64_t k = box.lo.k; k < box.hi.k; ++k) {
    for (std::int64_t j = box.lo.j; j < box.hi.j; ++j) {
      for (std::int64_t i = box.lo.i; i < box.hi.i; ++i) {
        crop.at(i - padded.lo.i, j - padded.lo.j, k - padded.lo.k) = lung.at(i, j, k) == l ? 1 : 0;
      }
    }
  }
  const auto r = static_cast<float>(radius_mm);
  {
    const FloatVolume d = signedDistanceMm(crop);
    for (std::size_t v = 0; v < crop.voxelCount(); ++v) {
      crop.data()[v] = d.data()[v] <= r ? 1 : 0;
    }
  }
  const FloatVolume d = signedDistanceMm(crop);
  for (std::int64_t k = std::max<std::int64_t>(0, padded.lo.k);
       k < std::min(g.size().z, padded.hi.k); ++k) {
    for (std::int64_t j = std::max<std::int64_t>(0, padded.lo.j);
         j < std::min(g.size().y, padded.hi.j); ++j) {
      for (std::int64_t i = std::max<std::int64_t>(0, padded.lo.i);
           i < std::min(g.size().x, padded.hi.i); ++i) {
        // Inside the dilation with the ball's radius to its outside: inside the closing.
        const float inner = -d.at(i - padded.lo.i, j - padded.lo.j, k - padded.lo.k);
        if (inner >= r - 1e-3F && lung.at(i, j, k) == 0) {
          lung.at(i, j, k) = l;
        }
      }
    }
  }
}

}  // namespace

LungMask segmentLungs(const CtVolume& ct, const LungMaskOptions& o, ProgressDelegate* progress) {
  ProgressScope scope(progress, "Segmenting the lungs");
  const Geometry& g = ct.geometry();
  LungMask out;
  out.labels = LabelVolume(g);
  out.labels.setLabel({1, "right lung", {80, 160, 255}});
  out.labels.setLabel({2, "left lung", {255, 200, 80}});

  const std::int64_t f = std::max<std::int64_t>(
      1, std::lround(o.working_spacing_mm / std::min(g.spacing()[0], g.spacing()[1])));
  // Thin slices are averaged in blocks to about the working slice thickness: the mask's cost
  // follows the chest's length in mm, not its slice count.
  const std::int64_t fz =
      std::max<std::int64_t>(1, std::lround(o.working_slice_mm / g.spacing()[2]));
  Geometry cg;
  const FloatVolume hu = blockMean(ct, f, fz, cg);
  scope.update(0.1);

  Mask air(cg);
  parallelFor(std::size_t{0}, air.voxelCount(), [&](std::size_t v) {
    air.data()[v] = static_cast<double>(hu.data()[v]) < o.air_threshold_hu ? 1 : 0;
  });

  // The body's midline: centre of the voxels that are not outside air.
  std::uint32_t count = 0;
  Labels cc = components(air, count);
  std::vector<ComponentStats> stats = statistics(cc, count);
  double body_x = 0.0;
  {
    double sum = 0.0;
    std::int64_t n = 0;
    for (std::int64_t k = 0; k < cg.size().z; ++k) {
      for (std::int64_t j = 0; j < cg.size().y; ++j) {
        for (std::int64_t i = 0; i < cg.size().x; ++i) {
          const std::uint32_t l = cc.at(i, j, k);
          if (l == 0 || !stats[l].touches_border) {
            sum += cg.indexToLps(Index3{i, j, k})[0];
            ++n;
          }
        }
      }
    }
    body_x = n > 0 ? sum / static_cast<double>(n) : 0.0;
  }
  // Outside air leaves the mask.
  parallelFor(std::size_t{0}, air.voxelCount(), [&](std::size_t v) {
    const std::uint32_t l = cc.data()[v];
    air.data()[v] = l != 0 && !stats[l].touches_border ? 1 : 0;
  });
  scope.update(0.3);

  out.trachea_removed = removeTrachea(air, hu, o, body_x);
  if (!out.trachea_removed) {
    out.warnings.push_back(
        "no trachea found at the top of the scan; airways stay in the lung mask");
  }
  scope.update(0.45);

  cc = components(air, count);
  stats = statistics(cc, count);
  const double voxel_ml = cg.voxelVolumeMm3() / 1000.0;
  std::vector<std::uint32_t> order;
  for (std::uint32_t l = 1; l <= count; ++l) {
    if (!stats[l].touches_border &&
        static_cast<double>(stats[l].voxels) * voxel_ml >= o.min_lung_ml) {
      order.push_back(l);
    }
  }
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return stats[a].voxels > stats[b].voxels; });
  Mask lung(cg, 0);
  if (order.empty()) {
    out.warnings.push_back("no lungs found (no air component inside the body of at least " +
                           std::to_string(std::lround(o.min_lung_ml)) +
                           " mL): is this a chest CT?");
    return out;
  }
  // Two lungs when the second component is at least a fifth of the first; else one component
  // holds both (split at the midline) or only one lung is in the scan.
  const bool two = order.size() > 1 && stats[order[1]].voxels * 5 >= stats[order[0]].voxels;
  const auto sideLabel = [](double x) -> std::uint8_t { return x >= 0.0 ? 2 : 1; };
  const std::uint32_t first = order[0];
  const std::uint32_t second = two ? order[1] : 0;
  std::array<std::uint8_t, 2> labelOf{};
  labelOf[0] = sideLabel(stats[first].sum_x / static_cast<double>(stats[first].voxels) - body_x);
  if (two) {
    const double x0 = stats[first].sum_x / static_cast<double>(stats[first].voxels);
    const double x1 = stats[second].sum_x / static_cast<double>(stats[second].voxels);
    labelOf[0] = x0 >= x1 ? 2 : 1;
    labelOf[1] = x0 >= x1 ? 1 : 2;
  }
  for (std::int64_t k = 0; k < cg.size().z; ++k) {
    for (std::int64_t j = 0; j < cg.size().y; ++j) {
      for (std::int64_t i = 0; i < cg.size().x; ++i) {
        const std::uint32_t l = cc.at(i, j, k);
        if (l == first) {
          lung.at(i, j, k) =
              two ? labelOf[0] : sideLabel(cg.indexToLps(Index3{i, j, k})[0] - body_x);
        } else if (two && l == second) {
          lung.at(i, j, k) = labelOf[1];
        }
      }
    }
  }
  scope.update(0.55);

  const auto max_pixels =
      static_cast<std::int64_t>(o.max_hole_mm2 / (cg.spacing()[0] * cg.spacing()[1]));
  for (std::uint8_t l = 1; l <= 2; ++l) {
    fillHoles(lung, l, max_pixels);
  }
  scope.update(0.65);
  for (std::uint8_t l = 1; l <= 2; ++l) {
    closeLabel(lung, l, o.closing_radius_mm);
    scope.update(l == 1 ? 0.8 : 0.9);
  }

  // Back to the CT's grid: coarse voxel (ii, jj, kk) stands for the native block
  // [ii f, (ii + 1) f) x [jj f, (jj + 1) f) x [kk fz, (kk + 1) fz), clipped to the grid.
  auto& dst = out.labels.voxels();
  parallelFor(std::int64_t{0}, g.size().z, [&](std::int64_t k) {
    const std::int64_t kk = k / fz;
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      const std::uint8_t* src = &lung.at(0, j / f, kk);
      std::uint16_t* row = &dst.at(0, j, k);
      for (std::int64_t ii = 0; ii < cg.size().x; ++ii) {
        const std::int64_t i0 = ii * f;
        std::fill_n(row + i0, std::min(f, g.size().x - i0), static_cast<std::uint16_t>(src[ii]));
      }
    }
  });
  // Volumes and the bounding box from the coarse voxels' blocks (the same integers as a scan of
  // the CT's grid), per coarse slice in parallel, then merged.
  struct SliceExtent {
    IndexBox box;
    std::int64_t right = 0;
    std::int64_t left = 0;
  };
  const auto blockEnd = [](std::int64_t b, std::int64_t size, std::int64_t n) {
    return std::min((b + 1) * size, n);
  };
  std::vector<SliceExtent> extents(static_cast<std::size_t>(cg.size().z));
  parallelFor(std::int64_t{0}, cg.size().z, [&](std::int64_t kk) {
    SliceExtent& e = extents[static_cast<std::size_t>(kk)];
    const std::int64_t k0 = kk * fz;
    const std::int64_t k1 = blockEnd(kk, fz, g.size().z);
    e.box = IndexBox{{g.size().x, g.size().y, k0}, {0, 0, k1}};  // empty until a voxel
    for (std::int64_t jj = 0; jj < cg.size().y; ++jj) {
      const std::int64_t j0 = jj * f;
      const std::int64_t j1 = blockEnd(jj, f, g.size().y);
      for (std::int64_t ii = 0; ii < cg.size().x; ++ii) {
        const std::uint8_t l = lung.at(ii, jj, kk);
        if (l == 0) {
          continue;
        }
        const std::int64_t i0 = ii * f;
        const std::int64_t i1 = blockEnd(ii, f, g.size().x);
        (l == 1 ? e.right : e.left) += (i1 - i0) * (j1 - j0) * (k1 - k0);
        e.box.lo.i = std::min(e.box.lo.i, i0);
        e.box.lo.j = std::min(e.box.lo.j, j0);
        e.box.hi.i = std::max(e.box.hi.i, i1);
        e.box.hi.j = std::max(e.box.hi.j, j1);
      }
    }
  });
  IndexBox box{{g.size().x, g.size().y, g.size().z}, {0, 0, 0}};
  std::int64_t nr = 0;
  std::int64_t nl = 0;
  for (const SliceExtent& e : extents) {
    nr += e.right;
    nl += e.left;
    if (e.box.empty()) {
      continue;
    }
    box.lo = {std::min(box.lo.i, e.box.lo.i), std::min(box.lo.j, e.box.lo.j),
              std::min(box.lo.k, e.box.lo.k)};
    box.hi = {std::max(box.hi.i, e.box.hi.i), std::max(box.hi.j, e.box.hi.j),
              std::max(box.hi.k, e.box.hi.k)};
  }
  out.bbox = box.empty() ? IndexBox{} : box;
  out.right_ml = static_cast<double>(nr) * g.voxelVolumeMm3() / 1000.0;
  out.left_ml = static_cast<double>(nl) * g.voxelVolumeMm3() / 1000.0;
  return out;
}

}  // namespace idv::detection
