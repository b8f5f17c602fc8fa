// The phantom rasterizer: a phantom is a per-slice background model plus an ordered list of
// shapes (spheres, tapered capsules, ellipsoids, boxes in LPS mm), each painting one material
// class over what came before. The result is a class volume (uint8); phantoms map classes to
// values (HU, MR units) and labels through tables, so a spec without effects yields exactly
// piecewise-constant values. Voxels are painted when their centre lies inside a shape.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "idv/core/Volume.h"
#include "idv/phantoms/Rng.h"

namespace idv::phantoms {

using MaterialId = std::uint8_t;

struct Shape {
  enum class Kind { Sphere, Capsule, Ellipsoid, Box };
  Kind kind = Kind::Sphere;
  Vec3 a{};         ///< sphere/ellipsoid centre, capsule start, box min corner (LPS mm)
  Vec3 b{};         ///< capsule end, ellipsoid semi-axes, box max corner
  double ra = 0.0;  ///< sphere radius, capsule radius at a
  double rb = 0.0;  ///< capsule radius at b
  MaterialId material = 0;

  static Shape sphere(Vec3 c, double r, MaterialId m) { return {Kind::Sphere, c, {}, r, r, m}; }
  static Shape capsule(Vec3 a, Vec3 b, double ra, double rb, MaterialId m) {
    return {Kind::Capsule, a, b, ra, rb, m};
  }
  static Shape ellipsoid(Vec3 c, Vec3 semi, MaterialId m) {
    return {Kind::Ellipsoid, c, semi, 0.0, 0.0, m};
  }
  static Shape box(Vec3 lo, Vec3 hi, MaterialId m) { return {Kind::Box, lo, hi, 0.0, 0.0, m}; }

  [[nodiscard]] bool contains(const Vec3& p) const;
  /// Axis-aligned bounds in LPS mm.
  void bounds(Vec3& lo, Vec3& hi) const;
  /// Distance from p to the shape's surface region (0 inside), for placement checks.
  [[nodiscard]] double distance(const Vec3& p) const;
};

/// Writes the background classes of slice k (nx * ny values, x fastest) at LPS z = z_mm.
using BackgroundFn =
    std::function<void(std::int64_t k, std::span<MaterialId> slice, const Geometry& g)>;

/// Rasterizes background and shapes (in order) onto an axial grid (direction = identity),
/// slices in parallel. Throws GeometryError for a non-axial grid.
Volume<MaterialId> rasterize(const Geometry& g, const BackgroundFn& background,
                             std::span<const Shape> shapes);

/// Paints shapes (in order) over an existing class volume (axial grid), slices in parallel.
void paintShapes(Volume<MaterialId>& classes, std::span<const Shape> shapes);

/// An axial phantom grid (identity direction) centred on x = y = 0 and on z = centre_z (mm).
Geometry phantomGrid(Size3 size, Vec3 spacing_mm, double centre_z);

/// A lesion of nominal radius r: one sphere, or for "lobulated" a main sphere of 0.85 r with
/// five lobes of 0.45 r centred 0.6 r out in random directions (extent about 1.05 r).
void appendLesionShapes(std::vector<Shape>& out, const std::string& shape, const Vec3& centre,
                        double r, MaterialId material, Rng& rng);

/// n points spread evenly over the unit sphere (Fibonacci lattice), for placement checks.
std::vector<Vec3> spherePoints(int n);

/// Maps classes through a table (one entry per class).
template <typename T>
Volume<T> mapClasses(const Volume<MaterialId>& classes, std::span<const T> table);

}  // namespace idv::phantoms
