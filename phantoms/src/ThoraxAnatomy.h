// Private: the analytic chest model behind ThoraxPhantom (LPS mm, relative to the scan centre).
#pragma once

#include <vector>

#include "idv/phantoms/Rng.h"
#include "idv/phantoms/Shapes.h"

namespace idv::phantoms::thorax {

enum Material : MaterialId {
  kAir = 0,
  kFat,
  kMuscle,
  kSoft,
  kLung,
  kHeart,
  kBlood,
  kCortical,
  kCancellous,
  kSternum,
  kAirwayWall,
  kAirwayLumen,
  kVessel,
  kCanal,
  kFirstNodule = 16,
};

/// HU of the anatomical materials (index = Material).
double materialHu(MaterialId m);

/// The chest, centred at (0, 0, zc) in LPS mm.
class Anatomy {
 public:
  Anatomy(double zc, Rng& rng);

  /// Background class of a point: air, fat, muscle, soft tissue or lung.
  [[nodiscard]] MaterialId background(const Vec3& p) const;
  /// Inside lung `side` (-1 right, +1 left) with at least `margin` mm to its boundary along
  /// the axial directions sampled (cheap, conservative).
  [[nodiscard]] bool inLung(const Vec3& p, int side, double margin = 0.0) const;
  /// -1, +1 for the lung p lies in, 0 outside both.
  [[nodiscard]] int lungSide(const Vec3& p) const;
  /// A uniformly random point inside lung `side`.
  Vec3 randomLungPoint(int side, Rng& rng, double tLo = 0.05, double tHi = 0.9) const;

  /// Shapes in painting order: heart, aorta, spine, sternum, ribs, airway walls, lumens, vessels.
  [[nodiscard]] const std::vector<Shape>& shapes() const { return shapes_; }
  [[nodiscard]] const std::vector<Shape>& vessels() const { return vessels_; }
  [[nodiscard]] const std::vector<Shape>& airways() const { return airwayWalls_; }
  [[nodiscard]] const std::vector<Shape>& ribs() const { return ribs_; }
  [[nodiscard]] const Shape& heart() const { return heart_; }
  [[nodiscard]] double zc() const { return zc_; }

 private:
  bool inLungShape(const Vec3& p, int side) const;
  void buildVesselTree(int side, Rng& rng);
  void growBranch(const Vec3& a, Vec3 dir, double length, double radius, int depth, int maxDepth,
                  int side, double taper, std::vector<Shape>& out, MaterialId m, Rng& rng);
  void buildAirways(Rng& rng);
  void buildRibs();

  double zc_;
  Shape heart_;
  std::vector<Shape> shapes_;
  std::vector<Shape> vessels_;
  std::vector<Shape> airwayWalls_;
  std::vector<Shape> airwayLumens_;
  std::vector<Shape> ribs_;
};

}  // namespace idv::phantoms::thorax
