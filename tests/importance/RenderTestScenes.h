// Small scenes built in code for the renderer tests (1 mm voxels, LPS mm).
#pragma once

#include <cmath>
#include <functional>
#include <memory>

#include "idv/importance/Scene.h"

namespace idv::importance::test {

/// A float volume of n^3 voxels at `spacing`, centred on the origin, filled by f(lps).
inline std::shared_ptr<Volume<float>> field(int nx, int ny, int nz, double spacing,
                                            const std::function<float(const Vec3&)>& f) {
  const Geometry g =
      Geometry::axialCentered({nx, ny, nz}, {spacing, spacing, spacing}, -0.5 * (nz - 1) * spacing);
  auto v = std::make_shared<Volume<float>>(g);
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        v->at(i, j, k) = f(g.indexToLps(Index3{i, j, k}));
  return v;
}

/// Fraction of a voxel (side h, centre c) inside a sphere, by 4^3 supersampling.
inline float sphereCoverage(const Vec3& c, double h, const Vec3& centre, double r) {
  int in = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int d = 0; d < 4; ++d) {
        const Vec3 p{c[0] + h * ((a + 0.5) / 4 - 0.5), c[1] + h * ((b + 0.5) / 4 - 0.5),
                     c[2] + h * ((d + 0.5) / 4 - 0.5)};
        in += norm(p - centre) <= r ? 1 : 0;
      }
  return static_cast<float>(in) / 64.0f;
}

/// Orthographic camera looking along +y (from anterior) at the origin.
inline Camera orthoFront(int size, double halfHeight) {
  Camera c;
  c.position = {0, -300, 0};
  c.focal_point = {0, 0, 0};
  c.view_up = {0, 0, 1};
  c.parallel = true;
  c.parallel_scale_mm = halfHeight;
  c.width = c.height = size;
  return c;
}

/// Opacity per mm for values >= threshold, 0 below (sharp).
inline TransferFunction step(double threshold, double r, double g, double b, double opacity) {
  return TransferFunction(
      {{threshold - 1, r, g, b, 0.0}, {threshold + 1, r, g, b, opacity}, {1e6, r, g, b, opacity}},
      1.0);
}

inline SceneObject object(const std::string& name, ObjectSource src, double importance,
                          TransferFunction tf) {
  SceneObject o;
  o.name = name;
  o.source = src;
  o.importance = importance;
  o.tf = std::move(tf);
  return o;
}

inline ObjectSource sphere(Vec3 c, double r) {
  ObjectSource s;
  s.kind = ObjectSource::Kind::Sphere;
  s.a = c;
  s.radius_mm = r;
  return s;
}

inline ObjectSource everything() {
  return ObjectSource{};
}

}  // namespace idv::importance::test
