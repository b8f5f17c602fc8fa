#include "idv/phantoms/AnalyticScenes.h"

#include <array>

#include <algorithm>
#include <cmath>

#include "idv/core/Errors.h"
#include "idv/phantoms/Effects.h"
#include "idv/phantoms/Shapes.h"

namespace idv::phantoms {

namespace {

AnalyticScene build(int size, const std::vector<Shape>& shapes,
                    const std::vector<std::pair<std::int16_t, std::uint16_t>>& table,
                    const std::vector<LabelInfo>& labels) {
  if (size < 16 || size > 1024) {
    throw InputError("analytic scene size must be 16..1024");
  }
  const double s = 128.0 / size;
  const Geometry g = phantomGrid({size, size, size}, {s, s, s}, 0.0);
  const Volume<MaterialId> classes = rasterize(
      g,
      [](std::int64_t, std::span<MaterialId> slice, const Geometry&) {
        std::fill(slice.begin(), slice.end(), MaterialId{0});
      },
      shapes);
  std::array<std::int16_t, 256> values{};
  std::array<std::uint16_t, 256> ids{};
  for (std::size_t m = 0; m < table.size(); ++m) {
    values[m] = table[m].first;
    ids[m] = table[m].second;
  }
  AnalyticScene out;
  // Partial-volume edges (a 1.5-voxel point-spread function), as a scanner would give: a
  // binary voxel staircase would show as terraces in shaded renderings.
  std::array<float, 256> fvalues{};
  std::transform(values.begin(), values.end(), fvalues.begin(),
                 [](std::int16_t v) { return static_cast<float>(v); });
  FloatVolume smooth = mapClasses<float>(classes, fvalues);
  applyGaussianBlur(smooth, 1.5 * s);
  out.values = CtVolume(g);
  std::transform(smooth.voxels().begin(), smooth.voxels().end(), out.values.voxels().begin(),
                 [](float v) { return static_cast<std::int16_t>(std::lround(v)); });
  out.labels = LabelVolume(g);
  out.labels.voxels() = mapClasses<std::uint16_t>(classes, ids);
  for (const auto& l : labels) {
    out.labels.setLabel(l);
  }
  return out;
}

}  // namespace

AnalyticScene makeNestedSpheres(int size) {
  return build(size,
               {Shape::sphere({0, 0, 0}, 55.0, 1), Shape::sphere({0, 0, 0}, 50.0, 0),
                Shape::sphere({0, 0, 0}, 38.0, 2), Shape::sphere({0, 0, 0}, 33.0, 0),
                Shape::box({-14, -14, -14}, {14, 14, 14}, 3)},
               {{0, 0}, {100, 1}, {200, 2}, {300, 3}},
               {{1, "outer sphere", {230, 230, 230}},
                {2, "inner sphere", {120, 160, 255}},
                {3, "cube", {255, 60, 40}}});
}

AnalyticScene makeBodyOrgan(int size) {
  return build(size,
               {Shape::ellipsoid({0, 0, 0}, {58, 42, 58}, 1),
                Shape::ellipsoid({12, -6, 4}, {18, 14, 22}, 2)},
               {{0, 0}, {100, 1}, {250, 2}},
               {{1, "body", {240, 200, 170}}, {2, "organ", {200, 40, 40}}});
}

}  // namespace idv::phantoms
