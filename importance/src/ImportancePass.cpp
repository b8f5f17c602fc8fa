#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "FramePasses.h"
#include "idv/core/Parallel.h"

namespace idv::importance::detail {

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
  const double r = fallOffRadius(scene);
  // Where each object's weight can be above 0: its coverage's box, grown by the fall-off.
  const int reach = fallOffReach(scene);
  std::vector<PixelWindow> covered(nObj);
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
  // S differs from 1 only where two objects weigh in: an object's weight is needed only where
  // another one's can be above 0 (elsewhere the pixel keeps S = 1 whatever it is).
  const std::vector<PixelWindow> needed = overlapWindows(covered, reach, cw, ch);
  PixelWindow anyNeeded;
  for (const PixelWindow& w : needed) {
    anyNeeded.add(w);
  }
  std::vector<bool>& seed = work.seed;
  for (std::size_t o = 0; o < nObj; ++o) {
    const PixelWindow& need = needed[o];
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
    const PixelWindow win = need.grown(reach, cw, ch);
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
  // odd rows as a copy of the row above. Outside the overlap windows every level is 1: the
  // buffer keeps 1 there from frame to frame, and only this frame's windows and the last
  // frame's are written.
  const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  PixelWindow region = anyNeeded;
  if (sparse.size() != n * nObj || work.written_width != W || work.written_height != H) {
    sparse.assign(n * nObj, 1.0f);  // (the same size and grid: the same object count)
    work.written_width = W;
    work.written_height = H;
  } else {
    region.add(work.written);
  }
  work.written = anyNeeded;
  if (region.empty()) {
    return;
  }
  const std::size_t rowLength = static_cast<std::size_t>(W) * nObj;
  const int x0 = 2 * region.x0;
  const int x1 = std::min(W - 1, 2 * region.x1 + 1);
  const std::size_t span = static_cast<std::size_t>(x1 - x0 + 1) * nObj;
  parallelFor(region.y0, region.y1 + 1, [&](int hy) {
    float* row = sparse.data() + static_cast<std::size_t>(2 * hy) * rowLength;
    const float* src =
        half.data() + static_cast<std::size_t>(hy) * static_cast<std::size_t>(cw) * nObj;
    for (int x = x0; x <= x1; ++x) {
      std::copy_n(src + static_cast<std::size_t>(x / 2) * nObj, nObj,
                  row + static_cast<std::size_t>(x) * nObj);
    }
    if (2 * hy + 1 < H) {
      const std::size_t first = static_cast<std::size_t>(x0) * nObj;
      std::copy_n(row + first, span, row + rowLength + first);
    }
  });
}

}  // namespace idv::importance::detail
