#include "idv/breast/BreastAnatomy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <itkConnectedComponentImageFilter.h>
#include <itkRelabelComponentImageFilter.h>

#include "idv/core/Errors.h"
#include "idv/core/ItkView.h"

namespace idv::breast {
namespace {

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
/// lungs stay inside the body.
Volume<std::uint8_t> bodyMask(const CtVolume& v, double threshold) {
  const Size3 n = v.size();
  Volume<std::uint8_t> body(v.geometry(), 1);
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

/// Keeps the body's largest connected part (6-connected): noise above the threshold in the
/// air around the patient is not skin.
void keepLargestPart(Volume<std::uint8_t>& body) {
  using Mask = itk::Image<std::uint8_t, 3>;
  using Parts = itk::Image<std::uint32_t, 3>;
  auto cc = itk::ConnectedComponentImageFilter<Mask, Parts>::New();
  cc->SetInput(asItkImage(body));
  cc->SetFullyConnected(false);
  auto relabel = itk::RelabelComponentImageFilter<Parts, Parts>::New();
  relabel->SetInput(cc->GetOutput());
  relabel->Update();
  const std::uint32_t* parts = relabel->GetOutput()->GetBufferPointer();
  for (std::size_t v = 0; v < body.voxelCount(); ++v) {
    body.data()[v] = parts[v] == 1 ? 1 : 0;
  }
}

void findChestWall(const CtVolume& anatomy, BreastAnatomy& a) {
  const Geometry& g = anatomy.geometry();
  const Size3 n = g.size();
  a.chest_wall_y.assign(static_cast<std::size_t>(n.z), std::numeric_limits<double>::quiet_NaN());
  const Mat3& D = g.direction();
  const double cos25 = std::cos(25.0 * std::numbers::pi / 180.0);
  if (std::abs(D[0]) < cos25 || std::abs(D[4]) < cos25) {
    a.chest_wall_note = "not measured: the grid's rows and columns are not along x and y";
    return;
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
        if (a.body.at(i, j, k) != 0) {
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
      if (a.body.at(im, j, k) != 0) {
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
        if (a.body.at(i, j, k) != 0) {
          breast.push_back(anatomy.at(i, j, k));
        }
      }
    }
  }
  if (breast.size() < 100) {
    a.chest_wall_note = "not measured: no breast tissue anterior to the midline body surface";
    return;
  }
  std::nth_element(breast.begin(), breast.begin() + static_cast<std::ptrdiff_t>(breast.size() / 2),
                   breast.end());
  const double wallLevel = 1.3 * breast[breast.size() / 2];
  bool any = false;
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
        a.chest_wall_y[static_cast<std::size_t>(k)] = g.indexToLps(Index3{im, j, k})[1];
        any = true;
        break;
      }
    }
  }
  if (!any) {
    a.chest_wall_note = "not measured: no chest wall found along the midline";
  }
}

}  // namespace

BreastAnatomy findBreastAnatomy(const CtVolume& anatomy) {
  const Geometry& g = anatomy.geometry();
  if (g.voxelCount() == 0) {
    throw InputError("breast anatomy: empty volume");
  }
  const Size3 n = g.size();
  BreastAnatomy a;
  a.grid = g;
  a.body = bodyMask(anatomy, bodyThreshold(anatomy));
  keepLargestPart(a.body);
  Vec3 sum{};
  std::int64_t count = 0;
  // The skin: the faces between a body voxel and an air voxel (6-neighbours inside the field of
  // view; where the body meets the grid's edge there is no skin to measure to). Measured: the
  // threshold crossing interpolated between the two centres is biased inwards where the thin
  // skin falls between slices and fat borders the air (on the phantom, 1.6 mm at 2.5 mm slices).
  const std::array<Index3, 6> steps = {Index3{-1, 0, 0}, Index3{1, 0, 0},  Index3{0, -1, 0},
                                       Index3{0, 1, 0},  Index3{0, 0, -1}, Index3{0, 0, 1}};
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        if (a.body.at(i, j, k) == 0) {
          continue;
        }
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        sum = sum + p;
        ++count;
        for (const Index3& d : steps) {
          const Index3 q{i + d.i, j + d.j, k + d.k};
          if (q.i >= 0 && q.j >= 0 && q.k >= 0 && q.i < n.x && q.j < n.y && q.k < n.z &&
              a.body.at(q.i, q.j, q.k) == 0) {
            a.skin.push_back(0.5 * (p + g.indexToLps(q)));
          }
        }
      }
    }
  }
  a.midline_x = count > 0 ? sum[0] / static_cast<double>(count) : 0.0;
  // The nipple: the most anterior skin point of each breast, centred over the skin points
  // within one voxel of it (a rounded tip has several at nearly the same depth).
  for (int side = 0; side < 2; ++side) {
    const auto onSide = [&](const Vec3& p) { return (p[0] >= a.midline_x) == (side == 1); };
    double front = std::numeric_limits<double>::infinity();
    for (const Vec3& p : a.skin) {
      if (onSide(p)) {
        front = std::min(front, p[1]);
      }
    }
    if (std::isinf(front)) {
      continue;
    }
    Vec3 c{};
    int tipPoints = 0;
    for (const Vec3& p : a.skin) {
      if (onSide(p) && p[1] <= front + g.spacing()[1]) {
        c = c + p;
        ++tipPoints;
      }
    }
    c = (1.0 / tipPoints) * c;
    c[1] = front;
    (side == 1 ? a.nipple_left : a.nipple_right) = c;
  }
  findChestWall(anatomy, a);
  return a;
}

BodySide markNipple(BreastAnatomy& a, const Vec3& point, double max_snap_mm) {
  const bool left = point[0] >= a.midline_x;
  const Vec3* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& p : a.skin) {
    if ((p[0] >= a.midline_x) == left && norm(p - point) < best) {
      best = norm(p - point);
      nearest = &p;
    }
  }
  const std::string side = left ? "left" : "right";
  if (nearest == nullptr) {
    throw InputError("nipple mark: no skin of the " + side + " breast in the field of view");
  }
  if (best > max_snap_mm) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "nipple mark: the point is %.1f mm from the skin of the %s breast (at most %.1f "
                  "mm allowed); mark the nipple on the skin",
                  best, side.c_str(), max_snap_mm);
    throw InputError(buf);
  }
  (left ? a.nipple_left : a.nipple_right) = *nearest;
  (left ? a.nipple_left_marked : a.nipple_right_marked) = true;
  return left ? BodySide::Left : BodySide::Right;
}

}  // namespace idv::breast
