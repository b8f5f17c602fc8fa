// Detection cost by slice thickness: one chest (the thorax phantom, 320 mm long, noise and
// partial-volume blur, its 14 nodules) at 2.5, 1.25 and 0.625 mm slices, its candidates searched
// on a 2 mm and on the default 1.25 mm working grid (where thinner) and on the native slices (the
// lung mask as by default). Per row:
// the time, the peak resident memory during detection (the process's, and what detection added
// to what the process held before it: the phantom and its truth), the input CT's size, and what was
// found at <= 2 false positives per scan (solid >= 4 mm, and every nodule).
//   idv_bench_detection_slices [--quick] --out results.csv
// --quick: 256 x 256 at 1.4 mm in-plane, 2.5 and 1.25 mm only (a smoke run); the default
// 512 x 512 at 0.7 mm.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "BenchSupport.h"
#include "RssSampler.h"
#include "idv/core/MemoryPolicy.h"
#include "idv/detection/Froc.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/phantoms/ThoraxPhantom.h"

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  using namespace idv;
  using namespace idv::detection;
  const auto [quick, out] = bench::parseQuickOut(argc, argv, "results-detection-slices.csv");
  DetectionOptions base;
  base.model =
      NoduleModel::readFile(std::string(IDV_RESOURCES_DIR) + "/detection/nodule-model.json");
  base.probability_volume = false;
  std::ofstream csv(out);
  csv << "slice_mm,slices,search,ms,peak_mb,added_mb,input_mb,solid_sensitivity_2fp,all_"
         "sensitivity_2fp,"
         "fp_per_scan\n";
  const double lengthMm = 320.0;
  const auto solid = [](const TruthLesion& t) {
    return t.type == FindingType::Solid && t.diameter_mm >= 4.0;
  };
  const auto every = [](const TruthLesion&) { return true; };
  for (const double slice :
       quick ? std::vector<double>{2.5, 1.25} : std::vector<double>{2.5, 1.25, 0.625}) {
    phantoms::ThoraxSpec spec;
    spec.seed = 201;  // a test seed: not fitted on
    spec.effects = phantoms::EffectSpec::parse("noise,pve");
    const auto slices = static_cast<std::int64_t>(lengthMm / slice);
    spec.size = quick ? Size3{256, 256, slices} : Size3{512, 512, slices};
    spec.spacing_mm = quick ? Vec3{1.4, 1.4, slice} : Vec3{0.7, 0.7, slice};
    const phantoms::ThoraxPhantom ph = phantoms::makeThorax(spec);
    const double inputMb =
        static_cast<double>(ph.hu.voxelCount() * sizeof(std::int16_t)) / (1024.0 * 1024.0);
    for (const double working : {2.0, 1.25, 0.0}) {
      if (working > 0.0 && slice >= working) {
        continue;  // the working grid is the native one: the same run as the last
      }
      DetectionOptions o = base;
      o.working_slice_mm = working;
      const double heldBefore = bench::currentRssMb();  // the phantom, its truth, earlier rows
      bench::RssSampler rss;
      const double t0 = rss.nowMs();
      const DetectionResult r = detectNodules(ph.hu, o);
      const double ms = rss.nowMs() - t0;
      rss.stop();
      const double peak = rss.peakIn(t0, t0 + ms);
      ScanOutcome s;
      for (const auto& l : ph.truth.lesions) {
        s.truth.push_back({l.name, l.center_lps, l.diameter_mm, l.type, l.context});
      }
      for (const auto& c : r.candidates) {
        s.candidates.push_back({c.center_lps, c.probability, c.diameter_mm});
      }
      const std::vector<ScanOutcome> scans{s};
      const FrocPoint ps = operatingPoint(frocCurve(scans, solid), 2.0);
      const FrocPoint pa = operatingPoint(frocCurve(scans, every), 2.0);
      const std::string search = working == 0.0   ? "native slices"
                                 : working == 2.0 ? "2 mm working grid"
                                                  : "1.25 mm working grid (default)";
      std::printf(
          "%5.3f mm, %3lld slices, %-30s %7.0f ms  peak %5.0f MB (+%4.0f MB over the input's "
          "%4.0f MB)  solid %d/%d, all %d/%d at %.1f FP\n",
          slice, static_cast<long long>(slices), search.c_str(), ms, peak, peak - heldBefore,
          inputMb, ps.hits, ps.targets, pa.hits, pa.targets, pa.fp_per_scan);
      csv << slice << ',' << slices << ",\"" << search << "\"," << ms << ',' << peak << ','
          << peak - heldBefore << ',' << inputMb << ',' << ps.sensitivity << ',' << pa.sensitivity
          << ',' << pa.fp_per_scan << '\n';
    }
  }
  return 0;
}
