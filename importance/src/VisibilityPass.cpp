#include "FramePasses.h"

namespace idv::importance::detail {

std::vector<ObjectVisibility> visibilityPass(const FrameContext& f, const CastTargets& out) {
  const std::size_t nObj = f.scene.objects.size();
  const std::size_t nPix = f.pixels();
  std::vector<ObjectVisibility> objects(nObj);
  for (std::size_t o = 0; o < nObj; ++o) {
    ObjectVisibility& ov = objects[o];
    ov.name = f.scene.objects[o].name;
    ov.importance = f.scene.objects[o].importance;
    double v = 0.0;
    std::int64_t area = 0;
    for (std::size_t i = 0; i < nPix; ++i) {
      const float pv = out.pixel_visibility[i * nObj + o];
      v += static_cast<double>(pv);
      area += pv > 0.0f ? 1 : 0;
    }
    ov.visibility = v;
    ov.projected_area = area;
    ov.normalised_visibility = area > 0 ? v / static_cast<double>(area) : 0.0;
  }
  return objects;
}

}  // namespace idv::importance::detail
