#include "ProneBreast.h"

#include <cmath>

namespace idv::test {

ProneBreast proneBreast() {
  const Geometry g({120, 100, 30}, {1.0, 1.0, 2.0}, {-60.0, -50.0, -30.0});
  ProneBreast l{std::make_shared<CtVolume>(g), std::make_shared<LabelVolume>(g)};
  for (std::int64_t k = 0; k < 30; ++k) {
    for (std::int64_t j = 0; j < 100; ++j) {
      for (std::int64_t i = 0; i < 120; ++i) {
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        std::int16_t v = 0;
        if (p[1] >= 10.0 && std::abs(p[0]) <= 55.0) {
          v = p[1] < 12.0 ? 350 : (p[1] < 16.0 ? 160 : 260);
        } else if (p[1] < 10.0) {
          for (const double cx : {-30.0, 30.0}) {
            const double r = norm(p - Vec3{cx, 10.0, 0.0});
            if (r <= 25.0) {
              v = r > 23.0 ? 350 : 160;
            }
          }
        }
        if (norm(p - Vec3{30.0, -5.0, 0.0}) <= 5.0) {
          v = 300;
          l.mask->voxels().at(i, j, k) = 1;
        }
        l.image->at(i, j, k) = v;
      }
    }
  }
  return l;
}

}  // namespace idv::test
