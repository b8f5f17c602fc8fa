#include "ThoraxAnatomy.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace idv::phantoms::thorax {

namespace {

// Body cross-section (semi-axes in x = left-right, y = anterior-posterior, mm).
constexpr double kBodyA = 160.0;
constexpr double kBodyB = 115.0;
constexpr double kFatA = 145.0;
constexpr double kFatB = 103.0;
constexpr double kCavityA = 133.0;
constexpr double kCavityB = 93.0;
// Lungs: axial ellipses, vertical extent from zc + kLungBase over kLungHeight mm.
constexpr double kLungCx = 72.0;
constexpr double kLungCy = 8.0;
constexpr double kLungA = 58.0;
constexpr double kLungB = 82.0;
constexpr double kLungBase = -130.0;
constexpr double kLungHeight = 255.0;

bool insideEllipse(double x, double y, double a, double b) {
  return (x / a) * (x / a) + (y / b) * (y / b) <= 1.0;
}

/// Rotates v about unit axis k by angle (Rodrigues).
Vec3 rotate(const Vec3& v, const Vec3& k, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return c * v + s * cross(k, v) + (dot(k, v) * (1.0 - c)) * k;
}

Vec3 perpendicular(const Vec3& d, Rng& rng) {
  for (;;) {
    const Vec3 r = rng.direction();
    const Vec3 p = cross(d, r);
    if (norm(p) > 0.1) {
      return normalized(p);
    }
  }
}

}  // namespace

double materialHu(MaterialId m) {
  switch (m) {
    case kAir:
      return -1000.0;
    case kFat:
      return -100.0;
    case kMuscle:
      return 45.0;
    case kSoft:
      return 35.0;
    case kLung:
      return -850.0;
    case kHeart:
    case kBlood:
      return 40.0;
    case kCortical:
      return 700.0;
    case kCancellous:
      return 220.0;
    case kSternum:
      return 400.0;
    case kAirwayWall:
      return 10.0;
    case kAirwayLumen:
      return -1000.0;
    case kVessel:
      return 40.0;
    case kCanal:
      return 15.0;
    default:
      return 0.0;
  }
}

Anatomy::Anatomy(double zc, Rng& rng) : zc_(zc) {
  // Heart and great vessels (painted over the lungs: the cardiac notch).
  heart_ = Shape::ellipsoid({22.0, -28.0, zc - 50.0}, {62.0, 50.0, 58.0}, kHeart);
  shapes_.push_back(heart_);
  shapes_.push_back(
      Shape::capsule({24.0, 52.0, zc - 140.0}, {24.0, 52.0, zc + 55.0}, 12.0, 12.0, kBlood));
  shapes_.push_back(
      Shape::capsule({24.0, 52.0, zc + 55.0}, {2.0, 0.0, zc + 72.0}, 12.0, 13.0, kBlood));
  shapes_.push_back(
      Shape::capsule({2.0, 0.0, zc + 72.0}, {8.0, -22.0, zc - 5.0}, 13.0, 14.0, kBlood));
  // Spine: vertebral column (cortical shell, cancellous core) and the spinal canal.
  shapes_.push_back(
      Shape::capsule({0.0, 78.0, zc - 170.0}, {0.0, 78.0, zc + 170.0}, 16.0, 16.0, kCortical));
  shapes_.push_back(
      Shape::capsule({0.0, 78.0, zc - 170.0}, {0.0, 78.0, zc + 170.0}, 13.5, 13.5, kCancellous));
  shapes_.push_back(
      Shape::capsule({0.0, 101.0, zc - 170.0}, {0.0, 101.0, zc + 170.0}, 6.5, 6.5, kCanal));
  shapes_.push_back(Shape::box({-14.0, -101.0, zc - 70.0}, {14.0, -91.0, zc + 85.0}, kSternum));
  buildRibs();
  shapes_.insert(shapes_.end(), ribs_.begin(), ribs_.end());
  buildAirways(rng);
  shapes_.insert(shapes_.end(), airwayWalls_.begin(), airwayWalls_.end());
  shapes_.insert(shapes_.end(), airwayLumens_.begin(), airwayLumens_.end());
  buildVesselTree(-1, rng);
  buildVesselTree(+1, rng);
  shapes_.insert(shapes_.end(), vessels_.begin(), vessels_.end());
}

bool Anatomy::inLungShape(const Vec3& p, int side) const {
  const double t = (p[2] - zc_ - kLungBase) / kLungHeight;
  if (t < 0.0 || t > 1.0) {
    return false;
  }
  const double scale =
      t <= 0.55 ? 1.0 : std::sqrt(std::max(0.0, 1.0 - std::pow((t - 0.55) / 0.45, 2.0)));
  if (scale <= 0.02) {
    return false;
  }
  const double cx = side * kLungCx * (1.0 - 0.2 * (1.0 - scale));
  const double u = (p[0] - cx) / (kLungA * scale);
  const double v = (p[1] - kLungCy) / (kLungB * scale);
  const double rr = u * u + v * v;
  if (rr > 1.0) {
    return false;
  }
  // Domed diaphragm: higher under the middle of the lung, the right dome above the left.
  const double dome = (side < 0 ? 48.0 : 38.0) * (1.0 - rr);
  if (t * kLungHeight < dome) {
    return false;
  }
  // The lungs fill the thoracic cavity, 2 mm inside its wall.
  return insideEllipse(p[0], p[1], kCavityA - 2.0, kCavityB - 2.0);
}

bool Anatomy::inLung(const Vec3& p, int side, double margin) const {
  if (!inLungShape(p, side) || heart_.contains(p)) {
    return false;
  }
  if (margin <= 0.0) {
    return true;
  }
  static const Vec3 dirs[] = {{1, 0, 0},      {-1, 0, 0},     {0, 1, 0},     {0, -1, 0},
                              {0, 0, 1},      {0, 0, -1},     {0.7, 0.7, 0}, {-0.7, 0.7, 0},
                              {0.7, -0.7, 0}, {-0.7, -0.7, 0}};
  for (const Vec3& d : dirs) {
    const Vec3 q = p + margin * d;
    if (!inLungShape(q, side) || heart_.contains(q)) {
      return false;
    }
  }
  return true;
}

int Anatomy::lungSide(const Vec3& p) const {
  if (heart_.contains(p)) {
    return 0;
  }
  if (inLungShape(p, -1)) {
    return -1;
  }
  if (inLungShape(p, +1)) {
    return +1;
  }
  return 0;
}

MaterialId Anatomy::background(const Vec3& p) const {
  const double x = p[0];
  const double y = p[1];
  if (!insideEllipse(x, y, kBodyA, kBodyB)) {
    return kAir;
  }
  if (!insideEllipse(x, y, kFatA, kFatB)) {
    return kFat;
  }
  if (!insideEllipse(x, y, kCavityA, kCavityB)) {
    return kMuscle;
  }
  if (inLungShape(p, x < 0.0 ? -1 : +1)) {
    return kLung;
  }
  return kSoft;
}

Vec3 Anatomy::randomLungPoint(int side, Rng& rng, double tLo, double tHi) const {
  for (;;) {
    const Vec3 p{side * kLungCx + rng.uniform(-kLungA, kLungA),
                 kLungCy + rng.uniform(-kLungB, kLungB),
                 zc_ + kLungBase + kLungHeight * rng.uniform(tLo, tHi)};
    if (inLung(p, side)) {
      return p;
    }
  }
}

void Anatomy::buildRibs() {
  // Eleven pairs in the chest wall between the cavity and the fat, sloping down anteriorly.
  const double a = 0.5 * (kCavityA + kFatA) + 0.5;
  const double b = 0.5 * (kCavityB + kFatB) + 0.5;
  for (int n = 0; n < 11; ++n) {
    const double zPost = zc_ + 112.0 - 22.0 * n;
    const double phiEnd = n < 8 ? -0.35 * std::numbers::pi : -0.05 * std::numbers::pi;
    for (int side : {-1, +1}) {
      constexpr int kSegments = 14;
      const double phi0 = 0.42 * std::numbers::pi;
      Vec3 prev{};
      for (int s = 0; s <= kSegments; ++s) {
        const double f = static_cast<double>(s) / kSegments;
        const double phi = phi0 + f * (phiEnd - phi0);
        const Vec3 q{side * a * std::cos(phi), b * std::sin(phi), zPost - 38.0 * f};
        if (s > 0) {
          ribs_.push_back(Shape::capsule(prev, q, 4.5, 4.5, kCortical));
        }
        prev = q;
      }
    }
  }
}

void Anatomy::growBranch(const Vec3& a, Vec3 dir, double length, double radius, int depth,
                         int maxDepth, int side, double taper, std::vector<Shape>& out,
                         MaterialId m, Rng& rng) {
  Vec3 b = a + length * dir;
  if (depth > 0) {
    bool placed = inLung(b, side, radius + 1.0);
    for (int attempt = 0; attempt < 4 && !placed; ++attempt) {
      const Vec3 target = randomLungPoint(side, rng);
      dir = normalized(dir + 1.5 * normalized(target - a));
      length *= 0.8;
      b = a + length * dir;
      placed = inLung(b, side, radius + 1.0);
    }
    if (!placed) {
      return;
    }
  }
  const double rEnd = radius * taper;
  out.push_back(Shape::capsule(a, b, radius, rEnd, m));
  if (depth >= maxDepth || rEnd < 0.75) {
    return;
  }
  for (int c = 0; c < 2; ++c) {
    const double angle = rng.uniform(0.35, 0.75);
    Vec3 childDir = rotate(dir, perpendicular(dir, rng), c == 0 ? angle : -angle);
    const Vec3 target = randomLungPoint(side, rng);
    childDir = normalized(childDir + 0.6 * normalized(target - b));
    growBranch(b, childDir, length * rng.uniform(0.72, 0.9), rEnd * (c == 0 ? 0.82 : 0.7),
               depth + 1, maxDepth, side, taper, out, m, rng);
  }
}

void Anatomy::buildVesselTree(int side, Rng& rng) {
  // Pulmonary arteries/veins from the hilum, branching towards random points of the lung.
  const Vec3 hilum{side * 26.0, 4.0, zc_ + 8.0};
  for (int root = 0; root < 3; ++root) {
    const Vec3 target = randomLungPoint(side, rng, 0.15 + 0.25 * root, 0.35 + 0.25 * root);
    const Vec3 dir = normalized(target - hilum);
    growBranch(hilum, dir, 34.0, 6.0 - root * 0.8, 0, 9, side, 0.88, vessels_, kVessel, rng);
  }
}

void Anatomy::buildAirways(Rng& rng) {
  std::vector<Shape> lumens;
  const Vec3 top{0.0, -12.0, zc_ + 175.0};
  const Vec3 carina{0.0, -4.0, zc_ + 40.0};
  lumens.push_back(Shape::capsule(top, carina, 9.0, 8.5, kAirwayLumen));
  for (int side : {-1, +1}) {
    const Vec3 mainEnd{side * 42.0, 2.0, zc_ + (side < 0 ? 25.0 : 18.0)};
    lumens.push_back(Shape::capsule(carina, mainEnd, 6.5, 6.0, kAirwayLumen));
    std::vector<Shape> branches;
    for (int lobe = 0; lobe < 2; ++lobe) {
      const Vec3 target = randomLungPoint(side, rng, 0.2 + 0.35 * lobe, 0.45 + 0.35 * lobe);
      growBranch(mainEnd, normalized(target - mainEnd), 26.0, 4.8, 1, 4, side, 0.9, branches,
                 kAirwayLumen, rng);
    }
    lumens.insert(lumens.end(), branches.begin(), branches.end());
  }
  for (const Shape& l : lumens) {
    const double wall = std::max(0.8, 0.25 * l.ra);
    airwayWalls_.push_back(Shape::capsule(l.a, l.b, l.ra + wall, l.rb + wall, kAirwayWall));
  }
  airwayLumens_ = std::move(lumens);
}

}  // namespace idv::phantoms::thorax
