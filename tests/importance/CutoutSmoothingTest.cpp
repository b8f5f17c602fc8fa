// The fast cut-out's 5 x 5 smoothing of a blocky brick cut (private header of importance/):
// against a direct box mean over the finite depths with clamped indices, on an image whose
// cut has holes (-inf: no cut) and a +inf pixel, down to one-pixel-wide images; the infinite
// depths stay as they are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../../importance/src/FramePasses.h"

using namespace idv::importance;

namespace {

CutoutBuffer randomCut(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> depth(100.0f, 400.0f);
  std::uniform_int_distribution<int> hole(0, 4);
  CutoutBuffer c;
  c.width = w;
  c.height = h;
  c.depth.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (float& d : c.depth) {
    d = hole(rng) == 0 ? -std::numeric_limits<float>::infinity() : depth(rng);
  }
  c.depth[c.depth.size() / 2] = std::numeric_limits<float>::infinity();
  return c;
}

/// The box mean pixel by pixel, in double.
std::vector<float> direct(const CutoutBuffer& c) {
  std::vector<float> out = c.depth;
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      if (!std::isfinite(c.depth[c.index(x, y)])) {
        continue;
      }
      double sum = 0.0;
      int count = 0;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const float e = c.depth[c.index(std::clamp(x + dx, 0, c.width - 1),
                                          std::clamp(y + dy, 0, c.height - 1))];
          if (std::isfinite(e)) {
            sum += static_cast<double>(e);
            ++count;
          }
        }
      }
      out[c.index(x, y)] = static_cast<float>(sum / count);
    }
  }
  return out;
}

}  // namespace

TEST(CutoutSmoothing, SeparablePassesEqualTheBoxMeanOfTheFiniteDepths) {
  CutoutWorkspace work;
  std::vector<float> scratch;
  for (const auto& [w, h] :
       {std::pair{64, 48}, std::pair{7, 5}, std::pair{1, 9}, std::pair{9, 1}}) {
    CutoutBuffer cut = randomCut(w, h, static_cast<unsigned>(w * 100 + h));
    const std::vector<float> want = direct(cut);
    detail::smoothCut(cut, scratch, work);
    int infinite = 0;
    for (std::size_t i = 0; i < want.size(); ++i) {
      if (!std::isfinite(want[i])) {
        EXPECT_EQ(cut.depth[i], want[i]) << w << "x" << h << " pixel " << i;
        ++infinite;
        continue;
      }
      // Float sums of at most 25 depths under 400 mm: well within 1e-3 mm of the exact mean.
      EXPECT_NEAR(cut.depth[i], want[i], 1e-3f) << w << "x" << h << " pixel " << i;
    }
    EXPECT_GE(infinite, 1);  // the +inf pixel at least
  }
}
