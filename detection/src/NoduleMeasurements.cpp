#include "idv/detection/NoduleMeasurements.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <unordered_set>

#include "idv/core/Errors.h"

namespace idv::detection {

namespace {

constexpr double kSolidHu = -300.0;       // solid component (as CandidateFeatures)
constexpr double kPleuralContact = 0.10;  // share of surface voxels at the mask border
constexpr double kSettled = 1.6;  // a larger cap that adds under 60% has found the nodule's size
// Ground glass is some 250 HU above aerated lung (-600 against -850); a region without a tenth
// of that between its core and its background shell is lung grown in noise.
constexpr double kMinimumContrastHu = 100.0;
constexpr double kGroundGlassHu = -600.0;   // the ground-glass level a part-solid nodule's rim has
constexpr double kPartSolidMarginMm = 3.0;  // rim at least this much wider than the solid core
constexpr int kRimSteps = 3;                // rim caps up to 1.5^2 the core's growth radius
constexpr double kRimMeanHu = -750.0;       // a rim of ground glass, not of lung
constexpr double kVesselRadiusMm = 1.5;     // opening radius: vessels up to about 3 mm are left out
constexpr double kVesselCapGrowth = 1.5;    // a vessel still leaves a cap this much wider

/// The region opened in each slice by a disc of `radius_mm` (erosion, then dilation): vessels
/// and pleural tags thinner than the disc leave it, so they do not lengthen the axes, as a
/// reader leaves them out of the outline. Slices the opening empties keep their pixels.
std::vector<Index3> openedInSlices(const Geometry& g, const std::vector<Index3>& voxels,
                                   double radius_mm) {
  const auto ri = static_cast<std::int64_t>(std::floor(radius_mm / g.spacing()[0]));
  const auto rj = static_cast<std::int64_t>(std::floor(radius_mm / g.spacing()[1]));
  std::vector<std::pair<std::int64_t, std::int64_t>> disc;
  for (std::int64_t dj = -rj; dj <= rj; ++dj) {
    for (std::int64_t di = -ri; di <= ri; ++di) {
      const double x = static_cast<double>(di) * g.spacing()[0];
      const double y = static_cast<double>(dj) * g.spacing()[1];
      if (x * x + y * y <= radius_mm * radius_mm) {
        disc.emplace_back(di, dj);
      }
    }
  }
  std::map<std::int64_t, std::set<std::pair<std::int64_t, std::int64_t>>> slices;
  for (const Index3& v : voxels) {
    slices[v.k].insert({v.i, v.j});
  }
  std::vector<Index3> out;
  for (const auto& slice : slices) {
    const std::int64_t k = slice.first;
    const auto& pixels = slice.second;
    std::set<std::pair<std::int64_t, std::int64_t>> eroded;
    for (const auto& [i, j] : pixels) {
      if (std::all_of(disc.begin(), disc.end(), [&pixels, i = i, j = j](const auto& d) {
            return pixels.count({i + d.first, j + d.second}) != 0;
          })) {
        eroded.insert({i, j});
      }
    }
    if (eroded.empty()) {
      for (const auto& [i, j] : pixels) {
        out.push_back({i, j, k});
      }
      continue;
    }
    std::set<std::pair<std::int64_t, std::int64_t>> opened;
    for (const auto& [i, j] : eroded) {
      for (const auto& [di, dj] : disc) {
        if (pixels.count({i + di, j + dj}) != 0) {
          opened.insert({i + di, j + dj});
        }
      }
    }
    for (const auto& [i, j] : opened) {
      out.push_back({i, j, k});
    }
  }
  return out;
}

}  // namespace

NoduleMeasurements measureNodule(const CtVolume& ct, const LabelVolume& lungs,
                                 const CandidateFeatures& solidOrWhole) {
  const Geometry& g = ct.geometry();
  const Size3 n = g.size();
  NoduleMeasurements m;
  if (solidOrWhole.voxels.empty()) {
    return m;
  }
  // A solid core grown at half its contrast leaves a ground-glass rim out: grown again at half
  // the ground-glass contrast, a region clearly wider than the core (and not leaking) is the
  // whole part-solid nodule, which is what the axes measure.
  const CandidateFeatures* chosen = &solidOrWhole;
  CandidateFeatures rim;
  m.type = solidOrWhole.type;
  if (solidOrWhole.core_hu > kSolidHu) {
    const double threshold =
        solidOrWhole.background_hu + 0.5 * (kGroundGlassHu - solidOrWhole.background_hu);
    BlobCandidate wider = solidOrWhole.blob;
    for (int step = 0; step < kRimSteps; ++step, wider.sigma_mm *= 1.5) {
      rim = measureCandidate(ct, lungs, wider, threshold);
      if (rim.voxels.empty() || rim.leak_fraction < kSegmentationLeak) {
        break;
      }
    }
    if (!rim.voxels.empty() && rim.leak_fraction < kSegmentationLeak &&
        rim.diameter_mm > solidOrWhole.diameter_mm + kPartSolidMarginMm &&
        rim.mean_hu >= kRimMeanHu) {
      chosen = &rim;
      m.type = FindingType::PartSolid;
    }
  }
  const CandidateFeatures& candidate = *chosen;
  const std::unordered_set<std::int64_t> region(candidate.voxels.begin(), candidate.voxels.end());
  std::vector<Index3> all;
  std::vector<Index3> solid;
  all.reserve(candidate.voxels.size());
  std::size_t surface = 0;
  std::size_t atBorder = 0;
  const auto& mask = lungs.voxels();
  for (const std::int64_t o : candidate.voxels) {
    const std::int64_t i = o % n.x;
    const std::int64_t j = (o / n.x) % n.y;
    const std::int64_t k = o / (n.x * n.y);
    const Index3 v{i, j, k};
    all.push_back(v);
    if (static_cast<double>(ct.data()[o]) > kSolidHu) {
      solid.push_back(v);
    }
    bool onSurface = false;
    bool touchesBorder = false;
    const Index3 nb[6] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                          {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
    for (const Index3& q : nb) {
      if (!g.contains(q)) {
        onSurface = touchesBorder = true;
        continue;
      }
      const auto qo = static_cast<std::int64_t>(ct.offset(q.i, q.j, q.k));
      if (region.count(qo) == 0) {
        onSurface = true;
        touchesBorder = touchesBorder || mask.at(q) == 0;
      }
    }
    surface += onSurface ? 1 : 0;
    atBorder += touchesBorder ? 1 : 0;
  }
  m.axes = planarAxes(g, openedInSlices(g, all, kVesselRadiusMm));
  m.volume_mm3 = static_cast<double>(all.size()) * g.voxelVolumeMm3();
  m.solid_volume_mm3 = static_cast<double>(solid.size()) * g.voxelVolumeMm3();
  if (m.type == FindingType::PartSolid) {
    m.solid_axes = planarAxes(g, openedInSlices(g, solid, kVesselRadiusMm));
  }
  m.pleural_contact =
      surface > 0 ? static_cast<double>(atBorder) / static_cast<double>(surface) : 0.0;
  // Juxta-vascular: a vessel runs out through the region's cap. A lobe or a tip of the nodule
  // can reach its cap too (a fitting segmentation has up to 5% of its voxels there): grown at the
  // same threshold in a cap half as wide again, a vessel still runs out, a lobe is inside. (On
  // 0.625 mm slices a 20 mm lobulated isolated nodule read as juxta-vascular.)
  bool vessel = candidate.exits > 0;
  if (vessel && candidate.blob.sigma_mm > 0.0) {
    BlobCandidate wider = candidate.blob;
    wider.sigma_mm *= kVesselCapGrowth;
    vessel = measureCandidate(ct, lungs, wider, candidate.threshold_hu).exits > 0;
  }
  m.attachment = m.pleural_contact > kPleuralContact ? Attachment::JuxtaPleural
                 : vessel                            ? Attachment::JuxtaVascular
                                                     : Attachment::Isolated;
  m.voxels = candidate.voxels;
  return m;
}

void applyMeasurements(const NoduleMeasurements& m, Finding& f) {
  f.long_axis = m.axes.long_axis;
  f.short_axis = m.axes.short_axis;
  f.solid_long_axis = m.solid_axes.long_axis;
  f.solid_short_axis = m.solid_axes.short_axis;
  f.solid_volume_mm3 = m.solid_volume_mm3;
  f.attachment = m.attachment;
  if (m.type != FindingType::Unknown) {
    f.type = m.type;
  }
  if (m.volume_mm3 > 0.0) {
    f.volume_mm3 = m.volume_mm3;
    f.diameter_mm = std::cbrt(6.0 * m.volume_mm3 / std::numbers::pi);
  }
}

CandidateFeatures segmentNoduleAt(const CtVolume& ct, const LabelVolume& lungs,
                                  const Vec3& point_lps, double max_radius_mm) {
  // Growth caps of increasing radius: while the cap cuts the nodule the region grows with it
  // (about as r^3); once the nodule fits, only vessels and walls it touches grow with the cap.
  CandidateFeatures previous;
  for (const double radius : {2.0, 3.0, 4.5, 6.5, 9.0, 12.5, 17.5, 24.0, 30.0}) {
    if (radius > max_radius_mm && !previous.voxels.empty()) {
      break;
    }
    BlobCandidate blob;
    blob.center_lps = point_lps;
    blob.sigma_mm = radius / std::sqrt(3.0);
    CandidateFeatures c = measureCandidate(ct, lungs, blob);
    // A cap smaller than the nodule puts its background shell inside the nodule: then the
    // threshold sits at the nodule's own HU (a 20 mm solid nodule on 0.625 mm slices grew one
    // voxel) or between a dense core and the rest (a calcified centre grew alone). Such a cap
    // says nothing; a larger one follows. So is a cap without contrast, in plain lung.
    if (c.voxels.empty() || !(c.background_hu <= kAeratedLungMaxHu) ||
        !(c.core_hu - c.background_hu >= kMinimumContrastHu)) {
      continue;
    }
    if (c.leak_fraction < kSegmentationLeak) {
      return c;
    }
    if (!previous.voxels.empty() && static_cast<double>(c.voxels.size()) <
                                        kSettled * static_cast<double>(previous.voxels.size())) {
      return previous;
    }
    previous = std::move(c);
  }
  return previous;
}

MarkedNodule measureMarkedNodule(const CtVolume& ct, const LabelVolume& lungs,
                                 const Vec3& point_lps) {
  const Geometry& g = ct.geometry();
  Index3 v;
  if (!g.nearestVoxel(g.lpsToIndex(point_lps), v) || lungs.voxels().at(v) == 0) {
    throw InputError("no nodule here: the point is outside the lungs");
  }
  const CandidateFeatures region = segmentNoduleAt(ct, lungs, point_lps);
  // segmentNoduleAt keeps only regions at least kMinimumContrastHu above the lung around them:
  // none at a point of plain lung (there a region grows in noise, 31 mm wide on a phantom).
  if (region.voxels.empty()) {
    throw InputError("no nodule here: nothing at the point stands " +
                     std::to_string(std::lround(kMinimumContrastHu)) +
                     " HU above the lung around it at any size from 2 to 30 mm");
  }
  const NoduleMeasurements measured = measureNodule(ct, lungs, region);
  MarkedNodule out;
  Finding& f = out.finding;
  f.center_lps = point_lps;
  f.diameter_mm = region.diameter_mm;
  f.volume_mm3 = region.volume_mm3;
  f.type = region.type;
  f.side = sideOf(point_lps);
  f.probability = 0.0;
  applyMeasurements(measured, f);
  out.voxels = measured.voxels;
  return out;
}

}  // namespace idv::detection
