#include "idv/phantoms/Shapes.h"

#include <algorithm>
#include <cmath>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"

namespace idv::phantoms {

bool Shape::contains(const Vec3& p) const {
  switch (kind) {
    case Kind::Sphere: {
      const Vec3 d = p - a;
      return dot(d, d) <= ra * ra;
    }
    case Kind::Capsule: {
      const Vec3 ab = b - a;
      const double len2 = dot(ab, ab);
      const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
      const Vec3 q = a + t * ab;
      const double r = ra + t * (rb - ra);
      const Vec3 d = p - q;
      return dot(d, d) <= r * r;
    }
    case Kind::Ellipsoid: {
      const double x = (p[0] - a[0]) / b[0];
      const double y = (p[1] - a[1]) / b[1];
      const double z = (p[2] - a[2]) / b[2];
      return x * x + y * y + z * z <= 1.0;
    }
    case Kind::Box:
      return p[0] >= a[0] && p[0] <= b[0] && p[1] >= a[1] && p[1] <= b[1] && p[2] >= a[2] &&
             p[2] <= b[2];
  }
  return false;
}

void Shape::bounds(Vec3& lo, Vec3& hi) const {
  switch (kind) {
    case Kind::Sphere:
      lo = a - Vec3{ra, ra, ra};
      hi = a + Vec3{ra, ra, ra};
      return;
    case Kind::Capsule: {
      const double r = std::max(ra, rb);
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(a[i], b[i]) - r;
        hi[i] = std::max(a[i], b[i]) + r;
      }
      return;
    }
    case Kind::Ellipsoid:
      lo = a - b;
      hi = a + b;
      return;
    case Kind::Box:
      lo = a;
      hi = b;
      return;
  }
}

double Shape::distance(const Vec3& p) const {
  switch (kind) {
    case Kind::Sphere:
      return std::max(0.0, norm(p - a) - ra);
    case Kind::Capsule: {
      const Vec3 ab = b - a;
      const double len2 = dot(ab, ab);
      const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
      return std::max(0.0, norm(p - (a + t * ab)) - (ra + t * (rb - ra)));
    }
    case Kind::Ellipsoid: {
      // Conservative: distance to the bounding sphere of the smallest semi-axis scale.
      const double x = (p[0] - a[0]) / b[0];
      const double y = (p[1] - a[1]) / b[1];
      const double z = (p[2] - a[2]) / b[2];
      const double s = std::sqrt(x * x + y * y + z * z);
      const double minAxis = std::min({b[0], b[1], b[2]});
      return std::max(0.0, (s - 1.0) * minAxis);
    }
    case Kind::Box: {
      double d2 = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double e = std::max({a[i] - p[i], 0.0, p[i] - b[i]});
        d2 += e * e;
      }
      return std::sqrt(d2);
    }
  }
  return 0.0;
}

namespace {

void requireAxial(const Geometry& g) {
  const Mat3& d = g.direction();
  for (int i = 0; i < 9; ++i) {
    if (std::abs(d[i] - identity3()[i]) > 1e-9) {
      throw GeometryError("phantom grids must be axial (identity direction)");
    }
  }
}

void paint(Volume<MaterialId>& classes, const BackgroundFn* background,
           std::span<const Shape> shapes) {
  const Geometry& g = classes.geometry();
  requireAxial(g);
  const Size3 n = g.size();
  const Vec3 s = g.spacing();
  const Vec3 o = g.origin();

  struct Bounds {
    Vec3 lo, hi;
  };
  std::vector<Bounds> bounds(shapes.size());
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    shapes[i].bounds(bounds[i].lo, bounds[i].hi);
  }
  auto indexRange = [](double lo, double hi, double origin, double spacing, std::int64_t count,
                       std::int64_t& first, std::int64_t& last) {
    first =
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((lo - origin) / spacing)));
    last = std::min<std::int64_t>(count - 1,
                                  static_cast<std::int64_t>(std::floor((hi - origin) / spacing)));
  };

  parallelFor(std::int64_t{0}, n.z, [&](std::int64_t k) {
    auto slice = classes.slice(k);
    if (background != nullptr) {
      (*background)(k, slice, g);
    }
    const double z = o[2] + static_cast<double>(k) * s[2];
    for (std::size_t si = 0; si < shapes.size(); ++si) {
      const Bounds& bb = bounds[si];
      if (z < bb.lo[2] || z > bb.hi[2]) {
        continue;
      }
      std::int64_t i0 = 0;
      std::int64_t i1 = 0;
      std::int64_t j0 = 0;
      std::int64_t j1 = 0;
      indexRange(bb.lo[0], bb.hi[0], o[0], s[0], n.x, i0, i1);
      indexRange(bb.lo[1], bb.hi[1], o[1], s[1], n.y, j0, j1);
      const Shape& shape = shapes[si];
      for (std::int64_t j = j0; j <= j1; ++j) {
        const double y = o[1] + static_cast<double>(j) * s[1];
        for (std::int64_t i = i0; i <= i1; ++i) {
          const Vec3 p{o[0] + static_cast<double>(i) * s[0], y, z};
          if (shape.contains(p)) {
            slice[static_cast<std::size_t>(i + n.x * j)] = shape.material;
          }
        }
      }
    }
  });
}

}  // namespace

Volume<MaterialId> rasterize(const Geometry& g, const BackgroundFn& background,
                             std::span<const Shape> shapes) {
  Volume<MaterialId> classes(g, 0);
  paint(classes, &background, shapes);
  return classes;
}

void paintShapes(Volume<MaterialId>& classes, std::span<const Shape> shapes) {
  paint(classes, nullptr, shapes);
}

Geometry phantomGrid(Size3 size, Vec3 spacing_mm, double centre_z) {
  const double z0 = centre_z - 0.5 * static_cast<double>(size.z - 1) * spacing_mm[2];
  return Geometry::axialCentered(size, spacing_mm, z0);
}

void appendLesionShapes(std::vector<Shape>& out, const std::string& shape, const Vec3& centre,
                        double r, MaterialId material, Rng& rng) {
  if (shape == "lobulated") {
    out.push_back(Shape::sphere(centre, 0.85 * r, material));
    for (int lobe = 0; lobe < 5; ++lobe) {
      out.push_back(Shape::sphere(centre + (0.6 * r) * rng.direction(), 0.45 * r, material));
    }
  } else {
    out.push_back(Shape::sphere(centre, r, material));
  }
}

std::vector<Vec3> spherePoints(int n) {
  std::vector<Vec3> pts;
  pts.reserve(static_cast<std::size_t>(n));
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    pts.push_back({r * std::cos(phi), r * std::sin(phi), z});
  }
  return pts;
}

template <typename T>
Volume<T> mapClasses(const Volume<MaterialId>& classes, std::span<const T> table) {
  Volume<T> out(classes.geometry());
  const auto in = classes.voxels();
  auto dst = out.voxels();
  parallelForChunks(std::size_t{0}, in.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      dst[v] = table[in[v]];
    }
  });
  return out;
}

template Volume<std::int16_t> mapClasses(const Volume<MaterialId>&, std::span<const std::int16_t>);
template Volume<std::uint16_t> mapClasses(const Volume<MaterialId>&,
                                          std::span<const std::uint16_t>);
template Volume<float> mapClasses(const Volume<MaterialId>&, std::span<const float>);

}  // namespace idv::phantoms
