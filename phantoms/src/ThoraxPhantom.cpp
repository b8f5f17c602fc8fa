#include "idv/phantoms/ThoraxPhantom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "ThoraxAnatomy.h"
#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"
#include "idv/phantoms/Shapes.h"

namespace idv::phantoms {

using namespace thorax;

namespace {

constexpr double kScanCentreZ = -175.0;  // LPS z of the scan centre (mm)

struct Placed {
  std::vector<Shape> shapes;
  LesionTruth truth;
  double radius = 0.0;
};

class NodulePlacer {
 public:
  NodulePlacer(const Anatomy& anatomy, const Volume<MaterialId>& classes, Rng& rng)
      : anatomy_(anatomy), classes_(classes), rng_(rng), probes_(spherePoints(96)) {}

  Placed place(const NoduleRequest& req, std::size_t index) {
    const double r = 0.5 * req.diameter_mm;
    for (int attempt = 0; attempt < 4000; ++attempt) {
      const int side = rng_.uniform() < 0.5 ? -1 : +1;
      Vec3 c{};
      bool ok = false;
      if (req.context == "juxta-pleural") {
        ok = juxtaPleuralCentre(side, r, c);
      } else if (req.context == "juxta-vascular") {
        ok = juxtaVascularCentre(side, r, c);
      } else {
        c = anatomy_.randomLungPoint(side, rng_, 0.1, 0.85);
        ok = isolatedOk(c, r);
      }
      if (!ok) {
        continue;
      }
      // Centres sit on a voxel centre, so even a 3 mm nodule on thick slices keeps its
      // centre voxel (a nodule with no voxel would be ground truth nobody can see).
      c = snapToVoxel(c);
      if (!clearOfOthers(c, r) ||
          !(req.context == "isolated" ? isolatedOk(c, r) : anatomy_.inLung(c, c[0] < 0 ? -1 : 1))) {
        continue;
      }
      Placed p = build(req, index, c, r);
      placed_.push_back({p.truth.center_lps, r});
      return p;
    }
    throw InputError("cannot place a " + std::to_string(req.diameter_mm) + " mm " + req.context +
                     " nodule in the lungs of this grid");
  }

 private:
  [[nodiscard]] Vec3 snapToVoxel(const Vec3& p) const {
    const Geometry& g = classes_.geometry();
    const Vec3 ijk = g.lpsToIndex(p);
    return g.indexToLps(Vec3{std::round(ijk[0]), std::round(ijk[1]), std::round(ijk[2])});
  }

  [[nodiscard]] MaterialId classAt(const Vec3& p) const {
    Index3 v;
    if (!classes_.geometry().nearestVoxel(classes_.geometry().lpsToIndex(p), v)) {
      return 255;
    }
    return classes_.at(v);
  }

  [[nodiscard]] double distanceTo(const std::vector<Shape>& shapes, const Vec3& c) const {
    double d = 1e30;
    for (const Shape& s : shapes) {
      d = std::min(d, s.distance(c));
    }
    return d;
  }

  bool isolatedOk(const Vec3& c, double r) const {
    if (!anatomy_.inLung(c, c[0] < 0 ? -1 : 1, r + 2.5)) {
      return false;
    }
    for (const Vec3& d : probes_) {
      if (classAt(c + (r + 1.5) * d) != kLung) {
        return false;
      }
    }
    return distanceTo(anatomy_.vessels(), c) > r + 1.5 &&
           distanceTo(anatomy_.airways(), c) > r + 2.0;
  }

  bool juxtaPleuralCentre(int side, double r, Vec3& c) {
    // March outwards in the axial plane from a lung point to the pleura; the nodule sits on
    // the pleura with 80% of its radius inside the lung.
    const Vec3 start = anatomy_.randomLungPoint(side, rng_, 0.2, 0.75);
    const double phi = rng_.uniform(-0.6, 0.6) * std::numbers::pi;
    const Vec3 dir{side * std::cos(phi), std::sin(phi), 0.0};
    Vec3 p = start;
    for (int step = 0; step < 600 && anatomy_.inLung(p, side); ++step) {
      p = p + 0.5 * dir;
    }
    c = p - (0.8 * r) * dir;
    if (!anatomy_.inLung(c, side)) {
      return false;
    }
    // Lateral chest wall only (not the mediastinum), away from ribs, vessels and airways.
    if (std::abs(c[0]) < 60.0 || distanceTo(anatomy_.ribs(), c) < r + 1.0) {
      return false;
    }
    return distanceTo(anatomy_.vessels(), c) > r + 1.5 &&
           distanceTo(anatomy_.airways(), c) > r + 2.0;
  }

  bool juxtaVascularCentre(int side, double r, Vec3& c) {
    const auto& vessels = anatomy_.vessels();
    const Shape& v =
        vessels[static_cast<std::size_t>(rng_.uniform() * static_cast<double>(vessels.size()))];
    const double rv = 0.5 * (v.ra + v.rb);
    if (rv < 1.2 || rv > 3.5) {
      return false;
    }
    const Vec3 mid = 0.5 * (v.a + v.b);
    const Vec3 axis = normalized(v.b - v.a);
    Vec3 perp = normalized(cross(axis, rng_.direction()));
    c = mid + (rv + 0.7 * r) * perp;
    if (!anatomy_.inLung(c, side, r + 2.5)) {
      return false;
    }
    for (const Vec3& d : probes_) {
      const MaterialId m = classAt(c + (r + 1.5) * d);
      if (m != kLung && m != kVessel) {
        return false;
      }
    }
    return distanceTo(anatomy_.airways(), c) > r + 2.0;
  }

  bool clearOfOthers(const Vec3& c, double r) const {
    for (const auto& [pc, pr] : placed_) {
      if (norm(c - pc) < r + pr + 6.0) {
        return false;
      }
    }
    return true;
  }

  Placed build(const NoduleRequest& req, std::size_t index, const Vec3& c, double r) {
    Placed p;
    p.radius = r;
    LesionTruth& t = p.truth;
    t.label = static_cast<std::uint16_t>(index + 1);
    t.name = std::string("N") + (index + 1 < 10 ? "0" : "") + std::to_string(index + 1);
    t.type = req.type;
    t.shape = req.shape;
    t.context = req.context;
    t.side = sideOf(c);
    t.center_lps = c;
    t.diameter_mm = req.diameter_mm;
    const auto outer = static_cast<MaterialId>(kFirstNodule + 2 * index);
    const auto core = static_cast<MaterialId>(outer + 1);
    const double sphereVolume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    switch (req.type) {
      case FindingType::GroundGlass:
        t.value = std::round(rng_.uniform(-700.0, -450.0));
        break;
      case FindingType::PartSolid:
        t.value = std::round(rng_.uniform(-600.0, -400.0));
        t.core_value = std::round(rng_.uniform(20.0, 60.0));
        t.core_diameter_mm = 0.4 * req.diameter_mm;
        break;
      default:
        t.value = std::round(rng_.uniform(20.0, 60.0));
        break;
    }
    appendLesionShapes(p.shapes, req.shape, c, r, outer, rng_);
    // Lobulated: the union's volume is counted from the voxels once painted.
    t.analytic_volume_mm3 = req.shape == "lobulated" ? 0.0 : sphereVolume;
    if (req.type == FindingType::PartSolid) {
      p.shapes.push_back(Shape::sphere(c, 0.5 * t.core_diameter_mm, core));
    }
    return p;
  }

  const Anatomy& anatomy_;
  const Volume<MaterialId>& classes_;
  Rng& rng_;
  std::vector<Vec3> probes_;
  std::vector<std::pair<Vec3, double>> placed_;
};

}  // namespace

std::vector<NoduleRequest> ThoraxSpec::defaultNodules() {
  using T = FindingType;
  return {
      {T::Solid, 3.0, "sphere", "isolated"},       {T::Solid, 4.0, "sphere", "isolated"},
      {T::Solid, 5.0, "sphere", "isolated"},       {T::Solid, 6.0, "sphere", "isolated"},
      {T::Solid, 8.0, "sphere", "isolated"},       {T::Solid, 12.0, "lobulated", "isolated"},
      {T::Solid, 20.0, "lobulated", "isolated"},   {T::Solid, 30.0, "sphere", "isolated"},
      {T::PartSolid, 14.0, "sphere", "isolated"},  {T::GroundGlass, 10.0, "sphere", "isolated"},
      {T::Solid, 6.0, "sphere", "juxta-vascular"}, {T::Solid, 9.0, "sphere", "juxta-vascular"},
      {T::Solid, 7.0, "sphere", "juxta-pleural"},  {T::Solid, 12.0, "sphere", "juxta-pleural"},
  };
}

std::vector<NoduleRequest> ThoraxSpec::subsolidNodules() {
  using T = FindingType;
  return {
      {T::GroundGlass, 6.0, "sphere", "isolated"},
      {T::GroundGlass, 10.0, "sphere", "isolated"},
      {T::GroundGlass, 15.0, "sphere", "isolated"},
      {T::GroundGlass, 20.0, "sphere", "isolated"},
      {T::GroundGlass, 30.0, "sphere", "isolated"},
      {T::GroundGlass, 8.0, "sphere", "juxta-vascular"},
      {T::GroundGlass, 12.0, "sphere", "juxta-vascular"},
      {T::GroundGlass, 10.0, "sphere", "juxta-pleural"},
      {T::PartSolid, 8.0, "sphere", "isolated"},
      {T::PartSolid, 14.0, "sphere", "isolated"},
      {T::PartSolid, 20.0, "sphere", "isolated"},
      {T::PartSolid, 25.0, "sphere", "isolated"},
      {T::PartSolid, 12.0, "sphere", "juxta-vascular"},
  };
}

ThoraxPhantom makeThorax(const ThoraxSpec& spec) {
  if (spec.effects.motion || spec.effects.bias_field) {
    throw InputError("effects 'motion' and 'bias' apply to the breast DCE-MRI phantom, not to CT");
  }
  if (spec.nodules.size() > 100) {
    throw InputError("at most 100 nodules per thorax phantom");
  }
  const Geometry g = phantomGrid(spec.size, spec.spacing_mm, kScanCentreZ);

  Rng rng(spec.seed);
  Rng anatomyRng = rng.fork();
  Rng noduleRng = rng.fork();
  const Anatomy anatomy(kScanCentreZ, anatomyRng);

  const BackgroundFn background = [&](std::int64_t k, std::span<MaterialId> slice,
                                      const Geometry& geo) {
    for (std::int64_t j = 0; j < geo.size().y; ++j) {
      for (std::int64_t i = 0; i < geo.size().x; ++i) {
        slice[static_cast<std::size_t>(i + geo.size().x * j)] =
            anatomy.background(geo.indexToLps(Index3{i, j, k}));
      }
    }
  };
  Volume<MaterialId> classes = rasterize(g, background, anatomy.shapes());

  // Nodules, placed against the anatomy and painted on top of it.
  NodulePlacer placer(anatomy, classes, noduleRng);
  std::vector<Placed> placed;
  std::vector<Shape> noduleShapes;
  for (std::size_t n = 0; n < spec.nodules.size(); ++n) {
    placed.push_back(placer.place(spec.nodules[n], n));
    noduleShapes.insert(noduleShapes.end(), placed.back().shapes.begin(),
                        placed.back().shapes.end());
  }
  paintShapes(classes, noduleShapes);

  std::array<std::int16_t, 256> huTable{};
  std::array<std::uint16_t, 256> labelTable{};
  for (int m = 0; m < kFirstNodule; ++m) {
    huTable[static_cast<std::size_t>(m)] =
        static_cast<std::int16_t>(materialHu(static_cast<MaterialId>(m)));
  }
  for (const Placed& p : placed) {
    const std::size_t outer = kFirstNodule + 2 * (p.truth.label - 1u);
    huTable[outer] = static_cast<std::int16_t>(p.truth.value);
    huTable[outer + 1] = static_cast<std::int16_t>(p.truth.core_value);
    labelTable[outer] = p.truth.label;
    labelTable[outer + 1] = p.truth.label;
  }

  ThoraxPhantom out;
  out.truth.kind = "thorax";
  out.truth.seed = spec.seed;
  out.truth.effects = spec.effects;
  if (!spec.effects.any()) {
    out.hu = mapClasses<std::int16_t>(classes, huTable);
  } else {
    std::array<float, 256> floatTable{};
    std::transform(huTable.begin(), huTable.end(), floatTable.begin(),
                   [](std::int16_t v) { return static_cast<float>(v); });
    FloatVolume work = mapClasses<float>(classes, floatTable);
    if (spec.effects.slice_thickness) {
      applySliceProfile(work, spec.effects.slice_thickness_mm);
    }
    if (spec.effects.pve) {
      applyGaussianBlur(work, spec.effects.psf_fwhm_mm);
    }
    if (spec.effects.noise) {
      addGaussianNoise(work, spec.effects.noise_sigma, spec.seed * 7919u + 17u);
    }
    out.hu = CtVolume(g);
    auto src = work.voxels();
    auto dst = out.hu.voxels();
    parallelFor(std::size_t{0}, src.size(), [&](std::size_t v) {
      dst[v] = static_cast<std::int16_t>(std::clamp(std::lround(src[v]), -1024L, 3071L));
    });
  }

  out.nodules = LabelVolume(g);
  out.nodules.voxels() = mapClasses<std::uint16_t>(classes, labelTable);
  out.lungs = LabelVolume(g);
  out.lungs.setLabel({1, "right lung", {80, 160, 255}});
  out.lungs.setLabel({2, "left lung", {255, 200, 80}});
  parallelFor(std::int64_t{0}, g.size().z, [&](std::int64_t k) {
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        const int side = anatomy.lungSide(g.indexToLps(Index3{i, j, k}));
        out.lungs.voxels().at(i, j, k) = side < 0 ? 1 : side > 0 ? 2 : 0;
      }
    }
  });

  // Each nodule's voxels, all and those inside the lungs (the anatomy's lung labels above: the
  // parenchyma and what it holds, not the chest wall), in one pass: per slice in parallel, then
  // summed.
  std::size_t labels = 1;
  for (const Placed& p : placed) {
    labels = std::max<std::size_t>(labels, p.truth.label + 1U);
  }
  struct Counts {
    std::int64_t all = 0;
    std::int64_t lung = 0;
  };
  std::vector<std::vector<Counts>> perSlice(static_cast<std::size_t>(g.size().z),
                                            std::vector<Counts>(labels));
  parallelFor(std::int64_t{0}, g.size().z, [&](std::int64_t k) {
    std::vector<Counts>& count = perSlice[static_cast<std::size_t>(k)];
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        const std::uint16_t l = out.nodules.voxels().at(i, j, k);
        if (l != 0 && l < labels) {
          ++count[l].all;
          count[l].lung += out.lungs.voxels().at(i, j, k) != 0 ? 1 : 0;
        }
      }
    }
  });
  for (Placed& p : placed) {
    Counts total;
    for (const std::vector<Counts>& count : perSlice) {
      total.all += count[p.truth.label].all;
      total.lung += count[p.truth.label].lung;
    }
    p.truth.volume_mm3 = static_cast<double>(total.all) * g.voxelVolumeMm3();
    p.truth.lung_volume_mm3 = static_cast<double>(total.lung) * g.voxelVolumeMm3();
    if (p.truth.analytic_volume_mm3 == 0.0) {
      p.truth.analytic_volume_mm3 = p.truth.volume_mm3;
    }
    out.nodules.setLabel({p.truth.label, p.truth.name, {230, 40, 40}});
    out.truth.lesions.push_back(p.truth);
  }
  return out;
}

}  // namespace idv::phantoms
