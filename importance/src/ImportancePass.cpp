#include <algorithm>
#include <cmath>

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
  const double r = std::max(0.5, 0.5 * scene.effects.footprint_dilation_px);  // half-res pixels
  std::vector<bool>& seed = work.seed;
  // Rows of the half-resolution grid in parallel: [first, last) of pixel indices per row.
  const auto rows = [&](auto body) {
    parallelFor(0, ch, [&](int y) {
      const std::size_t first = static_cast<std::size_t>(y) * static_cast<std::size_t>(cw);
      body(first, first + static_cast<std::size_t>(cw));
    });
  };
  for (std::size_t o = 0; o < nObj; ++o) {
    seed.assign(nc, false);
    bool any = false;
    for (std::size_t i = 0; i < nc; ++i) {
      seed[i] = (fp.coverage[i] >> o) & 1u;
      any = any || seed[i];
    }
    if (!any) {
      continue;
    }
    if (!image) {
      for (std::size_t i = 0; i < nc; ++i) {
        weight[i * nObj + o] = seed[i] ? 1.0f : 0.0f;
      }
      continue;
    }
    // Dilated footprint with a linear fall-off: weights fall smoothly from 1 to 0.
    nearestSeed(cw, ch, seed, work.nearest, work.row);
    const std::vector<int>& nearest = work.nearest;
    rows([&](std::size_t first, std::size_t last) {
      for (std::size_t i = first; i != last; ++i) {
        const int sd = nearest[i];
        if (sd < 0) {
          continue;
        }
        const int column = static_cast<int>(i) % cw;
        const int row = static_cast<int>(i) / cw;
        const int seedColumn = sd % cw;
        const int seedRow = sd / cw;
        const auto dx = static_cast<double>(column - seedColumn);
        const auto dy = static_cast<double>(row - seedRow);
        weight[i * nObj + o] =
            static_cast<float>(std::clamp(1.0 - std::sqrt(dx * dx + dy * dy) / r, 0.0, 1.0));
      }
    });
  }
  std::vector<float>& half = work.half;
  half.assign(nc * nObj, 1.0f);
  rows([&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i != last; ++i) {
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
  const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  sparse.resize(n * nObj);
  parallelFor(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t src = static_cast<std::size_t>(x / 2 + cw * (y / 2)) * nObj;
      std::copy_n(
          half.begin() + static_cast<std::ptrdiff_t>(src), nObj,
          sparse.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(x + W * y) * nObj));
    }
  });
}

}  // namespace idv::importance::detail
