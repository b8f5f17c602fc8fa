#include "FramePasses.h"

namespace idv::importance::detail {

void haloPass(const FrameContext& f, const CutoutBuffer& cut, int downsample, RgbaImage& image) {
  const Effects& effects = f.scene.effects;
  const float width = static_cast<float>(effects.halo_width_px / downsample);
  const auto& hc = effects.halo_rgb;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const float d = cut.distance_px[i];
    if (d > 0.0f && d <= width) {
      const float w = 0.85f * (1.0f - d / width);
      Rgba& p = image.pixels[i];
      p = {p.r * (1 - w) + static_cast<float>(hc[0]) * w,
           p.g * (1 - w) + static_cast<float>(hc[1]) * w,
           p.b * (1 - w) + static_cast<float>(hc[2]) * w, p.a * (1 - w) + w};
    }
  }
}

}  // namespace idv::importance::detail
