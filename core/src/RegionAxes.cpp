#include "idv/core/RegionAxes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace idv {

double voxelWidthAlong(const Geometry& g, const Vec3& u) {
  double w2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double c = dot(column(g.direction(), a), u) * g.spacing()[static_cast<std::size_t>(a)];
    w2 += c * c;
  }
  return std::sqrt(w2);
}

PlanarAxes planarAxes(const Geometry& g, const std::vector<Index3>& voxels) {
  PlanarAxes out;
  if (voxels.empty()) {
    return out;
  }
  const double sx = g.spacing()[0];
  const double sy = g.spacing()[1];
  std::map<std::int64_t, std::set<std::pair<std::int64_t, std::int64_t>>> slices;
  for (const Index3& v : voxels) {
    slices[v.k].insert({v.i, v.j});
  }
  // Long axis: the farthest pair of boundary pixel centres over every slice.
  double best = -1.0;
  std::int64_t bestK = -1;
  std::pair<std::int64_t, std::int64_t> pa;
  std::pair<std::int64_t, std::int64_t> pb;
  for (const auto& [k, pixels] : slices) {
    std::vector<std::pair<std::int64_t, std::int64_t>> boundary;
    for (const auto& [i, j] : pixels) {
      if (!pixels.count({i - 1, j}) || !pixels.count({i + 1, j}) || !pixels.count({i, j - 1}) ||
          !pixels.count({i, j + 1})) {
        boundary.emplace_back(i, j);
      }
    }
    for (std::size_t m = 0; m < boundary.size(); ++m) {
      for (std::size_t n = m; n < boundary.size(); ++n) {
        const double dx = static_cast<double>(boundary[n].first - boundary[m].first) * sx;
        const double dy = static_cast<double>(boundary[n].second - boundary[m].second) * sy;
        const double d2 = dx * dx + dy * dy;
        if (d2 > best) {
          best = d2;
          bestK = k;
          pa = boundary[m];
          pb = boundary[n];
        }
      }
    }
  }
  out.slice = bestK;
  const auto kd = static_cast<double>(bestK);
  const Vec3 ca =
      g.indexToLps(Vec3{static_cast<double>(pa.first), static_cast<double>(pa.second), kd});
  const Vec3 cb =
      g.indexToLps(Vec3{static_cast<double>(pb.first), static_cast<double>(pb.second), kd});
  const Vec3 row = column(g.direction(), 0);
  const double dLong = std::sqrt(best);
  // Direction of the long axis in the plane (the row axis for a single pixel).
  const Vec3 u = dLong > 0.0 ? (1.0 / dLong) * (cb - ca) : row;
  const double wu = voxelWidthAlong(g, u);
  out.long_axis = {ca - (0.5 * wu) * u, cb + (0.5 * wu) * u, dLong + wu};

  // Short axis: the longest chord perpendicular to u, from pixels binned along u.
  const Vec3 v = normalized(cross(g.sliceNormal(), u));
  const double wv = voxelWidthAlong(g, v);
  const double bin = std::min(sx, sy);
  std::map<std::int64_t, std::pair<double, double>> extent;  // bin -> min, max of s
  for (const auto& [i, j] : slices[bestK]) {
    const Vec3 p = g.indexToLps(Vec3{static_cast<double>(i), static_cast<double>(j), kd}) - ca;
    const double t = dot(p, u);
    const double s = dot(p, v);
    const auto b = static_cast<std::int64_t>(std::llround(t / bin));
    auto it = extent.find(b);
    if (it == extent.end()) {
      extent[b] = {s, s};
    } else {
      it->second.first = std::min(it->second.first, s);
      it->second.second = std::max(it->second.second, s);
    }
  }
  double bestShort = -1.0;
  for (const auto& [b, mm] : extent) {
    const double len = mm.second - mm.first + wv;
    if (len > bestShort) {
      bestShort = len;
      const Vec3 at = ca + (static_cast<double>(b) * bin) * u;
      out.short_axis = {at + (mm.first - 0.5 * wv) * v, at + (mm.second + 0.5 * wv) * v, len};
    }
  }
  // A chord perpendicular to the long axis is never longer than it.
  out.short_axis.length_mm = std::min(out.short_axis.length_mm, out.long_axis.length_mm);
  return out;
}

}  // namespace idv
