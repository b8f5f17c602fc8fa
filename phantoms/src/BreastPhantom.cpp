#include "idv/phantoms/BreastPhantom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"
#include "idv/phantoms/Rng.h"
#include "idv/phantoms/Shapes.h"

namespace idv::phantoms {

namespace {

enum Material : MaterialId {
  kAir = 0,
  kSkin,
  kFat,
  kFibroglandular,
  kMuscle,
  kLung,
  kHeart,
  kFirstTumour = 16,
};

constexpr double kChestWallY = 10.0;  // LPS y of the pectoral surface (breasts lie at y < it)
constexpr double kBreastCx = 85.0;
constexpr Vec3 kBreastSemi{70.0, 95.0, 62.0};
constexpr double kScanCentreZ = -120.0;
constexpr double kTumourBaseline = 300.0;  // pre-contrast signal of tumour tissue

/// Smooth value noise in [0, 1] from a hashed lattice (deterministic per seed).
class ValueNoise {
 public:
  explicit ValueNoise(std::uint64_t seed) : seed_(seed) {}
  [[nodiscard]] double operator()(const Vec3& p) const {
    const double fx = std::floor(p[0]);
    const double fy = std::floor(p[1]);
    const double fz = std::floor(p[2]);
    const auto ix = static_cast<std::int64_t>(fx);
    const auto iy = static_cast<std::int64_t>(fy);
    const auto iz = static_cast<std::int64_t>(fz);
    auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
    const double tx = smooth(p[0] - fx);
    const double ty = smooth(p[1] - fy);
    const double tz = smooth(p[2] - fz);
    double acc = 0.0;
    for (int c = 0; c < 8; ++c) {
      const int dx = c & 1;
      const int dy = (c >> 1) & 1;
      const int dz = (c >> 2) & 1;
      const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
      acc += w * lattice(ix + dx, iy + dy, iz + dz);
    }
    return acc;
  }

 private:
  [[nodiscard]] double lattice(std::int64_t x, std::int64_t y, std::int64_t z) const {
    std::uint64_t h = seed_ ^ (static_cast<std::uint64_t>(x) * 0x9e3779b97f4a7c15ull) ^
                      (static_cast<std::uint64_t>(y) * 0xc2b2ae3d27d4eb4full) ^
                      (static_cast<std::uint64_t>(z) * 0x165667b19e3779f9ull);
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    h ^= h >> 31;
    return static_cast<double>(h >> 11) * 0x1.0p-53;
  }
  std::uint64_t seed_;
};

constexpr double kNippleRadius = 5.0;
constexpr double kNippleLength = 6.0;  // in front of the breast's apex

/// The nipple's most anterior point (LPS mm) on breast `side`.
Vec3 nippleTip(int side, double zc) {
  return {side * kBreastCx, kChestWallY - kBreastSemi[1] - kNippleLength, zc};
}

/// Signed distance (mm, > 0 outside) to the torso: x in [-170, 170] and y in [kChestWallY - 4,
/// 150] with corners rounded by 40 mm.
double torsoDistance(const Vec3& p) {
  constexpr double r = 40.0;
  const double cx = 0.0;
  const double cy = 0.5 * (kChestWallY - 4.0 + 150.0);
  const double hx = 170.0 - r;
  const double hy = 0.5 * (150.0 - (kChestWallY - 4.0)) - r;
  const double qx = std::abs(p[0] - cx) - hx;
  const double qy = std::abs(p[1] - cy) - hy;
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  return outside + std::min(std::max(qx, qy), 0.0) - r;
}

/// Normalised ellipsoid radius of p in breast `side` (< 1 inside), or a large value behind
/// the chest wall.
double breastRadius(const Vec3& p, int side, double zc) {
  if (p[1] > kChestWallY) {
    return 1e9;
  }
  const double x = (p[0] - side * kBreastCx) / kBreastSemi[0];
  const double y = (p[1] - kChestWallY) / kBreastSemi[1];
  const double z = (p[2] - zc) / kBreastSemi[2];
  return std::sqrt(x * x + y * y + z * z);
}

/// Surface-to-surface distance (mm) from the union of `shapes` to point q.
double distanceTo(std::span<const Shape> shapes, const Vec3& q) {
  double d = 1e9;
  for (const Shape& s : shapes) {
    d = std::min(d, s.distance(q));
  }
  return d;
}

/// Distance (mm) from the union of `shapes` to breast `side`'s outer surface (the skin's
/// outside), over a 0.25-degree sampling of the half-ellipsoid in front of the chest wall.
double distanceToBreastSurface(std::span<const Shape> shapes, int side) {
  double d = 1e9;
  constexpr int kSteps = 720;
  for (int a = 0; a <= kSteps / 2; ++a) {
    const double theta = std::numbers::pi * a / kSteps;  // from -y (apex) to the base plane
    for (int b = 0; b < kSteps; ++b) {
      const double phi = 2.0 * std::numbers::pi * b / kSteps;
      const Vec3 q{side * kBreastCx + kBreastSemi[0] * std::sin(theta) * std::cos(phi),
                   kChestWallY - kBreastSemi[1] * std::cos(theta),
                   kScanCentreZ + kBreastSemi[2] * std::sin(theta) * std::sin(phi)};
      d = std::min(d, distanceTo(shapes, q));
    }
  }
  return d;
}

struct Tissue {
  double baseline = 0.0;
  KineticCurve curve;
};

class BreastModel {
 public:
  BreastModel(double zc, std::uint64_t seed) : zc_(zc), noise_(seed), noise2_(seed ^ 0xabcdefull) {}

  [[nodiscard]] MaterialId classify(const Vec3& p) const {
    for (int side : {-1, +1}) {
      const double rho = breastRadius(p, side, zc_);
      if (rho <= 1.0) {
        const double skin = 2.0 / kBreastSemi[0];
        if (rho > 1.0 - skin) {
          return kSkin;
        }
        const double n = 0.65 * noise_(0.07 * p) + 0.35 * noise2_(0.16 * p);
        // Fibroglandular tissue concentrates behind the nipple, away from the skin.
        return (n + 0.45 * (1.0 - rho) > 0.82) ? kFibroglandular : kFat;
      }
    }
    // A nipple at each breast's apex: a rounded cylinder of skin-like tissue.
    for (int side : {-1, +1}) {
      const Vec3 d = p - nippleTip(side, zc_);
      const double radial = std::hypot(d[0], d[2]);
      if (radial <= kNippleRadius && d[1] >= 0.0 && d[1] <= kNippleLength + 1.0 &&
          (d[1] >= kNippleRadius ||
           radial * radial + (kNippleRadius - d[1]) * (kNippleRadius - d[1]) <=
               kNippleRadius * kNippleRadius)) {
        return kSkin;
      }
    }
    // The torso: a rounded box whose flat front carries the breasts, skin and subcutaneous fat
    // around it, the pectoral muscle behind the breasts (their base lies on it), then the
    // thorax.
    const double t = torsoDistance(p);  // > 0 outside, mm
    if (t > 0.0) {
      return kAir;
    }
    if (t > -2.0) {
      return kSkin;
    }
    if (p[1] < kChestWallY) {
      return kFat;  // subcutaneous, between the skin and the pectoral surface
    }
    if (p[1] < kChestWallY + 14.0 && std::abs(p[0]) < 150.0) {
      return kMuscle;
    }
    if (t > -8.0) {
      return kFat;  // subcutaneous, around the sides and the back
    }
    const double hx = (p[0] - 15.0) / 55.0;
    const double hy = (p[1] - 62.0) / 40.0;
    const double hz = (p[2] - zc_) / 60.0;
    if (hx * hx + hy * hy + hz * hz < 1.0) {
      return kHeart;
    }
    return kLung;
  }

 private:
  double zc_;
  ValueNoise noise_;
  ValueNoise noise2_;
};

}  // namespace

BreastPhantom makeBreastDce(const BreastDceSpec& spec) {
  if (spec.phases < 1 || spec.phases > 64) {
    throw InputError("breast DCE phantom needs 1 to 64 phases, got " + std::to_string(spec.phases));
  }
  if (spec.tumours.size() > 100) {
    throw InputError("at most 100 tumours per breast phantom");
  }
  const Geometry g = phantomGrid(spec.size, spec.spacing_mm, kScanCentreZ);
  Rng rng(spec.seed);
  Rng tumourRng = rng.fork();
  Rng motionRng = rng.fork();
  const BreastModel model(kScanCentreZ, spec.seed);

  // Tumours: inside the breast, away from the skin and the chest wall.
  std::vector<Shape> shapes;
  BreastPhantom out;
  std::array<Tissue, 256> tissues{};
  tissues[kAir] = {0.0, {}};
  // Fat-suppressed T1 gradient echo, the usual breast DCE protocol: fat dark, glandular
  // tissue intermediate, enhancing lesions bright.
  tissues[kSkin] = {350.0, KineticCurve::typical(KineticType::Persistent, 0.05)};
  tissues[kFat] = {160.0, KineticCurve::typical(KineticType::Persistent, 0.02)};
  tissues[kFibroglandular] = {330.0, KineticCurve::typical(KineticType::Persistent, 0.12)};
  tissues[kMuscle] = {260.0, KineticCurve::typical(KineticType::Plateau, 0.15)};
  tissues[kLung] = {30.0, {}};
  tissues[kHeart] = {350.0, KineticCurve::typical(KineticType::Washout, 1.2)};
  std::vector<std::pair<Vec3, double>> placed;
  for (std::size_t n = 0; n < spec.tumours.size(); ++n) {
    const TumourRequest& req = spec.tumours[n];
    const double r = 0.5 * req.diameter_mm;
    Vec3 c{};
    bool ok = false;
    for (int attempt = 0; attempt < 2000 && !ok; ++attempt) {
      c = {req.side * kBreastCx + tumourRng.uniform(-0.5, 0.5) * kBreastSemi[0],
           kChestWallY - tumourRng.uniform(0.25, 0.7) * kBreastSemi[1],
           kScanCentreZ + tumourRng.uniform(-0.45, 0.45) * kBreastSemi[2]};
      const double rho = breastRadius(c, req.side, kScanCentreZ);
      const double margin = r / std::min({kBreastSemi[0], kBreastSemi[1], kBreastSemi[2]});
      ok = rho + margin < 0.85 && kChestWallY - c[1] > r + 8.0;
      for (const auto& [pc, pr] : placed) {
        ok = ok && norm(c - pc) > r + pr + 8.0;
      }
    }
    if (!ok) {
      throw InputError("cannot place a " + std::to_string(req.diameter_mm) +
                       " mm tumour inside the breast");
    }
    placed.emplace_back(c, r);
    const auto m = static_cast<MaterialId>(kFirstTumour + n);
    const std::size_t firstShape = shapes.size();
    appendLesionShapes(shapes, req.shape, c, r, m, tumourRng);
    const std::span<const Shape> own(shapes.data() + firstShape, shapes.size() - firstShape);
    KineticCurve curve = KineticCurve::typical(req.kinetics, req.enhancement);
    tissues[m] = {kTumourBaseline, curve};
    LesionTruth t;
    t.label = static_cast<std::uint16_t>(n + 1);
    t.name = std::string("T") + (n + 1 < 10 ? "0" : "") + std::to_string(n + 1);
    t.type = FindingType::Tumour;
    t.shape = req.shape;
    t.context = "breast";
    t.side = req.side > 0 ? BodySide::Left : BodySide::Right;
    t.center_lps = c;
    t.diameter_mm = req.diameter_mm;
    t.analytic_volume_mm3 = req.shape == "sphere" ? 4.0 / 3.0 * std::numbers::pi * r * r * r : 0.0;
    t.value = kTumourBaseline;
    t.kinetics = std::string(toString(req.kinetics));
    t.enhancement = curve.enhancement;
    t.wash_slope = curve.late_slope;
    t.uptake_tau_s = curve.uptake_tau_s;
    t.distance_to_skin_mm = distanceToBreastSurface(own, req.side);
    t.distance_to_nipple_mm = distanceTo(own, nippleTip(req.side, kScanCentreZ));
    t.distance_to_chest_wall_mm = 1e9;
    for (const Shape& sh : own) {
      Vec3 lo;
      Vec3 hi;
      sh.bounds(lo, hi);
      t.distance_to_chest_wall_mm = std::min(t.distance_to_chest_wall_mm, kChestWallY - hi[1]);
    }
    out.truth.lesions.push_back(t);
  }

  const BackgroundFn background = [&](std::int64_t k, std::span<MaterialId> slice,
                                      const Geometry& geo) {
    for (std::int64_t j = 0; j < geo.size().y; ++j) {
      for (std::int64_t i = 0; i < geo.size().x; ++i) {
        slice[static_cast<std::size_t>(i + geo.size().x * j)] =
            model.classify(geo.indexToLps(Index3{i, j, k}));
      }
    }
  };
  const Volume<MaterialId> reference = rasterize(g, background, shapes);

  std::array<std::uint16_t, 256> labelTable{};
  for (std::size_t n = 0; n < spec.tumours.size(); ++n) {
    labelTable[kFirstTumour + n] = static_cast<std::uint16_t>(n + 1);
  }
  out.tumours = LabelVolume(g);
  out.tumours.voxels() = mapClasses<std::uint16_t>(reference, labelTable);
  for (LesionTruth& t : out.truth.lesions) {
    t.volume_mm3 = out.tumours.volumeMm3(t.label);
    if (t.analytic_volume_mm3 == 0.0) {
      t.analytic_volume_mm3 = t.volume_mm3;
    }
    out.tumours.setLabel({t.label, t.name, {255, 210, 0}});
  }

  // With motion, every phase averages four samplings spread over each voxel's extent along
  // the grid's columns (y): the chest wall, the torso's front and the breasts' base are planes
  // across y, and a single sampling would move them by whole voxels however far the patient
  // moved, so the phases would not carry the sub-voxel shift the truth records.
  const auto renderMoved = [&](const Vec3& shift, std::span<const float> table) {
    FloatVolume sum(g, 0.0F);
    constexpr int kTaps = 4;
    const Vec3 column = g.spacing()[1] * idv::column(g.direction(), 1);
    for (int q = 0; q < kTaps; ++q) {
      const double f = (static_cast<double>(q) + 0.5) / kTaps - 0.5;
      const Geometry sampled(g.size(), g.spacing(), g.origin() - shift + f * column, g.direction());
      const FloatVolume part = mapClasses<float>(rasterize(sampled, background, shapes), table);
      parallelFor(std::size_t{0}, sum.voxelCount(), [&](std::size_t v) {
        sum.data()[v] += part.data()[v] / static_cast<float>(kTaps);
      });
    }
    return sum;
  };
  for (int p = 0; p < spec.phases; ++p) {
    const double t = p * spec.phase_interval_s;
    out.truth.phase_times_s.push_back(t);
    // Motion: the patient shifts rigidly between phases; sampling the model on a grid moved
    // the other way is the same thing. Phase 0 is the reference.
    Vec3 shift{0.0, 0.0, 0.0};
    if (spec.effects.motion && p > 0) {
      const double s = spec.effects.motion_mm / std::sqrt(3.0);
      shift = {s * motionRng.normal(), s * motionRng.normal(), s * motionRng.normal()};
    }
    out.truth.phase_shifts_mm.push_back(shift);
    std::array<float, 256> table{};
    for (std::size_t m = 0; m < table.size(); ++m) {
      table[m] = static_cast<float>(tissues[m].baseline * (1.0 + tissues[m].curve.relative(t)));
    }
    Volume<std::uint16_t> phase(g);
    if (!spec.effects.any()) {
      std::array<std::uint16_t, 256> rounded{};
      std::transform(table.begin(), table.end(), rounded.begin(),
                     [](float v) { return static_cast<std::uint16_t>(std::lround(v)); });
      Volume<std::uint16_t> mapped = mapClasses<std::uint16_t>(reference, rounded);
      phase = std::move(mapped);
    } else {
      FloatVolume work =
          spec.effects.motion ? renderMoved(shift, table) : mapClasses<float>(reference, table);
      if (spec.effects.slice_thickness) {
        applySliceProfile(work, spec.effects.slice_thickness_mm);
      }
      if (spec.effects.pve) {
        applyGaussianBlur(work, spec.effects.psf_fwhm_mm);
      }
      if (spec.effects.bias_field) {
        applyBiasField(work, spec.effects.bias_amplitude,
                       spec.seed * 31u + 5u);  // same coil every phase
      }
      if (spec.effects.noise) {
        addRicianNoise(work, spec.effects.noise_sigma,
                       spec.seed * 7919u + static_cast<std::uint64_t>(p));
      }
      auto src = work.voxels();
      auto dst = phase.voxels();
      parallelFor(std::size_t{0}, src.size(), [&](std::size_t v) {
        dst[v] = static_cast<std::uint16_t>(std::clamp(std::lround(src[v]), 0L, 65535L));
      });
    }
    Volume<std::uint16_t> placedPhase = std::move(phase);
    out.dce.addPhase(t, std::move(placedPhase));
  }
  out.truth.nipples_lps = {nippleTip(-1, kScanCentreZ), nippleTip(+1, kScanCentreZ)};
  out.truth.kind = "breast-dce";
  out.truth.seed = spec.seed;
  out.truth.effects = spec.effects;
  return out;
}

}  // namespace idv::phantoms
