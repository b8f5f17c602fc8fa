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
                std::vector<CutoutBuffer>& tierCuts, std::vector<CutoutScratch>& scratch) {
  const Scene& scene = f.scene;
  const bool conical = scene.compositing != Compositing::MImPCylindrical &&
                       scene.compositing != Compositing::VPImCLocal;
  // The focus's cut-out and, for MImP's lower importance tiers, one of their own each: side by
  // side, each with its own scratch (a cut-out's labelling and seed passes run on one thread).
  tierCuts.resize(fp.tiers.size());
  scratch.resize(fp.tiers.size() + 1);
  parallelFor(std::size_t{0}, fp.tiers.size() + 1, [&](std::size_t k) {
    CutoutScratch& s = scratch[k];
    if (k == 0) {
      buildCutout(fp.depth, f.camera, conical, scene.effects.cutout_slope, cut, s.work);
      if (scene.effects.fast_cutout) {
        smoothCut(cut, s.smooth, s.work);
      }
      return;
    }
    CutoutBuffer& tier = tierCuts[k - 1];
    buildCutout(fp.tiers[k - 1], f.camera, conical, scene.effects.cutout_slope, tier, s.work);
    if (!scene.effects.exact_tier_footprints) {  // the tier's footprint is made of brick boxes
      smoothCut(tier, s.smooth, s.work);
    }
  });
}

}  // namespace idv::importance::detail
