#include "idv/detection/CandidateFeatures.h"

#include <algorithm>
#include <cmath>

#include "idv/detection/BlobMeasure.h"
#include "idv/detection/DistanceMap.h"

namespace idv::detection {
namespace {

double median(std::vector<double>& v, double fallback) {
  if (v.empty()) {
    return fallback;
  }
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double hu(const CtVolume& ct, std::size_t offset) {
  return std::clamp(static_cast<double>(ct.data()[offset]), -1024.0, 3071.0);
}

/// The largest distance (mm) from a region voxel to the region's border. `inRegion(i, j, k)`
/// tells a voxel of the region's bounding box [lo, hi] (CT indices) apart; the box is grown by
/// one background voxel on every side.
template <typename InRegion>
double inscribedRadiusMm(const Vec3& spacing, const Index3& lo, const Index3& hi,
                         const InRegion& inRegion) {
  Volume<std::uint8_t> m(
      Geometry({hi.i - lo.i + 3, hi.j - lo.j + 3, hi.k - lo.k + 3}, spacing, {0, 0, 0}), 0);
  for (std::int64_t k = lo.k; k <= hi.k; ++k) {
    for (std::int64_t j = lo.j; j <= hi.j; ++j) {
      for (std::int64_t i = lo.i; i <= hi.i; ++i) {
        m.at(i - lo.i + 1, j - lo.j + 1, k - lo.k + 1) = inRegion(i, j, k) ? 1 : 0;
      }
    }
  }
  const FloatVolume d = signedDistanceMm(m);
  float deepest = 0.0F;
  for (std::size_t v = 0; v < d.voxelCount(); ++v) {
    deepest = std::min(deepest, d.data()[v]);
  }
  return -static_cast<double>(deepest);
}

}  // namespace

FindingType classifyNodule(double solid_fraction) {
  if (solid_fraction >= 0.5) {
    return FindingType::Solid;
  }
  return solid_fraction >= 0.03 ? FindingType::PartSolid : FindingType::GroundGlass;
}

CandidateFeatures measureCandidate(const CtVolume& ct, const LabelVolume& lungs,
                                   const BlobCandidate& blob, std::optional<double> threshold_hu) {
  const Geometry& g = ct.geometry();
  const auto& mask = lungs.voxels();
  CandidateFeatures f;
  f.blob = blob;
  f.center_lps = blob.center_lps;
  f.centroid_lps = blob.center_lps;
  const double r = std::sqrt(3.0) * blob.sigma_mm;
  f.scale_diameter_mm = 2.0 * r;
  {
    const double d = dotMeasure(blob.eigen);
    const double l = lineMeasure(blob.eigen);
    f.vesselness = d + l > 0.0 ? l / (d + l) : 0.0;
  }

  const double cap = 1.5 * r + std::max({g.spacing()[0], g.spacing()[1], g.spacing()[2]});
  const double shell_hi = std::max(2.5 * r, cap + 2.0);
  const double shell_lo = 1.5 * r;
  const Vec3 c = g.lpsToIndex(blob.center_lps);
  Index3 ci{std::lround(c[0]), std::lround(c[1]), std::lround(c[2])};
  ci = {std::clamp<std::int64_t>(ci.i, 0, g.size().x - 1),
        std::clamp<std::int64_t>(ci.j, 0, g.size().y - 1),
        std::clamp<std::int64_t>(ci.k, 0, g.size().z - 1)};
  const Index3 ext{static_cast<std::int64_t>(std::ceil(shell_hi / g.spacing()[0])),
                   static_cast<std::int64_t>(std::ceil(shell_hi / g.spacing()[1])),
                   static_cast<std::int64_t>(std::ceil(shell_hi / g.spacing()[2]))};
  const Index3 lo{std::max<std::int64_t>(0, ci.i - ext.i), std::max<std::int64_t>(0, ci.j - ext.j),
                  std::max<std::int64_t>(0, ci.k - ext.k)};
  const Index3 hi{std::min(g.size().x, ci.i + ext.i + 1), std::min(g.size().y, ci.j + ext.j + 1),
                  std::min(g.size().z, ci.k + ext.k + 1)};
  const Vec3 centre = g.indexToLps(ci);
  const auto distance = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return norm(g.indexToLps(Index3{i, j, k}) - centre);
  };

  std::vector<double> core;
  std::vector<double> shell;
  // The shell is subsampled for large candidates: a few thousand voxels give the median.
  const std::int64_t stride = std::max<std::int64_t>(1, ext.i / 12);
  for (std::int64_t k = lo.k; k < hi.k; ++k) {
    for (std::int64_t j = lo.j; j < hi.j; ++j) {
      for (std::int64_t i = lo.i; i < hi.i; ++i) {
        const double d = distance(i, j, k);
        const std::size_t o = ct.offset(i, j, k);
        if (d <= 0.6 * r) {
          core.push_back(hu(ct, o));
        } else if (d >= shell_lo && d <= shell_hi && mask.data()[o] != 0 && (i % stride) == 0 &&
                   (j % stride) == 0) {
          shell.push_back(hu(ct, o));
        }
      }
    }
  }
  f.background_hu = median(shell, -850.0);
  f.core_hu = median(core, hu(ct, ct.offset(ci.i, ci.j, ci.k)));
  f.threshold_hu = threshold_hu.value_or(f.background_hu + 0.5 * (f.core_hu - f.background_hu));

  // Region growing (6-connected) inside the cap and the lung mask.
  const Size3 box{hi.i - lo.i, hi.j - lo.j, hi.k - lo.k};
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(box.count()), 0);
  const auto local = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::size_t>((i - lo.i) + box.x * ((j - lo.j) + box.y * (k - lo.k)));
  };
  const auto accept = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::size_t o = ct.offset(i, j, k);
    return mask.data()[o] != 0 && hu(ct, o) > f.threshold_hu && distance(i, j, k) <= cap;
  };
  Index3 seed = ci;
  if (!accept(seed.i, seed.j, seed.k)) {
    // The brightest voxel within half the radius starts the region instead.
    double best = -1e300;
    bool found = false;
    for (std::int64_t k = lo.k; k < hi.k; ++k) {
      for (std::int64_t j = lo.j; j < hi.j; ++j) {
        for (std::int64_t i = lo.i; i < hi.i; ++i) {
          if (distance(i, j, k) <= std::max(0.5 * r, g.spacing()[0]) && accept(i, j, k) &&
              hu(ct, ct.offset(i, j, k)) > best) {
            best = hu(ct, ct.offset(i, j, k));
            seed = {i, j, k};
            found = true;
          }
        }
      }
    }
    if (!found) {
      f.side = lungs.voxels().at(ci) == 1   ? BodySide::Right
               : lungs.voxels().at(ci) == 2 ? BodySide::Left
                                            : sideOf(blob.center_lps);
      f.type = FindingType::Unknown;
      return f;
    }
  }
  std::vector<Index3> stack{seed};
  seen[local(seed.i, seed.j, seed.k)] = 1;
  Vec3 sum{0.0, 0.0, 0.0};
  double sum_hu = 0.0;
  std::int64_t solid = 0;
  std::int64_t at_cap = 0;
  std::vector<Vec3> points;
  std::vector<Index3> capVoxels;
  Index3 regionLo = seed;  // the region's bounding box (inclusive)
  Index3 regionHi = seed;
  while (!stack.empty()) {
    const Index3 v = stack.back();
    stack.pop_back();
    regionLo = {std::min(regionLo.i, v.i), std::min(regionLo.j, v.j), std::min(regionLo.k, v.k)};
    regionHi = {std::max(regionHi.i, v.i), std::max(regionHi.j, v.j), std::max(regionHi.k, v.k)};
    const std::size_t o = ct.offset(v.i, v.j, v.k);
    f.voxels.push_back(static_cast<std::int64_t>(o));
    const Vec3 p = g.indexToLps(v);
    points.push_back(p);
    sum = sum + p;
    const double value = hu(ct, o);
    sum_hu += value;
    solid += value > -300.0 ? 1 : 0;
    if (distance(v.i, v.j, v.k) > cap - 1.5 * g.spacing()[0]) {
      ++at_cap;
      capVoxels.push_back(v);
    }
    const Index3 nb[6] = {{v.i - 1, v.j, v.k}, {v.i + 1, v.j, v.k}, {v.i, v.j - 1, v.k},
                          {v.i, v.j + 1, v.k}, {v.i, v.j, v.k - 1}, {v.i, v.j, v.k + 1}};
    for (const Index3& n : nb) {
      if (n.i < lo.i || n.j < lo.j || n.k < lo.k || n.i >= hi.i || n.j >= hi.j || n.k >= hi.k) {
        continue;
      }
      std::uint8_t& s = seen[local(n.i, n.j, n.k)];
      if (s == 0 && accept(n.i, n.j, n.k)) {
        s = 1;
        stack.push_back(n);
      }
    }
  }
  const auto count = static_cast<double>(f.voxels.size());
  f.volume_mm3 = count * g.voxelVolumeMm3();
  f.diameter_mm = std::cbrt(6.0 * f.volume_mm3 / 3.14159265358979323846);
  f.centroid_lps = (1.0 / count) * sum;
  f.center_lps = f.centroid_lps;
  f.mean_hu = sum_hu / count;
  f.solid_fraction = static_cast<double>(solid) / count;
  f.leak_fraction = static_cast<double>(at_cap) / count;
  // A region that runs into a vessel or the wall drags its centroid along: the blob's own
  // centre is the better position then.
  if (f.leak_fraction > kSegmentationLeak) {
    f.center_lps = blob.center_lps;
  }
  // Exits: 26-connected groups of the region's voxels at the cap, one per vessel end or
  // other structure the region runs into (a hilar vessel junction has several).
  {
    std::vector<std::uint8_t> capMark(seen.size(), 0);
    for (const Index3& v : capVoxels) {
      capMark[local(v.i, v.j, v.k)] = 1;
    }
    std::vector<Index3> todo;
    for (const Index3& start : capVoxels) {
      if (capMark[local(start.i, start.j, start.k)] != 1) {
        continue;
      }
      ++f.exits;
      todo.assign(1, start);
      capMark[local(start.i, start.j, start.k)] = 2;
      while (!todo.empty()) {
        const Index3 v = todo.back();
        todo.pop_back();
        for (std::int64_t dk = -1; dk <= 1; ++dk) {
          for (std::int64_t dj = -1; dj <= 1; ++dj) {
            for (std::int64_t di = -1; di <= 1; ++di) {
              const Index3 n{v.i + di, v.j + dj, v.k + dk};
              if (n.i < lo.i || n.j < lo.j || n.k < lo.k || n.i >= hi.i || n.j >= hi.j ||
                  n.k >= hi.k) {
                continue;
              }
              std::uint8_t& m = capMark[local(n.i, n.j, n.k)];
              if (m == 1) {
                m = 2;
                todo.push_back(n);
              }
            }
          }
        }
      }
    }
  }
  // `seen` holds exactly the region (a voxel is marked when it is accepted).
  f.inscribed_radius_mm = inscribedRadiusMm(
      g.spacing(), regionLo, regionHi,
      [&](std::int64_t i, std::int64_t j, std::int64_t k) { return seen[local(i, j, k)] != 0; });
  // Central second moments of the region (mm^2) -> sphericity: about its centroid whichever
  // position is reported (about the blob's centre, a leaking region's offset would count as
  // elongation, and a leak fraction crossing 0.05 would change the shape it reads).
  SymMat3 m;
  for (const Vec3& p : points) {
    const Vec3 d = p - f.centroid_lps;
    m.xx += d[0] * d[0];
    m.xy += d[0] * d[1];
    m.xz += d[0] * d[2];
    m.yy += d[1] * d[1];
    m.yz += d[1] * d[2];
    m.zz += d[2] * d[2];
  }
  // A voxel's own extent keeps single voxels and thin regions finite.
  const Vec3& s = g.spacing();
  m.xx = m.xx / count + s[0] * s[0] / 12.0;
  m.yy = m.yy / count + s[1] * s[1] / 12.0;
  m.zz = m.zz / count + s[2] * s[2] / 12.0;
  m.xy /= count;
  m.xz /= count;
  m.yz /= count;
  const std::array<double, 3> e = eigenvaluesAscending(m);
  f.sphericity = e[2] > 0.0 ? std::sqrt(std::max(0.0, e[0]) / e[2]) : 0.0;

  Index3 cv;
  const std::uint16_t side = g.nearestVoxel(g.lpsToIndex(f.center_lps), cv) ? mask.at(cv) : 0;
  f.side = side == 1 ? BodySide::Right : side == 2 ? BodySide::Left : sideOf(f.center_lps);
  f.type = classifyNodule(f.solid_fraction);
  return f;
}

}  // namespace idv::detection
