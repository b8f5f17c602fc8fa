#include "idv/phantoms/BreastPhantom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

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
    // Posterior body: skin, subcutaneous fat, pectoral muscle, then the thorax.
    const double ex = p[0] / 175.0;
    const double ey = (p[1] - 78.0) / 70.0;
    const double e = ex * ex + ey * ey;
    if (p[1] < kChestWallY - 4.0 || e > 1.0) {
      return kAir;
    }
    if (e > 0.97) {
      return kSkin;
    }
    if (e > 0.86 || p[1] < kChestWallY) {
      return kFat;
    }
    if (p[1] < kChestWallY + 14.0) {
      return kMuscle;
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
    appendLesionShapes(shapes, req.shape, c, r, m, tumourRng);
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

  for (int p = 0; p < spec.phases; ++p) {
    const double t = p * spec.phase_interval_s;
    out.truth.phase_times_s.push_back(t);
    // Motion: the patient shifts rigidly between phases; sampling the model on a grid moved
    // the other way is the same thing. Phase 0 is the reference.
    Volume<MaterialId> moved;
    const Volume<MaterialId>* classes = &reference;
    if (spec.effects.motion && p > 0) {
      const double s = spec.effects.motion_mm / std::sqrt(3.0);
      const Vec3 shift{s * motionRng.normal(), s * motionRng.normal(), s * motionRng.normal()};
      const Geometry shifted(g.size(), g.spacing(), g.origin() - shift, g.direction());
      moved = rasterize(shifted, background, shapes);
      classes = &moved;
    }
    std::array<float, 256> table{};
    for (std::size_t m = 0; m < table.size(); ++m) {
      table[m] = static_cast<float>(tissues[m].baseline * (1.0 + tissues[m].curve.relative(t)));
    }
    Volume<std::uint16_t> phase(g);
    if (!spec.effects.any()) {
      std::array<std::uint16_t, 256> rounded{};
      std::transform(table.begin(), table.end(), rounded.begin(),
                     [](float v) { return static_cast<std::uint16_t>(std::lround(v)); });
      Volume<std::uint16_t> mapped = mapClasses<std::uint16_t>(*classes, rounded);
      phase = std::move(mapped);
    } else {
      FloatVolume work = mapClasses<float>(*classes, table);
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
  out.truth.kind = "breast-dce";
  out.truth.seed = spec.seed;
  out.truth.effects = spec.effects;
  return out;
}

}  // namespace idv::phantoms
