#include "idv/plugin/TumourAnalysis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "idv/core/Errors.h"
#include "idv/core/RegionAxes.h"
#include "idv/phantoms/Kinetics.h"

namespace idv::plugin {
namespace {

EnhancementCurve finishCurve(const Dataset& dce, std::vector<double> sums, std::size_t n) {
  EnhancementCurve c;
  c.voxels = n;
  c.times_s = dce.phase_times_s;
  c.times_s.resize(dce.phases.size(), 0.0);
  c.signal.resize(sums.size());
  for (std::size_t p = 0; p < sums.size(); ++p) {
    c.signal[p] = n > 0 ? sums[p] / static_cast<double>(n) : 0.0;
  }
  const double s0 = c.signal.empty() ? 0.0 : c.signal.front();
  c.relative.assign(c.signal.size(), 0.0);
  if (s0 > 0.0) {
    for (std::size_t p = 0; p < c.signal.size(); ++p) {
      c.relative[p] = (c.signal[p] - s0) / s0;
    }
    if (c.signal.size() >= 3) {
      c.type = std::string(phantoms::toString(phantoms::classifyCurve(c.times_s, c.signal)));
    }
  }
  return c;
}

/// Otsu's threshold over a 256-bin histogram of the volume.
double otsu(const CtVolume& v) {
  const auto [mn, mx] = std::minmax_element(v.voxels().begin(), v.voxels().end());
  const double lo = *mn;
  const double hi = *mx;
  if (hi <= lo) {
    return lo;
  }
  std::array<double, 256> hist{};
  for (const std::int16_t x : v.voxels()) {
    hist[static_cast<std::size_t>(std::min(255.0, (x - lo) / (hi - lo) * 255.0))] += 1.0;
  }
  const double total = static_cast<double>(v.voxelCount());
  double sumAll = 0.0;
  for (std::size_t b = 0; b < 256; ++b) {
    sumAll += static_cast<double>(b) * hist[b];
  }
  double wB = 0.0;
  double sumB = 0.0;
  double best = -1.0;
  std::size_t bestBin = 0;
  for (std::size_t b = 0; b < 256; ++b) {
    wB += hist[b];
    if (wB == 0.0 || wB == total) {
      continue;
    }
    sumB += static_cast<double>(b) * hist[b];
    const double mB = sumB / wB;
    const double mF = (sumAll - sumB) / (total - wB);
    const double between = wB * (total - wB) * (mB - mF) * (mB - mF);
    if (between > best) {
      best = between;
      bestBin = b;
    }
  }
  return lo + (static_cast<double>(bestBin) + 1.0) / 255.0 * (hi - lo);
}

/// The body threshold: Otsu's split, lowered to half the median above it when that is lower,
/// so a dark tissue class (fat-suppressed fat) never falls outside the body.
double bodyThreshold(const CtVolume& v) {
  const double t = otsu(v);
  std::vector<std::int16_t> above;
  for (const std::int16_t x : v.voxels()) {
    if (x > t) {
      above.push_back(x);
    }
  }
  if (above.empty()) {
    return t;
  }
  std::nth_element(above.begin(), above.begin() + static_cast<std::ptrdiff_t>(above.size() / 2),
                   above.end());
  return std::min(t, 0.5 * above[above.size() / 2]);
}

/// 1 = body, 0 = air connected to the slice's border (per axial slice, 4-connected), so the
/// lungs and bowel stay inside the body.
Volume<std::uint8_t> bodyMask(const CtVolume& v, double threshold) {
  const Size3 n = v.size();
  Volume<std::uint8_t> body(v.geometry());
  std::fill(body.voxels().begin(), body.voxels().end(), std::uint8_t{1});
  std::vector<std::array<std::int64_t, 2>> stack;
  for (std::int64_t k = 0; k < n.z; ++k) {
    auto seed = [&](std::int64_t i, std::int64_t j) {
      if (i >= 0 && j >= 0 && i < n.x && j < n.y && body.at(i, j, k) == 1 &&
          v.at(i, j, k) < threshold) {
        body.at(i, j, k) = 0;
        stack.push_back({i, j});
      }
    };
    for (std::int64_t i = 0; i < n.x; ++i) {
      seed(i, 0);
      seed(i, n.y - 1);
    }
    for (std::int64_t j = 0; j < n.y; ++j) {
      seed(0, j);
      seed(n.x - 1, j);
    }
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      seed(i - 1, j);
      seed(i + 1, j);
      seed(i, j - 1);
      seed(i, j + 1);
    }
  }
  return body;
}

template <typename Pred>
bool hasNeighbour(const Size3& n, const Index3& p, Pred pred) {
  const std::array<Index3, 6> nb = {Index3{p.i - 1, p.j, p.k}, Index3{p.i + 1, p.j, p.k},
                                    Index3{p.i, p.j - 1, p.k}, Index3{p.i, p.j + 1, p.k},
                                    Index3{p.i, p.j, p.k - 1}, Index3{p.i, p.j, p.k + 1}};
  for (const Index3& q : nb) {
    if (q.i < 0 || q.j < 0 || q.k < 0 || q.i >= n.x || q.j >= n.y || q.k >= n.z) {
      continue;
    }
    if (pred(q)) {
      return true;
    }
  }
  return false;
}

}  // namespace

EnhancementCurve curveAtVoxel(const Dataset& dce, const Index3& voxel, int radius) {
  if (dce.phases.empty()) {
    throw InputError("enhancement curve: no dataset");
  }
  const Size3 n = dce.geometry().size();
  std::vector<double> sums(dce.phases.size(), 0.0);
  std::size_t count = 0;
  for (std::int64_t k = std::max<std::int64_t>(0, voxel.k - radius);
       k <= std::min(n.z - 1, voxel.k + radius); ++k) {
    for (std::int64_t j = std::max<std::int64_t>(0, voxel.j - radius);
         j <= std::min(n.y - 1, voxel.j + radius); ++j) {
      for (std::int64_t i = std::max<std::int64_t>(0, voxel.i - radius);
           i <= std::min(n.x - 1, voxel.i + radius); ++i) {
        for (std::size_t p = 0; p < dce.phases.size(); ++p) {
          sums[p] += dce.phases[p]->at(i, j, k);
        }
        ++count;
      }
    }
  }
  return finishCurve(dce, std::move(sums), count);
}

EnhancementCurve curveOverMask(const Dataset& dce, const LabelVolume& mask, std::uint16_t label) {
  if (dce.phases.empty() || !mask.geometry().sameGrid(dce.geometry())) {
    throw InputError("enhancement curve: the mask is not on the dataset's grid");
  }
  std::vector<double> sums(dce.phases.size(), 0.0);
  std::size_t count = 0;
  const auto labels = mask.voxels().voxels();
  for (std::size_t v = 0; v < labels.size(); ++v) {
    if (labels[v] != 0 && (label == 0 || labels[v] == label)) {
      for (std::size_t p = 0; p < dce.phases.size(); ++p) {
        sums[p] += dce.phases[p]->data()[v];
      }
      ++count;
    }
  }
  return finishCurve(dce, std::move(sums), count);
}

TumourMeasures measureTumour(const CtVolume& anatomy, const LabelVolume& mask,
                             std::uint16_t label) {
  const Geometry& g = anatomy.geometry();
  if (!mask.geometry().sameGrid(g)) {
    throw InputError("tumour measurement: the mask is not on the image's grid");
  }
  const Size3 n = g.size();
  auto inTumour = [&](const Index3& q) {
    const std::uint16_t l = mask.voxels().at(q);
    return l != 0 && (label == 0 || l == label);
  };
  TumourMeasures m;
  std::vector<Vec3> surface;
  Vec3 sum{};
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        const Index3 p{i, j, k};
        if (!inTumour(p)) {
          continue;
        }
        ++m.voxels;
        const Vec3 lps = g.indexToLps(p);
        sum = sum + lps;
        const bool edge = i == 0 || j == 0 || k == 0 || i == n.x - 1 || j == n.y - 1 ||
                          k == n.z - 1 ||
                          hasNeighbour(n, p, [&](const Index3& q) { return !inTumour(q); });
        if (edge) {
          surface.push_back(lps);
        }
      }
    }
  }
  if (m.voxels == 0) {
    throw InputError("tumour measurement: the mask has no voxel with label " +
                     std::to_string(label));
  }
  m.volume_mm3 = static_cast<double>(m.voxels) * g.spacing()[0] * g.spacing()[1] * g.spacing()[2];
  m.centroid_lps = (1.0 / static_cast<double>(m.voxels)) * sum;
  // Largest diameter: the farthest pair of surface voxel centres, plus one voxel's width along
  // that direction (each centre lies half a voxel inside the surface).
  double best = 0.0;
  Vec3 bestDir{1.0, 0.0, 0.0};
  for (std::size_t a = 0; a < surface.size(); ++a) {
    for (std::size_t b = a + 1; b < surface.size(); ++b) {
      const Vec3 d = surface[b] - surface[a];
      const double l2 = dot(d, d);
      if (l2 > best) {
        best = l2;
        bestDir = d;
      }
    }
  }
  best = std::sqrt(best);
  if (best > 0.0) {
    bestDir = (1.0 / best) * bestDir;
  }
  m.largest_diameter_mm = best + voxelWidthAlong(g, bestDir);

  // Skin: the nearest air voxel outside the body.
  const double threshold = bodyThreshold(anatomy);
  const Volume<std::uint8_t> body = bodyMask(anatomy, threshold);
  std::vector<Vec3> air;
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        const Index3 p{i, j, k};
        if (body.at(p) == 0 &&
            hasNeighbour(n, p, [&](const Index3& q) { return q.k == p.k && body.at(q) != 0; })) {
          air.push_back(g.indexToLps(p));
        }
      }
    }
  }
  if (!air.empty()) {
    double d2 = std::numeric_limits<double>::infinity();
    Vec3 dir{1.0, 0.0, 0.0};
    for (const Vec3& s : surface) {
      for (const Vec3& a : air) {
        const Vec3 d = a - s;
        const double l2 = dot(d, d);
        if (l2 < d2) {
          d2 = l2;
          dir = d;
        }
      }
    }
    const double d = std::sqrt(d2);
    // Centre to centre less half a voxel at each end: surface to surface.
    m.skin_distance_mm = std::max(0.0, d - voxelWidthAlong(g, (1.0 / std::max(d, 1e-9)) * dir));
  }

  // Chest wall along the midline of each axial slice.
  const Mat3& D = g.direction();
  const double cos25 = std::cos(25.0 * 3.14159265358979 / 180.0);
  if (std::abs(D[0]) < cos25 || std::abs(D[4]) < cos25) {
    m.chest_wall_note = "not measured: the grid's rows and columns are not along x and y";
    return m;
  }
  const int jStep = D[4] > 0 ? 1 : -1;  // index step towards posterior (+y)
  std::vector<double> breast;
  std::vector<std::int64_t> sternalJ(static_cast<std::size_t>(n.z), -1);
  std::vector<std::int64_t> midI(static_cast<std::size_t>(n.z), -1);
  for (std::int64_t k = 0; k < n.z; ++k) {
    double sx = 0.0;
    std::int64_t cnt = 0;
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        if (body.at(i, j, k) != 0) {
          sx += static_cast<double>(i);
          ++cnt;
        }
      }
    }
    if (cnt == 0) {
      continue;
    }
    const auto im = static_cast<std::int64_t>(std::lround(sx / static_cast<double>(cnt)));
    midI[static_cast<std::size_t>(k)] = im;
    const std::int64_t j0 = jStep > 0 ? 0 : n.y - 1;
    for (std::int64_t j = j0; j >= 0 && j < n.y; j += jStep) {
      if (body.at(im, j, k) != 0) {
        sternalJ[static_cast<std::size_t>(k)] = j;
        break;
      }
    }
    const std::int64_t js = sternalJ[static_cast<std::size_t>(k)];
    if (js < 0) {
      continue;
    }
    // Breast tissue: body voxels anterior to the sternal skin.
    for (std::int64_t j = j0; j != js; j += jStep) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        if (body.at(i, j, k) != 0) {
          breast.push_back(anatomy.at(i, j, k));
        }
      }
    }
  }
  if (breast.size() < 100) {
    m.chest_wall_note = "not measured: no breast tissue anterior to the midline body surface";
    return m;
  }
  std::nth_element(breast.begin(), breast.begin() + static_cast<std::ptrdiff_t>(breast.size() / 2),
                   breast.end());
  const double wallLevel = 1.3 * breast[breast.size() / 2];
  std::vector<double> wallY(static_cast<std::size_t>(n.z),
                            std::numeric_limits<double>::quiet_NaN());
  for (std::int64_t k = 0; k < n.z; ++k) {
    const std::int64_t js = sternalJ[static_cast<std::size_t>(k)];
    const std::int64_t im = midI[static_cast<std::size_t>(k)];
    if (js < 0) {
      continue;
    }
    // Column signal averaged over +-2 voxels in x; leave the skin (above the level), cross the
    // fat (below), and stop at the first voxel above the level again.
    auto colValue = [&](std::int64_t j) {
      double s = 0.0;
      int c = 0;
      for (std::int64_t i = std::max<std::int64_t>(0, im - 2); i <= std::min(n.x - 1, im + 2);
           ++i) {
        s += anatomy.at(i, j, k);
        ++c;
      }
      return s / c;
    };
    bool inFat = false;
    for (std::int64_t j = js; j >= 0 && j < n.y; j += jStep) {
      const double v = colValue(j);
      if (!inFat) {
        inFat = v < wallLevel;
      } else if (v >= wallLevel) {
        wallY[static_cast<std::size_t>(k)] = g.indexToLps(Index3{im, j, k})[1];
        break;
      }
    }
  }
  double bestWall = std::numeric_limits<double>::infinity();
  const double sy = std::abs(column(D, 1)[1]) * g.spacing()[1];
  for (const Vec3& s : surface) {
    const double kz = g.lpsToIndex(s)[2];
    const auto k = std::clamp<std::int64_t>(std::lround(kz), 0, n.z - 1);
    const double wy = wallY[static_cast<std::size_t>(k)];
    if (!std::isnan(wy)) {
      bestWall = std::min(bestWall, wy - s[1] - sy);
    }
  }
  if (std::isinf(bestWall)) {
    m.chest_wall_note = "not measured: no chest wall found in the tumour's slices";
  } else {
    m.chest_wall_distance_mm = std::max(0.0, bestWall);
  }
  return m;
}

}  // namespace idv::plugin
