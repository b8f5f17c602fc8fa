// Private to importance/: what a scene prepares once and every frame reads while only the
// camera moves -- the object map, value views, transfer-function tables, the brick, macro-cell
// and cell grids, gradient caches and thinning ranks. Positions are continuous voxel indices.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "GradientBricks.h"
#include "IndexRay.h"
#include "VolumeView.h"
#include "idv/core/Volume.h"
#include "idv/importance/RenderPlan.h"
#include "idv/importance/Scene.h"
#include "idv/importance/TransferFunction.h"

namespace idv::importance::detail {

inline constexpr int kMacro = 4;  ///< bricks per macro cell edge (coverage rays)

/// Bits of PreparedScene::brickFlags.
enum BrickFlag : std::uint8_t {
  kBrickEmpty = 1,     ///< no object in the brick is visible for the values there
  kBrickFocus = 2,     ///< it holds a visible focus object
  kBrickInterior = 4,  ///< every sample's trilinear cell lies inside the grid
};

/// An object's summation (Style::Summation): value -> [0, 1] and the length that normalises
/// the integral.
struct SummationMap {
  float lo = 0.0f;
  float inv_range = 1.0f;   ///< 1 / (hi - lo)
  float inv_length = 1.0f;  ///< 1 / mm
};

struct PreparedScene {
  Volume<std::uint8_t> objects;  // 0 = none, else object index + 1
  std::vector<VolumeView> views;
  std::vector<TfTable> tables;
  std::vector<float> importance;
  std::vector<SummationMap> summation;  // per object
  std::vector<bool> focus;
  std::int64_t bx = 0, by = 0, bz = 0;
  std::vector<std::uint8_t> brickFlags;  // BrickFlag bits
  std::int64_t cx = 0, cy = 0, cz = 0;
  std::vector<std::uint8_t> cellEmpty;      // per 4^3 cell block (voxels 4B..4B+4): transparent
  std::vector<std::uint64_t> brickVisible;  // objects (first 64) with non-zero opacity in the brick
  std::int64_t mx = 0, my = 0, mz = 0;      // macro cells of kMacro^3 bricks
  std::vector<std::uint64_t> macroVisible;  // OR of their bricks' visible objects
  std::vector<std::uint8_t> macroFocus;     // 1 when one of their bricks holds a visible focus
  std::uint64_t allVisible = 0;             // objects visible in some brick
  // Per object (first 64): the box of the bricks it is visible in, as continuous voxel
  // indices (a brick b spans 8b - 0.5 .. 8b + 7.5); empty (lo > hi) when it is visible nowhere.
  // A ray that misses an object's box cannot meet the object.
  struct ObjectBox {
    static constexpr float kNone = std::numeric_limits<float>::infinity();
    float lo[3] = {kNone, kNone, kNone};
    float hi[3] = {-kNone, -kNone, -kNone};
  };
  std::vector<ObjectBox> objectBoxes;
  std::vector<std::uint8_t> brickObject;  // object index + 1 when one object owns the whole brick,
                                          // 0 when none does, 255 when objects mix
  std::vector<float> brickTopImportance;  // the most important object visible in the brick
                                          // (-1 when none): a cut of higher importance leaps it
  float step = 0.5f;
  std::vector<Volume<std::uint8_t>> thinningRank;  // per object (empty unless it thins)
  Mat3 gradientToLps = identity3();                // D * diag(1/s)
  // Per volume: central differences cached brick by brick (null unless something is shaded
  // or uses contours with central differences).
  std::vector<detail::VolumeGradients> gradients;
  float gradientScale = 1.0f;  // normalises |grad| for Eq. 3.4

  [[nodiscard]] std::size_t brickIndex(float x, float y, float z) const {
    const auto i =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((x + 0.5f) / kBrick), 0, bx - 1);
    const auto j =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((y + 0.5f) / kBrick), 0, by - 1);
    const auto k =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((z + 0.5f) / kBrick), 0, bz - 1);
    return static_cast<std::size_t>(i + bx * (j + by * k));
  }
  /// The nearest voxel index along an axis of n voxels, clamped to the grid: floor(x + 0.5)
  /// (std::lround, a library call, was 7% of a frame in the sample loop).
  static std::int64_t nearest(float x, std::int64_t n) {
    const float f = x + 0.5f;
    if (!(f >= 0.0f)) {
      return 0;  // below the grid, or NaN
    }
    const float top = static_cast<float>(n - 1);
    return f >= top ? n - 1 : static_cast<std::int64_t>(f);
  }
  [[nodiscard]] int objectAt(float x, float y, float z) const {
    const Size3& n = objects.size();
    return static_cast<int>(objects.at(nearest(x, n.x), nearest(y, n.y), nearest(z, n.z))) - 1;
  }
};

/// The transfer function with its opacity multiplied by `scale` (clamped to 1).
TransferFunction scaledOpacity(const TransferFunction& tf, double scale);

/// Prepares `scene` for `plan`: value views, tables, object map, grids, gradient caches (when
/// the plan needs gradients: those of `reuse` that hold a volume of the scene, else new ones)
/// and thinning ranks.
std::unique_ptr<PreparedScene> prepareScene(const Scene& scene, const RenderPlan& plan,
                                            const std::vector<VolumeGradients>& reuse = {});

}  // namespace idv::importance::detail
