#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "FramePasses.h"
#include "idv/core/Parallel.h"

namespace idv::importance::detail {

namespace {

/// A rectangle of the half-resolution grid, [x0, x1] x [y0, y1] (empty when x0 > x1).
struct Window {
  int x0 = std::numeric_limits<int>::max();
  int y0 = std::numeric_limits<int>::max();
  int x1 = -1;
  int y1 = -1;

  [[nodiscard]] bool empty() const { return x0 > x1 || y0 > y1; }
  void add(int x, int y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  void add(const Window& w) {
    if (!w.empty()) {
      add(w.x0, w.y0);
      add(w.x1, w.y1);
    }
  }
  /// Grown by d on every side, clipped to a w x h grid.
  [[nodiscard]] Window grown(int d, int w, int h) const {
    if (empty()) {
      return *this;
    }
    return {std::max(0, x0 - d), std::max(0, y0 - d), std::min(w - 1, x1 + d),
            std::min(h - 1, y1 + d)};
  }
  [[nodiscard]] Window intersected(const Window& o) const {
    return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
  }
};

}  // namespace

void importancePass(const FrameContext& f, const Footprint& fp, SparsenessWork& work,
                    std::vector<float>& sparse) {
  const Scene& scene = f.scene;
  const PreparedScene& P = f.P;
  const int W = f.width();
  const int H = f.height();
  const std::size_t nObj = scene.objects.size();
  // On the half-resolution coverage grid, then copied to every pixel of each 2 x 2 block.
  const int cw = fp.coverage_width;
  const int ch = fp.coverage_height;
  const std::size_t nc = static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch);
  std::vector<float>& weight = work.weight;
  weight.assign(nc * nObj, 0.0f);
  const bool image = scene.compositing == Compositing::AImCImage;
  const double r = std::max(0.5, 0.5 * scene.effects.footprint_dilation_px);  // half-res pixels
  // Where each object's weight can be above 0: its coverage's box, grown by the fall-off.
  const int reach = image ? static_cast<int>(std::ceil(r)) : 0;
  std::vector<Window> covered(nObj);
  for (int y = 0; y < ch; ++y) {
    for (int x = 0; x < cw; ++x) {
      for (std::uint64_t v = fp.coverage[pixelIndex(x, y, cw)]; v != 0; v &= v - 1) {
        const auto o = static_cast<std::size_t>(std::countr_zero(v));
        if (o < nObj) {
          covered[o].add(x, y);
        }
      }
    }
  }
  std::vector<Window> reaches(nObj);
  for (std::size_t o = 0; o < nObj; ++o) {
    reaches[o] = covered[o].grown(reach, cw, ch);
  }
  // S differs from 1 only where two objects weigh in: an object's weight is needed only where
  // another one's can be above 0 (elsewhere the pixel keeps S = 1 whatever it is).
  std::vector<Window> needed(nObj);
  Window anyNeeded;
  for (std::size_t o = 0; o < nObj; ++o) {
    Window others;
    for (std::size_t q = 0; q < nObj; ++q) {
      if (q != o) {
        others.add(reaches[q]);
      }
    }
    needed[o] = reaches[o].intersected(others);
    anyNeeded.add(needed[o]);
  }
  std::vector<bool>& seed = work.seed;
  for (std::size_t o = 0; o < nObj; ++o) {
    const Window& need = needed[o];
    if (need.empty()) {
      continue;
    }
    if (!image) {
      for (int y = need.y0; y <= need.y1; ++y) {
        for (int x = need.x0; x <= need.x1; ++x) {
          const std::size_t i = pixelIndex(x, y, cw);
          weight[i * nObj + o] = ((fp.coverage[i] >> o) & 1u) != 0 ? 1.0f : 0.0f;
        }
      }
      continue;
    }
    // Dilated footprint with a linear fall-off: weights fall smoothly from 1 to 0. The nearest
    // seed within r of a needed pixel lies within r of the needed window: the transform runs on
    // that window grown by r (farther seeds give weight 0 anyway).
    const Window win = need.grown(reach, cw, ch);
    const int ww = win.x1 - win.x0 + 1;
    const int wh = win.y1 - win.y0 + 1;
    seed.assign(static_cast<std::size_t>(ww) * static_cast<std::size_t>(wh), false);
    bool any = false;
    for (int y = 0; y < wh; ++y) {
      for (int x = 0; x < ww; ++x) {
        const bool s = ((fp.coverage[pixelIndex(win.x0 + x, win.y0 + y, cw)] >> o) & 1u) != 0;
        seed[pixelIndex(x, y, ww)] = s;
        any = any || s;
      }
    }
    if (!any) {
      continue;
    }
    nearestSeed(ww, wh, seed, work.nearest, work.row);
    const std::vector<int>& nearest = work.nearest;
    parallelFor(need.y0, need.y1 + 1, [&](int y) {
      for (int x = need.x0; x <= need.x1; ++x) {
        const int sd = nearest[pixelIndex(x - win.x0, y - win.y0, ww)];
        if (sd < 0) {
          continue;
        }
        const int seedRow = sd / ww;  // in the window
        const auto dx = static_cast<double>(x - win.x0 - (sd - seedRow * ww));
        const auto dy = static_cast<double>(y - win.y0 - seedRow);
        weight[pixelIndex(x, y, cw) * nObj + o] =
            static_cast<float>(std::clamp(1.0 - std::sqrt(dx * dx + dy * dy) / r, 0.0, 1.0));
      }
    });
  }
  std::vector<float>& half = work.half;
  half.assign(nc * nObj, 1.0f);
  if (!anyNeeded.empty()) {
    parallelFor(anyNeeded.y0, anyNeeded.y1 + 1, [&](int y) {
      for (int x = anyNeeded.x0; x <= anyNeeded.x1; ++x) {
        const std::size_t i = pixelIndex(x, y, cw);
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
    });
  }
  // Every pixel of a 2 x 2 block takes its half-resolution entry: even rows entry by entry,
  // odd rows as a copy of the row above.
  const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  sparse.resize(n * nObj);  // the frame before's buffer when the size is the same: no fill
  const std::size_t rowLength = static_cast<std::size_t>(W) * nObj;
  parallelFor(0, (H + 1) / 2, [&](int hy) {
    float* row = sparse.data() + static_cast<std::size_t>(2 * hy) * rowLength;
    const float* src =
        half.data() + static_cast<std::size_t>(hy) * static_cast<std::size_t>(cw) * nObj;
    for (int x = 0; x < W; ++x) {
      std::copy_n(src + static_cast<std::size_t>(x / 2) * nObj, nObj,
                  row + static_cast<std::size_t>(x) * nObj);
    }
    if (2 * hy + 1 < H) {
      std::copy_n(row, rowLength, row + rowLength);
    }
  });
}

}  // namespace idv::importance::detail
