// What motion correction costs and buys in breast DCE-MRI: the analysis of `idv dce`
// (breast/DceAnalysis.h) on the breast phantom (256 x 256 x 64 x 6 at 1.4 x 1.4 x 2.5 mm; noise,
// partial volume and motion; test seeds), with the phases registered to the pre-contrast one
// and as acquired. Per row: the time, the peak resident memory, and against the truth the
// largest motion residual (voxels; as acquired: the motion itself), the tumours whose kinetic
// type is right, and the largest volume and distance errors.
//   idv_bench_dce [--quick] --out results-dce.csv
// (--quick: one seed instead of three, on 128 x 128 x 32 at 2.8 x 2.8 x 5 mm)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "BenchSupport.h"
#include "RssSampler.h"
#include "idv/breast/DceAnalysis.h"
#include "idv/breast/KineticMap.h"
#include "idv/core/MemoryPolicy.h"
#include "idv/phantoms/BreastPhantom.h"

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  using namespace idv;
  const auto [quick, out] = bench::parseQuickOut(argc, argv, "results-dce.csv");
  std::ofstream csv(out);
  csv << "seed,motion_correction,ms,peak_mb,max_residual_vox,kinetics_right,tumours,"
         "max_volume_error_pct,max_distance_error_mm,min_tumour_voxels_typed_right_pct\n";
  const std::vector<std::uint64_t> seeds =
      quick ? std::vector<std::uint64_t>{301} : std::vector<std::uint64_t>{301, 302, 303};
  for (const std::uint64_t seed : seeds) {
    phantoms::BreastDceSpec spec;
    spec.seed = seed;
    if (quick) {  // the same breasts on a grid of half the resolution (1/8 of the voxels)
      spec.size = {128, 128, 32};
      spec.spacing_mm = {2.8, 2.8, 5.0};
    }
    spec.effects = phantoms::EffectSpec::parse("noise,pve,motion");
    const phantoms::BreastPhantom p = phantoms::makeBreastDce(spec);
    const breast::DceSeries dce = breast::DceSeries::fromMr(p.dce);
    const Vec3 spacing = dce.geometry().spacing();
    for (const bool correct : {false, true}) {
      breast::DceOptions o;
      o.motion_correction = correct;
      bench::RssSampler rss;
      const double t0 = rss.nowMs();
      const breast::DceAnalysis a = breast::analyseDce(dce, &p.tumours, o);
      const double ms = rss.nowMs() - t0;
      rss.stop();
      // The kinetic map inside each tumour: misregistered phases blur its edges into the wrong
      // type or none.
      const LabelVolume map = breast::kineticMap(a.dce);
      double typed = 100.0;
      for (const auto& t : p.truth.lesions) {
        std::size_t inside = 0;
        std::size_t ok = 0;
        for (std::size_t v = 0; v < map.voxels().voxelCount(); ++v) {
          if (p.tumours.voxels().data()[v] == t.label) {
            ++inside;
            const std::uint16_t l = map.voxels().data()[v];
            ok += l != 0 && map.label(l)->name == t.kinetics ? 1 : 0;
          }
        }
        typed = std::min(typed, 100.0 * static_cast<double>(ok) /
                                    static_cast<double>(std::max<std::size_t>(inside, 1)));
      }
      double residual = 0.0;
      for (std::size_t ph = 1; ph < p.truth.phase_shifts_mm.size(); ++ph) {
        const Vec3 truth = p.truth.phase_shifts_mm[ph];
        const Vec3 found = correct ? a.motion[ph - 1].translation_mm : Vec3{0.0, 0.0, 0.0};
        for (int axis = 0; axis < 3; ++axis) {
          residual = std::max(residual, std::abs(found[axis] - truth[axis]) / spacing[axis]);
        }
      }
      int right = 0;
      double volumeError = 0.0;
      double distanceError = 0.0;
      for (const auto& t : p.truth.lesions) {
        for (const breast::LesionReport& r : a.lesions) {
          if (r.lesion.mask_label != t.label) {
            continue;
          }
          right +=
              r.curve.kinetics && breast::toString(r.curve.kinetics->type) == t.kinetics ? 1 : 0;
          volumeError = std::max(volumeError,
                                 100.0 * std::abs(r.measures.volume_mm3 - t.analytic_volume_mm3) /
                                     t.analytic_volume_mm3);
          const auto err = [&](const std::optional<double>& m, double truth) {
            distanceError = std::max(distanceError, m ? std::abs(*m - truth) : 1e9);
          };
          err(r.measures.distance_to_skin_mm, t.distance_to_skin_mm);
          err(r.measures.distance_to_chest_wall_mm, t.distance_to_chest_wall_mm);
          err(r.measures.distance_to_nipple_mm, t.distance_to_nipple_mm);
        }
      }
      csv << seed << ',' << (correct ? "on" : "off") << ',' << ms << ',' << rss.peakIn(t0, t0 + ms)
          << ',' << residual << ',' << right << ',' << p.truth.lesions.size() << ',' << volumeError
          << ',' << distanceError << ',' << typed << '\n';
      std::printf(
          "seed %llu, motion correction %-3s %8.0f ms  peak %5.0f MB  residual %.2f vox  "
          "kinetics %d/%zu  volume %.1f%%  distances %.2f mm  tumour voxels typed %.0f%%\n",
          static_cast<unsigned long long>(seed), correct ? "on" : "off", ms,
          rss.peakIn(t0, t0 + ms), residual, right, p.truth.lesions.size(), volumeError,
          distanceError, typed);
    }
  }
  return 0;
}
