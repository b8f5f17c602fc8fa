#include "idv/breast/LesionMeasures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "idv/core/Errors.h"
#include "idv/core/RegionAxes.h"

namespace idv::breast {
namespace {

Index3 indexOf(const Size3& n, std::int64_t v) {
  return {v % n.x, (v / n.x) % n.y, v / (n.x * n.y)};
}

/// Distance from the surface voxel centred at a to the surface point b: less half a voxel's
/// width along it (the voxel's centre lies that far inside the lesion's surface).
double surfaceDistance(const Geometry& g, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l = norm(d);
  if (l <= 0.0) {
    return 0.0;
  }
  return std::max(0.0, l - 0.5 * voxelWidthAlong(g, (1.0 / l) * d));
}

/// surfaceDistance from the lesion's surface voxel nearest to any of the targets (skin points,
/// a nipple) to that target.
std::optional<double> nearestSurfaceDistance(const Geometry& g, const std::vector<Vec3>& surface,
                                             const std::vector<Vec3>& targets) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<double> distance;
  for (const Vec3& s : surface) {
    for (const Vec3& t : targets) {
      const Vec3 e = t - s;
      const double l2 = dot(e, e);
      if (l2 < best) {
        best = l2;
        distance = surfaceDistance(g, s, t);
      }
    }
  }
  return distance;
}

}  // namespace

LesionMeasures measureLesion(const BreastAnatomy& anatomy,
                             const std::vector<std::int64_t>& voxels) {
  if (voxels.empty()) {
    throw InputError("lesion measurement: the lesion has no voxel");
  }
  const Geometry& g = anatomy.grid;
  const Size3 n = g.size();
  LesionMeasures m;
  m.voxels = voxels.size();
  m.volume_mm3 = static_cast<double>(voxels.size()) * g.voxelVolumeMm3();

  // Membership on the lesion's bounding box, grown by one voxel so neighbours need no checks.
  Index3 lo{n.x, n.y, n.z};
  Index3 hi{-1, -1, -1};
  for (const std::int64_t v : voxels) {
    const Index3 p = indexOf(n, v);
    lo = {std::min(lo.i, p.i), std::min(lo.j, p.j), std::min(lo.k, p.k)};
    hi = {std::max(hi.i, p.i), std::max(hi.j, p.j), std::max(hi.k, p.k)};
  }
  const Size3 bn{hi.i - lo.i + 3, hi.j - lo.j + 3, hi.k - lo.k + 3};
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(bn.x * bn.y * bn.z), 0);
  const auto local = [&](const Index3& p) {
    return static_cast<std::size_t>((p.i - lo.i + 1) +
                                    bn.x * ((p.j - lo.j + 1) + bn.y * (p.k - lo.k + 1)));
  };
  for (const std::int64_t v : voxels) {
    inside[local(indexOf(n, v))] = 1;
  }

  Vec3 sum{};
  Vec3 mn{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 mx = -1.0 * mn;
  std::vector<Vec3> surface;
  const std::size_t sy = static_cast<std::size_t>(bn.x);
  const std::size_t sz = static_cast<std::size_t>(bn.x * bn.y);
  for (const std::int64_t v : voxels) {
    const Index3 p = indexOf(n, v);
    const Vec3 lps = g.indexToLps(p);
    sum = sum + lps;
    for (int a = 0; a < 3; ++a) {
      mn[a] = std::min(mn[a], lps[a]);
      mx[a] = std::max(mx[a], lps[a]);
    }
    const std::size_t o = local(p);
    const bool edge = p.i == 0 || p.j == 0 || p.k == 0 || p.i == n.x - 1 || p.j == n.y - 1 ||
                      p.k == n.z - 1 || inside[o - 1] == 0 || inside[o + 1] == 0 ||
                      inside[o - sy] == 0 || inside[o + sy] == 0 || inside[o - sz] == 0 ||
                      inside[o + sz] == 0;
    if (edge) {
      surface.push_back(lps);
    }
  }
  m.center_lps = (1.0 / static_cast<double>(voxels.size())) * sum;
  for (int a = 0; a < 3; ++a) {
    Vec3 axis{};
    axis[a] = 1.0;
    m.extent_mm[a] = mx[a] - mn[a] + voxelWidthAlong(g, axis);
  }

  // Largest diameter: the farthest pair of surface voxel centres, plus one voxel's width along
  // it (each centre lies half a voxel inside the surface).
  double best = -1.0;
  for (std::size_t a = 0; a < surface.size(); ++a) {
    for (std::size_t b = a; b < surface.size(); ++b) {
      const Vec3 d = surface[b] - surface[a];
      const double l2 = dot(d, d);
      if (l2 > best) {
        best = l2;
        m.diameter_from_lps = surface[a];
        m.diameter_to_lps = surface[b];
      }
    }
  }
  const Vec3 d = m.diameter_to_lps - m.diameter_from_lps;
  const double length = norm(d);
  m.largest_diameter_mm =
      length + voxelWidthAlong(g, length > 0.0 ? (1.0 / length) * d : Vec3{1.0, 0.0, 0.0});

  m.side = m.center_lps[0] >= anatomy.midline_x ? BodySide::Left : BodySide::Right;

  // Skin: the nearest point of the skin's outer surface.
  if (!anatomy.skin.empty()) {
    m.distance_to_skin_mm = nearestSurfaceDistance(g, surface, anatomy.skin);
  } else {
    m.notes.push_back("skin: no air around the body in this field of view");
  }

  // Chest wall: per axial slice, the wall's y against the surface voxels in that slice.
  double bestWall = std::numeric_limits<double>::infinity();
  const double wy = std::abs(column(g.direction(), 1)[1]) * g.spacing()[1];
  for (const Vec3& s : surface) {
    const auto k = std::clamp<std::int64_t>(std::lround(g.lpsToIndex(s)[2]), 0, n.z - 1);
    const double wall = anatomy.chest_wall_y.empty()
                            ? std::numeric_limits<double>::quiet_NaN()
                            : anatomy.chest_wall_y[static_cast<std::size_t>(k)];
    if (!std::isnan(wall)) {
      bestWall = std::min(bestWall, wall - s[1] - wy);
    }
  }
  if (std::isinf(bestWall)) {
    m.notes.push_back("chest wall: " + (anatomy.chest_wall_note.empty()
                                            ? std::string("not found in the lesion's slices")
                                            : anatomy.chest_wall_note));
  } else {
    m.distance_to_chest_wall_mm = std::max(0.0, bestWall);
  }

  const std::optional<Vec3>& nipple =
      m.side == BodySide::Left ? anatomy.nipple_left : anatomy.nipple_right;
  if (nipple) {
    m.distance_to_nipple_mm = nearestSurfaceDistance(g, surface, {*nipple});
  } else {
    m.notes.push_back("nipple: no skin of this breast in the field of view");
  }
  return m;
}

}  // namespace idv::breast
