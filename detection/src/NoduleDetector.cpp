#include "idv/detection/NoduleDetector.h"

#include "idv/detection/NoduleMeasurements.h"
#include "idv/detection/ScanSuitability.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"
#include "idv/detection/BlobCandidates.h"
#include "idv/detection/CandidateOverlap.h"

namespace idv::detection {
namespace {

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

std::string findingId(std::size_t n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "F%02zu", n);
  return buf;
}

/// Working slices over a crop: per working slice the native slices it combines (index in the
/// crop, weight; the weights sum to 1) and the nearest native slice (for the lung mask).
struct WorkingSlices {
  Geometry grid;
  std::vector<std::vector<std::pair<std::int64_t, float>>> taps;
  std::vector<std::int64_t> nearest;
};

/// Slices `slice_mm` apart centred on the crop's span; a tent of half-width slice_mm over the
/// native slices. A crop whose slices are already that thick is its own working grid.
WorkingSlices workingSlices(const Geometry& crop, double slice_mm) {
  const double sz = crop.spacing()[2];
  const std::int64_t nz = crop.size().z;
  WorkingSlices w;
  if (!(slice_mm > sz * (1.0 + 1e-6))) {
    w.grid = crop;
    for (std::int64_t k = 0; k < nz; ++k) {
      w.taps.push_back({{k, 1.0F}});
      w.nearest.push_back(k);
    }
    return w;
  }
  const double length = static_cast<double>(nz - 1) * sz;
  const auto nw = static_cast<std::int64_t>(std::floor(length / slice_mm + 1e-9)) + 1;
  const double z0 = 0.5 * (length - static_cast<double>(nw - 1) * slice_mm);  // mm past k = 0
  w.grid =
      Geometry({crop.size().x, crop.size().y, nw}, {crop.spacing()[0], crop.spacing()[1], slice_mm},
               crop.indexToLps(Vec3{0.0, 0.0, z0 / sz}), crop.direction());
  for (std::int64_t kw = 0; kw < nw; ++kw) {
    const double z = z0 + static_cast<double>(kw) * slice_mm;
    std::vector<std::pair<std::int64_t, float>> taps;
    double total = 0.0;
    const auto lo =
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((z - slice_mm) / sz)));
    const auto hi =
        std::min<std::int64_t>(nz - 1, static_cast<std::int64_t>(std::floor((z + slice_mm) / sz)));
    for (std::int64_t k = lo; k <= hi; ++k) {
      const double weight = 1.0 - std::abs(static_cast<double>(k) * sz - z) / slice_mm;
      if (weight > 0.0) {
        taps.emplace_back(k, static_cast<float>(weight));
        total += weight;
      }
    }
    for (auto& t : taps) {
      t.second = static_cast<float>(static_cast<double>(t.second) / total);
    }
    w.taps.push_back(std::move(taps));
    w.nearest.push_back(std::clamp<std::int64_t>(std::lround(z / sz), 0, nz - 1));
  }
  return w;
}

}  // namespace

DetectionResult detectNodules(const CtVolume& ct, const DetectionOptions& o,
                              ProgressDelegate* progress) {
  if (ct.empty()) {
    throw InputError("detection needs a CT volume");
  }
  ProgressScope scope(progress, "Detecting nodules");
  DetectionResult out;
  Stopwatch clock;
  const Geometry& g = ct.geometry();

  // The outputs on the CT's grid, allocated after the lung mask (its peak) or for an early end.
  const auto allocateOutputs = [&] {
    out.regions = LabelVolume(g);
    if (o.probability_volume) {
      out.probability = FloatVolume(g, 0.0F);
    }
  };
  const ScanSuitability suitability = assessScan(g);
  out.warnings = suitability.warnings;
  if (!suitability.usable) {
    allocateOutputs();
    out.lungs.labels = LabelVolume(g);
    out.stages.push_back({"lung_mask", 0.0});
    scope.update(1.0);
    return out;
  }
  out.lungs = segmentLungs(ct, o.lung, nullptr);
  out.warnings.insert(out.warnings.end(), out.lungs.warnings.begin(), out.lungs.warnings.end());
  out.stages.push_back({"lung_mask", clock.lap()});
  scope.update(0.15);
  allocateOutputs();
  // The candidate search's working grid: the lungs' box, its slices at least
  // o.working_slice_mm thick (thinner ones combined as a thick-slice reconstruction does, with a
  // tent filter), the grid the model was fitted on; candidates are measured on the CT's grid.
  const double sliceMm = std::max(g.spacing()[2], o.working_slice_mm);
  const Geometry workingSpacing({1, 1, 1}, {g.spacing()[0], g.spacing()[1], sliceMm},
                                {0.0, 0.0, 0.0});
  out.sigmas_mm = o.scales.sigmas_mm.empty()
                      ? defaultSigmas(workingSpacing)
                      : clampSigmas(o.scales.sigmas_mm, workingSpacing, out.warnings);
  if (out.lungs.bbox.empty()) {
    return out;
  }

  // Crop: the lungs' bounding box with a margin, HU as float (extremes clamped to the CT
  // range, so padding values such as -3024 read as air).
  const Index3 margin{std::lround(o.crop_margin_mm / g.spacing()[0]),
                      std::lround(o.crop_margin_mm / g.spacing()[1]),
                      std::lround(o.crop_margin_mm / g.spacing()[2])};
  const IndexBox box = out.lungs.bbox.grown(margin, g.size());
  const Geometry cg = box.geometryIn(g);
  const WorkingSlices slices = workingSlices(cg, sliceMm);
  out.search_grid = slices.grid;
  FloatVolume hu(slices.grid);
  Volume<std::uint8_t> mask(slices.grid);
  parallelFor(std::int64_t{0}, slices.grid.size().z, [&](std::int64_t kw) {
    const auto& taps = slices.taps[static_cast<std::size_t>(kw)];
    const std::int64_t nearest = box.lo.k + slices.nearest[static_cast<std::size_t>(kw)];
    for (std::int64_t j = 0; j < cg.size().y; ++j) {
      for (std::int64_t i = 0; i < cg.size().x; ++i) {
        float sum = 0.0F;
        for (const auto& [k, w] : taps) {
          sum += w * std::clamp(static_cast<float>(ct.at(i + box.lo.i, j + box.lo.j, box.lo.k + k)),
                                -1024.0F, 3071.0F);
        }
        hu.at(i, j, kw) = sum;
        mask.at(i, j, kw) =
            out.lungs.labels.voxels().at(i + box.lo.i, j + box.lo.j, nearest) != 0 ? 1 : 0;
      }
    }
  });
  out.stages.push_back({"crop", clock.lap()});

  std::vector<BlobMaximum> maxima;
  ScaleSpaceBuffers buffers;  // every level's smoothing, both paths, in the same buffer
  for (std::size_t s = 0; s < out.sigmas_mm.size(); ++s) {
    const ScaleLevel level =
        smoothedLevel(hu, out.sigmas_mm[s], o.scales.min_level_sigma_vox, &buffers);
    std::vector<BlobMaximum> m =
        levelMaxima(level, mask, static_cast<int>(s), o.min_response_hu, o.max_maxima_per_scale);
    maxima.insert(maxima.end(), m.begin(), m.end());
    char name[48];
    std::snprintf(name, sizeof name, "hessian_sigma_%.2f", out.sigmas_mm[s]);
    out.stages.push_back({name, clock.lap()});
    scope.update(0.15 +
                 0.55 * static_cast<double>(s + 1) / static_cast<double>(out.sigmas_mm.size()));
  }
  if (o.subsolid.enabled) {
    // The lungs alone in the window, in place: the plain path is done with the HU crop.
    const auto lo = static_cast<float>(o.subsolid.window_low_hu);
    const auto hi = static_cast<float>(o.subsolid.window_high_hu);
    parallelFor(std::size_t{0}, hu.voxelCount(), [&](std::size_t v) {
      float& x = hu.data()[v];
      x = mask.data()[v] != 0 ? std::clamp(x, lo, hi) : lo;
    });
    for (std::size_t s = 0; s < out.sigmas_mm.size(); ++s) {
      if (out.sigmas_mm[s] < o.subsolid.min_sigma_mm) {
        continue;
      }
      const ScaleLevel level =
          smoothedLevel(hu, out.sigmas_mm[s], o.subsolid.min_level_sigma_vox, &buffers);
      std::vector<BlobMaximum> m =
          levelMaxima(level, mask, static_cast<int>(s), o.min_response_hu, o.max_maxima_per_scale);
      for (BlobMaximum& b : m) {
        b.subsolid = true;
      }
      maxima.insert(maxima.end(), m.begin(), m.end());
      char name[48];
      std::snprintf(name, sizeof name, "subsolid_sigma_%.2f", out.sigmas_mm[s]);
      out.stages.push_back({name, clock.lap()});
      scope.update(0.7 +
                   0.15 * static_cast<double>(s + 1) / static_cast<double>(out.sigmas_mm.size()));
    }
  }
  hu = FloatVolume();
  mask = Volume<std::uint8_t>();

  const std::vector<BlobCandidate> blobs =
      mergeAcrossScales(std::move(maxima), out.sigmas_mm, o.max_candidates);
  out.stages.push_back({"merge", clock.lap()});

  out.candidates.resize(blobs.size());
  parallelFor(std::size_t{0}, blobs.size(), [&](std::size_t n) {
    out.candidates[n] = measureCandidate(ct, out.lungs.labels, blobs[n]);
    CandidateFeatures& c = out.candidates[n];
    if (o.model) {
      const bool groundGlassOutOfLung =
          c.blob.subsolid && !(c.background_hu <= o.subsolid.max_background_hu);
      c.probability = groundGlassOutOfLung ? 0.0 : o.model->probability(c);
    }
  });
  // One candidate per structure (CandidateOverlap.h): the stronger blob's reading of a region,
  // and a part-solid nodule's whole-nodule candidate over its solid core's.
  out.candidates = dropClaimedCandidates(std::move(out.candidates), g);
  if (!o.model) {
    out.warnings.push_back(
        "no nodule model: candidates are not scored and no findings are reported");
  }
  std::stable_sort(out.candidates.begin(), out.candidates.end(),
                   [](const CandidateFeatures& a, const CandidateFeatures& b) {
                     return a.probability > b.probability;
                   });
  out.stages.push_back({"features", clock.lap()});
  scope.update(0.92);

  // Report, regions and probability volume. A voxel claimed by two candidates keeps the more
  // probable one (candidates are in that order).
  auto& regions = out.regions.voxels();
  for (const CandidateFeatures& c : out.candidates) {
    if (o.probability_volume) {
      const auto p = static_cast<float>(c.probability);
      for (const std::int64_t v : c.voxels) {
        float& q = out.probability.data()[v];
        q = std::max(q, p);
      }
    }
    if (!o.model || c.probability < o.report_probability || out.findings.size() >= o.max_findings ||
        c.voxels.empty()) {
      continue;
    }
    // A finding is segmented as a reader's click on its centre is (segmentNoduleAt): the
    // growth cap follows the nodule, not the blob's scale (an elongated ground-glass nodule
    // outgrows 1.5 r along its long axis: LIDC-IDRI-0002's 5385 mm3 region becomes 6823, its
    // readers outlined 7168 and 8536). What grows to more than twice the candidate's region has
    // run into vessels or the wall (measured: 10x on false positives), and keeps the candidate's.
    CandidateFeatures grown = segmentNoduleAt(ct, out.lungs.labels, c.center_lps);
    // A candidate region that reaches its cap reports its blob's centre (a vessel cannot drag
    // it), one that fits its centroid; the switch is a threshold on the leak fraction (0.05).
    // Either point can be the wrong seed: a large nodule's blob may sit off the nodule (on
    // 0.625 mm slices a 30 mm nodule's, 7 mm off: segmented from it, 8476 of its 14137 mm^3 and
    // typed part-solid), and a centroid may sit where the nodule does not fit (LIDC-IDRI-0002's
    // ground-glass nodule under a lung mask of 2.5 mm blocks, 3263 mm^3 from its centroid). So
    // when the segmentation from the reported point does not fit its cap, the other point is
    // tried and kept if the nodule fits from there (a vessel leaks from both).
    Vec3 seed = c.center_lps;
    if (!(grown.leak_fraction < kSegmentationLeak)) {
      const Vec3 other = norm(c.centroid_lps - seed) > 1e-6 ? c.centroid_lps : c.blob.center_lps;
      if (norm(other - seed) > 1e-6) {
        CandidateFeatures alt = segmentNoduleAt(ct, out.lungs.labels, other);
        if (!alt.voxels.empty() && alt.leak_fraction < kSegmentationLeak) {
          grown = std::move(alt);
          seed = other;
        }
      }
    }
    const bool plausible = !grown.voxels.empty() &&
                           grown.voxels.size() <= 2 * std::max<std::size_t>(c.voxels.size(), 1);
    const CandidateFeatures& region = plausible ? grown : c;
    const NoduleMeasurements measured = measureNodule(ct, out.lungs.labels, region);
    if (measured.axes.long_axis.length_mm < suitability.smallest_nodule_mm) {
      continue;  // below what these slices can tell from a vessel
    }
    Finding f;
    f.label = static_cast<std::uint16_t>(out.findings.size() + 1);
    f.id = findingId(f.label);
    f.center_lps = plausible ? seed : c.center_lps;  // segmentNoduleAt from it: this region
    f.diameter_mm = region.diameter_mm;
    f.volume_mm3 = region.volume_mm3;
    f.probability = c.probability;
    f.type = region.type;
    f.side = c.side;
    applyMeasurements(measured, f);
    for (const std::int64_t v : measured.voxels) {  // the whole part-solid nodule too
      std::uint16_t& l = regions.data()[v];
      if (l == 0) {
        l = f.label;
      }
    }
    out.regions.setLabel({f.label, f.id, {230, 40, 40}});
    out.findings.push_back(f);
  }
  out.stages.push_back({"report", clock.lap()});
  return out;
}

}  // namespace idv::detection
