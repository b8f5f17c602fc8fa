#include <algorithm>
#include <cmath>

#include "FramePasses.h"
#include "idv/core/Parallel.h"

namespace idv::importance::detail {

void smoothCut(CutoutBuffer& cut, std::vector<float>& smooth, CutoutWorkspace& work) {
  // Two separable passes: row sums of the finite depths and their counts, then column sums of
  // those, rows in parallel.
  std::vector<float>& rowSum = work.rowSum;
  std::vector<float>& rowCount = work.rowCount;
  const int W = cut.width;
  const int H = cut.height;
  const std::size_t n = cut.depth.size();
  rowSum.resize(n);
  rowCount.resize(n);
  parallelFor(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      float sum = 0.0f;
      float count = 0.0f;
      for (int dx = -2; dx <= 2; ++dx) {
        const float e = cut.depth[cut.index(std::clamp(x + dx, 0, W - 1), y)];
        if (std::isfinite(e)) {
          sum += e;
          count += 1.0f;
        }
      }
      rowSum[cut.index(x, y)] = sum;
      rowCount[cut.index(x, y)] = count;
    }
  });
  smooth.resize(n);
  parallelFor(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t i = cut.index(x, y);
      if (!std::isfinite(cut.depth[i])) {
        smooth[i] = cut.depth[i];
        continue;
      }
      float sum = 0.0f;
      float count = 0.0f;
      for (int dy = -2; dy <= 2; ++dy) {
        const std::size_t r = cut.index(x, std::clamp(y + dy, 0, H - 1));
        sum += rowSum[r];
        count += rowCount[r];
      }
      smooth[i] = sum / count;
    }
  });
  cut.depth.swap(smooth);
}

void cutoutPass(const FrameContext& f, const Footprint& fp, CutoutBuffer& cut,
                std::vector<CutoutBuffer>& tierCuts, CutoutWorkspace& work,
                std::vector<float>& smooth) {
  const Scene& scene = f.scene;
  const bool conical = scene.compositing != Compositing::MImPCylindrical &&
                       scene.compositing != Compositing::VPImCLocal;
  buildCutout(fp.depth, f.camera, conical, scene.effects.cutout_slope, cut, work);
  if (scene.effects.fast_cutout) {
    smoothCut(cut, smooth, work);
  }
  // MImP's lower importance tiers: a cut-out of their own each.
  tierCuts.resize(fp.tiers.size());
  for (std::size_t k = 0; k < fp.tiers.size(); ++k) {
    buildCutout(fp.tiers[k], f.camera, conical, scene.effects.cutout_slope, tierCuts[k], work);
    if (!scene.effects.exact_tier_footprints) {  // the tier's footprint is made of brick boxes
      smoothCut(tierCuts[k], smooth, work);
    }
  }
}

}  // namespace idv::importance::detail
