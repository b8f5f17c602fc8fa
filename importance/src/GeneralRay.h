// Private to importance/: the main cast's general per-sample loop, for every pixel the DVR
// kernel does not take -- other styles and two-level segments, sparseness schemes (style,
// screen door, thinning, saturation), tone shading, visibility and local VPImC's occluder.
#pragma once

#include <cstddef>
#include <vector>

#include "FramePasses.h"

namespace idv::importance::detail {

/// What the main cast decided once per frame and both ray paths read.
struct CastSetup {
  Compositing mode = Compositing::None;  ///< None without focus and between global VPImC steps
  bool cut_active = false;               ///< a cut depth is read per sample
  const CutoutBuffer& cut;
  const std::vector<CutoutBuffer>& tier_cuts;  ///< MImP's lower importance tiers (or none)
  const std::vector<float>& sparse;            ///< S_o, pixels x objects (importance pass) or empty
  bool two_level = false;
  bool visibility = false;
  bool local_vpimc = false;
  Vec3 right{}, up{}, view{};  ///< camera basis, LPS
  Vec3 light{}, half{};        ///< light direction and Phong half vector (gradient convention)

  /// The cut-out wall's normal at a pixel (LPS): the cone's slope along the direction to the
  /// nearest footprint pixel; the kernel and the general loop both blend it in behind the cut.
  [[nodiscard]] Vec3 wallNormal(std::size_t pix, double slope) const;
};

/// The cut-out of pixel `pix` for the DVR kernel and the general loop: the focus's cut and,
/// with MImP's importance tiers, each tier's.
void setPixelCut(KernelPixel& kp, const CutoutBuffer& cut, const std::vector<CutoutBuffer>& tiers,
                 std::size_t pix);

/// Casts pixel (x, y)'s ray `r` through the general loop into `acc`; visibility and the
/// occluder go to `out` when the setup asks for them.
void castGeneralRay(const FrameContext& fc, const CastSetup& setup, int x, int y, const IndexRay& r,
                    Rgba& acc, CastTargets& targets, Counters& c);

}  // namespace idv::importance::detail
