// Detection accuracy against time: the number of Hessian scales and the working resolution of
// the large scales (native, or the subsampled fast path at 1.5 and 1.0 voxels per sigma), each
// run on the same noisy thorax phantoms of test seeds; FROC sensitivity (solid >= 4 mm) at
// <= 2 false positives per scan, median diameter error and the median time per scan.
//   idv_bench_detection_knobs [--quick] --out results.csv   (--quick: one 256x256x100 scan)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "BenchSupport.h"
#include "idv/core/MemoryPolicy.h"
#include "idv/detection/Froc.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace {

using namespace idv;
using namespace idv::detection;

struct Config {
  const char* name;
  int scales;
  double min_level_sigma_vox;
};

}  // namespace

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  const auto [quick, out] = bench::parseQuickOut(argc, argv, "results-detection-knobs.csv");
  std::vector<phantoms::ThoraxPhantom> scans;
  for (const std::uint64_t seed :
       quick ? std::vector<std::uint64_t>{201} : std::vector<std::uint64_t>{201, 202, 203}) {
    phantoms::ThoraxSpec spec;
    spec.seed = seed;
    spec.effects = phantoms::EffectSpec::parse("noise,pve");
    if (quick) {
      // The smoke run: the detection peers' small scan (the full knob table is the default).
      spec.size = {256, 256, 100};
      spec.spacing_mm = {1.36, 1.36, 4.0};
    }
    scans.push_back(phantoms::makeThorax(spec));
  }
  const std::vector<Config> configs = {
      {"7 scales, subsampled 1.5 (default)", 7, 1.5}, {"4 scales, subsampled 1.5", 4, 1.5},
      {"5 scales, subsampled 1.5", 5, 1.5},           {"10 scales, subsampled 1.5", 10, 1.5},
      {"7 scales, subsampled 1.0", 7, 1.0},           {"7 scales, native resolution", 7, 0.0},
  };
  DetectionOptions base;
  base.model =
      NoduleModel::readFile(std::string(IDV_RESOURCES_DIR) + "/detection/nodule-model.json");
  base.probability_volume = false;
  std::ofstream csv(out);
  csv << "config,scales,min_level_sigma_vox,ms,sensitivity_2fp,fp_per_scan,median_diameter_error_"
         "mm\n";
  const auto solid = [](const TruthLesion& t) {
    return t.type == FindingType::Solid && t.diameter_mm >= 4.0;
  };
  for (const Config& c : configs) {
    DetectionOptions o = base;
    o.scales.min_level_sigma_vox = c.min_level_sigma_vox;
    std::vector<double> ms;
    std::vector<ScanOutcome> outcomes;
    for (const auto& ph : scans) {
      o.scales.sigmas_mm = defaultSigmas(ph.hu.geometry(), c.scales);
      const auto t0 = std::chrono::steady_clock::now();
      const DetectionResult r = detectNodules(ph.hu, o);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      ScanOutcome s;
      for (const auto& l : ph.truth.lesions) {
        s.truth.push_back({l.name, l.center_lps, l.diameter_mm, l.type, l.context});
      }
      for (const auto& cand : r.candidates) {
        s.candidates.push_back({cand.center_lps, cand.probability, cand.diameter_mm});
      }
      outcomes.push_back(std::move(s));
    }
    const FrocPoint p = operatingPoint(frocCurve(outcomes, solid), 2.0);
    const double err = bench::median(diameterErrors(outcomes, solid, p.threshold));
    std::printf(
        "%-36s %7.0f ms  sensitivity %.3f (%d/%d) at %.2f FP/scan, diameter error %.2f mm\n",
        c.name, bench::median(ms), p.sensitivity, p.hits, p.targets, p.fp_per_scan, err);
    csv << '"' << c.name << "\"," << c.scales << ',' << c.min_level_sigma_vox << ','
        << bench::median(ms) << ',' << p.sensitivity << ',' << p.fp_per_scan << ',' << err << '\n';
  }
  return 0;
}
