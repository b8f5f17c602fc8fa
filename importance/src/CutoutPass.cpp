#include <algorithm>
#include <cmath>

#include "FramePasses.h"

namespace idv::importance::detail {
namespace {

/// Smooths the blocky brick cut (Sec. 4.4) with a 5 x 5 box over the finite depths.
void smoothCut(CutoutBuffer& cut, std::vector<float>& smooth) {
  const int W = cut.width;
  const int H = cut.height;
  smooth = cut.depth;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!std::isfinite(cut.depth[cut.index(x, y)])) {
        continue;
      }
      float sum = 0.0f;
      int count = 0;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const float e =
              cut.depth[cut.index(std::clamp(x + dx, 0, W - 1), std::clamp(y + dy, 0, H - 1))];
          if (std::isfinite(e)) {
            sum += e;
            ++count;
          }
        }
      }
      smooth[cut.index(x, y)] = sum / static_cast<float>(count);
    }
  }
  cut.depth.swap(smooth);
}

}  // namespace

void cutoutPass(const FrameContext& f, const Footprint& fp, CutoutBuffer& cut,
                std::vector<CutoutBuffer>& tierCuts, CutoutWorkspace& work,
                std::vector<float>& smooth) {
  const Scene& scene = f.scene;
  const bool conical = scene.compositing != Compositing::MImPCylindrical &&
                       scene.compositing != Compositing::VPImCLocal;
  buildCutout(fp.depth, f.camera, conical, scene.effects.cutout_slope, cut, work);
  if (scene.effects.fast_cutout) {
    smoothCut(cut, smooth);
  }
  // MImP's lower importance tiers: a cut-out of their own each.
  tierCuts.resize(fp.tiers.size());
  for (std::size_t k = 0; k < fp.tiers.size(); ++k) {
    buildCutout(fp.tiers[k], f.camera, conical, scene.effects.cutout_slope, tierCuts[k], work);
    if (!scene.effects.exact_tier_footprints) {
      smoothCut(tierCuts[k], smooth);  // the tier's footprint is made of brick boxes
    }
  }
}

}  // namespace idv::importance::detail
