#include "idv/importance/CutoutBuffer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "idv/core/Parallel.h"

namespace idv::importance {

std::vector<int> nearestSeed(int w, int h, const std::vector<bool>& seed) {
  std::vector<int> nearest;
  std::vector<int> row;
  nearestSeed(w, h, seed, nearest, row);
  return nearest;
}

void nearestSeed(int w, int h, const std::vector<bool>& seed, std::vector<int>& nearest,
                 std::vector<int>& row) {
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const auto at = [w](int x, int y) {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(w) * static_cast<std::size_t>(y);
  };
  // Exact Euclidean transform in two separable passes (Felzenszwalb & Huttenlocher), carrying
  // the nearest seed instead of only its distance. Pass 1, per column: the nearest seed row.
  // Columns go in bands of kBand, each band walked row by row (contiguous memory; column by
  // column every step was a new cache line).
  constexpr int kBand = 64;
  row.resize(n);
  parallelFor(0, (w + kBand - 1) / kBand, [&](int band) {
    const int x0 = band * kBand;
    const int x1 = std::min(w, x0 + kBand);
    int mark[kBand];
    std::fill_n(mark, kBand, -1);
    for (int y = 0; y < h; ++y) {  // downwards: the last seed row at or above
      for (int x = x0; x < x1; ++x) {
        if (seed[at(x, y)]) {
          mark[x - x0] = y;
        }
        row[at(x, y)] = mark[x - x0];
      }
    }
    std::fill_n(mark, kBand, -1);
    for (int y = h - 1; y >= 0; --y) {  // upwards: the next seed row below, where nearer
      for (int x = x0; x < x1; ++x) {
        if (seed[at(x, y)]) {
          mark[x - x0] = y;
        }
        const int next = mark[x - x0];
        const int above = row[at(x, y)];
        if (next >= 0 && (above < 0 || next - y < y - above)) {
          row[at(x, y)] = next;
        }
      }
    }
  });
  // Pass 2, per row: the lower envelope of the parabolas (x - q)^2 + (y - row(q, y))^2 over the
  // columns q that have a seed; each pixel takes the parabola that is lowest at its x.
  nearest.resize(n);
  parallelForChunks(0, h, [&](int y0, int y1) {
    std::vector<int> v(static_cast<std::size_t>(w));
    std::vector<double> z(static_cast<std::size_t>(w) + 1);
    for (int y = y0; y < y1; ++y) {
      const auto f = [&](int q) {
        const double dy = y - row[at(q, y)];
        return dy * dy + static_cast<double>(q) * q;
      };
      int k = -1;
      for (int q = 0; q < w; ++q) {
        if (row[at(q, y)] < 0) {
          continue;
        }
        double s = 0.0;
        while (k >= 0) {
          const int p = v[static_cast<std::size_t>(k)];
          s = (f(q) - f(p)) / (2.0 * (q - p));
          if (s > z[static_cast<std::size_t>(k)]) {
            break;
          }
          --k;
        }
        ++k;
        v[static_cast<std::size_t>(k)] = q;
        z[static_cast<std::size_t>(k)] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
        z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
      }
      if (k < 0) {
        std::fill_n(nearest.begin() + static_cast<std::ptrdiff_t>(at(0, y)), w, -1);
        continue;  // no seed in any column reaches this row: no seed at all
      }
      int j = 0;
      for (int x = 0; x < w; ++x) {
        while (z[static_cast<std::size_t>(j) + 1] < x) {
          ++j;
        }
        const int q = v[static_cast<std::size_t>(j)];
        nearest[at(x, y)] = q + w * row[at(q, y)];
      }
    }
  });
}

CutoutBuffer buildCutout(const FootprintDepth& fp, const Camera& camera, bool conical,
                         double slope) {
  CutoutBuffer c;
  CutoutWorkspace work;
  buildCutout(fp, camera, conical, slope, c, work);
  return c;
}

void buildCutout(const FootprintDepth& fp, const Camera& camera, bool conical, double slope,
                 CutoutBuffer& c, CutoutWorkspace& work) {
  c.width = fp.width;
  c.height = fp.height;
  const std::size_t n = static_cast<std::size_t>(fp.width) * static_cast<std::size_t>(fp.height);
  const float inf = std::numeric_limits<float>::infinity();
  // Every entry is written below (sized only: no fill first).
  c.depth.resize(n);
  c.importance.resize(n);
  c.distance_px.resize(n);
  c.dir_x.resize(n);
  c.dir_y.resize(n);
  std::vector<bool>& seed = work.seed;
  seed.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    seed[i] = std::isfinite(fp.last_hit[i]);
  }
  nearestSeed(fp.width, fp.height, seed, work.nearest, work.row);
  const std::vector<int>& nearest = work.nearest;
  // e_max per connected footprint component (4-neighbourhood): each focus region's cone has
  // its apex at its own deepest last hit, as Eq. 4.2 prescribes for one focus.
  std::vector<int>& component = work.component;
  component.assign(n, -1);
  std::vector<float>& componentMax = work.componentMax;
  componentMax.clear();
  std::vector<int>& stack = work.stack;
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
  // The pixel size at each component's e_max (the cone's radius grows by it per pixel).
  std::vector<double>& componentPixelMm = work.componentPixelMm;
  componentPixelMm.resize(componentMax.size());
  for (std::size_t k = 0; k < componentMax.size(); ++k) {
    componentPixelMm[k] = camera.pixelSizeAt(static_cast<double>(componentMax[k]));
  }
  parallelFor(0, fp.height, [&](int y) {
    for (int x = 0; x < fp.width; ++x) {
      const std::size_t i = c.index(x, y);
      const int s = nearest[i];
      c.depth[i] = -inf;
      c.importance[i] = 0.0f;
      c.distance_px[i] = inf;
      c.dir_x[i] = 0.0f;
      c.dir_y[i] = 0.0f;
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
        const auto comp = static_cast<std::size_t>(component[static_cast<std::size_t>(s)]);
        const double dmm = static_cast<double>(d) * componentPixelMm[comp];
        c.depth[i] = static_cast<float>(static_cast<double>(componentMax[comp]) - dmm / slope);
      }
    }
  });
}

}  // namespace idv::importance
