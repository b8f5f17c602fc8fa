#include "idv/importance/CutoutBuffer.h"

#include <cmath>

namespace idv::importance {

std::vector<int> nearestSeed(int w, int h, const std::vector<bool>& seed) {
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // Nearest seed kept as coordinates (sx, sy); -1 where none has arrived yet.
  std::vector<int> sx(n, -1);
  std::vector<int> sy(n, -1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(x) + static_cast<std::size_t>(w) * static_cast<std::size_t>(y);
      if (seed[i]) {
        sx[i] = x;
        sy[i] = y;
      }
    }
  }
  auto relax = [&](int x, int y, int nx, int ny) {
    if (nx < 0 || ny < 0 || nx >= w || ny >= h) {
      return;
    }
    const std::size_t q =
        static_cast<std::size_t>(nx) + static_cast<std::size_t>(w) * static_cast<std::size_t>(ny);
    if (sx[q] < 0) {
      return;
    }
    const std::size_t p =
        static_cast<std::size_t>(x) + static_cast<std::size_t>(w) * static_cast<std::size_t>(y);
    const long dxn = x - sx[q], dyn = y - sy[q];
    if (sx[p] < 0) {
      sx[p] = sx[q];
      sy[p] = sy[q];
      return;
    }
    const long dxc = x - sx[p], dyc = y - sy[p];
    if (dxn * dxn + dyn * dyn < dxc * dxc + dyc * dyc) {
      sx[p] = sx[q];
      sy[p] = sy[q];
    }
  };
  // One forward and one backward raster pass propagate the nearest seeds (8SSEDT-style;
  // near-exact Euclidean, errors below a pixel in rare configurations).
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      relax(x, y, x - 1, y);
      relax(x, y, x, y - 1);
      relax(x, y, x - 1, y - 1);
      relax(x, y, x + 1, y - 1);
    }
    for (int x = w - 1; x >= 0; --x) {
      relax(x, y, x + 1, y);
    }
  }
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) {
      relax(x, y, x + 1, y);
      relax(x, y, x, y + 1);
      relax(x, y, x + 1, y + 1);
      relax(x, y, x - 1, y + 1);
    }
    for (int x = 0; x < w; ++x) {
      relax(x, y, x - 1, y);
    }
  }
  std::vector<int> nearest(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (sx[i] >= 0) {
      nearest[i] = sx[i] + w * sy[i];
    }
  }
  return nearest;
}

CutoutBuffer buildCutout(const FootprintDepth& fp, const Camera& camera, bool conical,
                         double slope) {
  CutoutBuffer c;
  c.width = fp.width;
  c.height = fp.height;
  const std::size_t n = static_cast<std::size_t>(fp.width) * static_cast<std::size_t>(fp.height);
  const float inf = std::numeric_limits<float>::infinity();
  c.depth.assign(n, -inf);
  c.importance.assign(n, 0.0f);
  c.distance_px.assign(n, inf);
  c.dir_x.assign(n, 0.0f);
  c.dir_y.assign(n, 0.0f);
  std::vector<bool> seed(n);
  for (std::size_t i = 0; i < n; ++i) {
    seed[i] = std::isfinite(fp.last_hit[i]);
  }
  const std::vector<int> nearest = nearestSeed(fp.width, fp.height, seed);
  // e_max per connected footprint component (4-neighbourhood): each focus region's cone has
  // its apex at its own deepest last hit, as Eq. 4.2 prescribes for one focus.
  std::vector<int> component(n, -1);
  std::vector<float> componentMax;
  std::vector<int> stack;
  for (std::size_t start = 0; start < n; ++start) {
    if (!seed[start] || component[start] >= 0) {
      continue;
    }
    const int id = static_cast<int>(componentMax.size());
    componentMax.push_back(-inf);
    stack.assign(1, static_cast<int>(start));
    component[start] = id;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      componentMax[static_cast<std::size_t>(id)] = std::max(
          componentMax[static_cast<std::size_t>(id)], fp.last_hit[static_cast<std::size_t>(p)]);
      const int px = p % fp.width;
      const int py = p / fp.width;
      const int nb[4][2] = {{px - 1, py}, {px + 1, py}, {px, py - 1}, {px, py + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= fp.width || q[1] >= fp.height) {
          continue;
        }
        const auto qi = static_cast<std::size_t>(q[0] + fp.width * q[1]);
        if (seed[qi] && component[qi] < 0) {
          component[qi] = id;
          stack.push_back(static_cast<int>(qi));
        }
      }
    }
  }
  for (int y = 0; y < fp.height; ++y) {
    for (int x = 0; x < fp.width; ++x) {
      const std::size_t i = c.index(x, y);
      const int s = nearest[i];
      if (s < 0) {
        continue;
      }
      const float dx = static_cast<float>(x - s % fp.width);
      const float dy = static_cast<float>(y - s / fp.width);
      const float d = std::sqrt(dx * dx + dy * dy);
      c.distance_px[i] = d;
      if (d > 0.0f) {
        c.dir_x[i] = dx / d;
        c.dir_y[i] = dy / d;
      }
      c.importance[i] = fp.importance[static_cast<std::size_t>(s)];
      if (d == 0.0f) {
        c.depth[i] = fp.last_hit[i];
      } else if (conical) {
        const float emax =
            componentMax[static_cast<std::size_t>(component[static_cast<std::size_t>(s)])];
        const double dmm = static_cast<double>(d) * camera.pixelSizeAt(static_cast<double>(emax));
        c.depth[i] = static_cast<float>(static_cast<double>(emax) - dmm / slope);
      }
    }
  }
  return c;
}

}  // namespace idv::importance
