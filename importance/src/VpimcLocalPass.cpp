#include <algorithm>

#include "FramePasses.h"

namespace idv::importance::detail {

void localVpimcPass(const FrameContext& f, const CutoutBuffer& cut, CastTargets& out,
                    LocalVpimcStats& lv) {
  const PreparedScene& P = f.P;
  const std::size_t nObj = f.scene.objects.size();
  const std::size_t nPix = f.pixels();
  const bool wantVisibility = f.plan.visibility;
  // S_o of Eq. 4.1 for the context in front of the focus: I_c / (I_c + I_f), with the most
  // important context and focus objects.
  double focusI = 0.0;
  double contextI = 0.0;
  for (std::size_t o = 0; o < nObj; ++o) {
    (P.focus[o] ? focusI : contextI) =
        std::max(P.focus[o] ? focusI : contextI, static_cast<double>(P.importance[o]));
  }
  lv = LocalVpimcStats{};
  lv.target = focusI + contextI > 0.0 ? contextI / (focusI + contextI) : 1.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < nPix; ++i) {
    if (cut.depth[i] > -kInf) {
      sum += static_cast<double>(out.occluder[i].a);
      ++lv.footprint_pixels;
    }
  }
  lv.alpha_avg = lv.footprint_pixels > 0 ? sum / static_cast<double>(lv.footprint_pixels) : 0.0;
  // alpha_avg = 0 (a transparent occluder) or no footprint: nothing to rescale.
  lv.scale = lv.alpha_avg > 0.0 ? lv.target / lv.alpha_avg : 1.0;
  for (std::size_t i = 0; i < nPix; ++i) {
    Rgba occ = out.occluder[i];
    if (occ.a <= 0.0f) {
      continue;
    }
    const float a2 = std::min(1.0f, static_cast<float>(static_cast<double>(occ.a) * lv.scale));
    const float k = a2 / occ.a;
    occ = {occ.r * k, occ.g * k, occ.b * k, a2};
    if (wantVisibility) {
      for (std::size_t o = 0; o < nObj; ++o) {
        float& pv = out.pixel_visibility[i * nObj + o];
        pv = k * out.occluder_visibility[i * nObj + o] + (1.0f - a2) * pv;
      }
    }
    Rgba composed = occ;
    compositeBehind(composed, out.image.pixels[i]);
    out.image.pixels[i] = composed;
  }
}

}  // namespace idv::importance::detail
