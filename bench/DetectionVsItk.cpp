// Detection against ITK's multi-scale Hessian objectness, one method and one scan per process
// (so that the peak memory is the method's own):
//   idv_bench_detection run --method ours|itk --ct DICOM_DIR --truth truth.json --out scan.json
//   idv_bench_detection summarise --out results.csv scan1.json scan2.json ...
// `run` times the whole detection (lung mask included for ours; ITK: the multi-scale filter on
// the whole scan, then local maxima of its output inside our lung mask as candidates, ranked by
// the response), records the peak resident memory, and stores the candidates with the truth.
// `summarise` computes each method's FROC (solid nodules >= 4 mm) over the scans and writes a
// CSV row per comparison: peer, ours_ms, peer_ms, ratio, peak memory, sensitivities.
#include <itkHessianToObjectnessMeasureImageFilter.h>
#include <itkMultiScaleHessianBasedMeasureImageFilter.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "BenchSupport.h"
#include "RssSampler.h"
#include "idv/core/ItkView.h"
#include "idv/core/MemoryPolicy.h"
#include "idv/detection/BlobCandidates.h"
#include "idv/detection/Froc.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/phantoms/Truth.h"

namespace {

using namespace idv;
using namespace idv::detection;
using bench::currentRssMb;
using bench::peakRssMb;
using bench::RssSampler;

std::vector<ScoredCandidate> runItk(const CtVolume& ct, const LungMask& lungs, double& ms) {
  using FloatImage = itk::Image<float, 3>;
  using HessianPixel = itk::SymmetricSecondRankTensor<double, 3>;
  using HessianImage = itk::Image<HessianPixel, 3>;
  FloatVolume f(ct.geometry());
  for (std::size_t v = 0; v < f.voxelCount(); ++v) {
    f.data()[v] = static_cast<float>(ct.data()[v]);
  }
  const auto t0 = std::chrono::steady_clock::now();
  using Objectness = itk::HessianToObjectnessMeasureImageFilter<HessianImage, FloatImage>;
  auto objectness = Objectness::New();
  objectness->SetObjectDimension(0);
  objectness->SetBrightObject(true);
  objectness->SetScaleObjectnessMeasure(false);
  using MultiScale =
      itk::MultiScaleHessianBasedMeasureImageFilter<FloatImage, HessianImage, FloatImage>;
  auto multi = MultiScale::New();
  multi->SetInput(asItkImage(f));
  multi->SetHessianToMeasureFilter(objectness);
  multi->SetSigmaMinimum(1.0);
  multi->SetSigmaMaximum(4.0);
  multi->SetNumberOfSigmaSteps(4);
  multi->SetSigmaStepMethodToLogarithmic();
  multi->GenerateScalesOutputOn();
  multi->Update();
  // Candidates: local maxima of the objectness inside the lungs, the strongest first.
  ScaleLevel level;
  level.sigma_mm = 1.0;
  level.grid = ct.geometry();
  level.response = FloatVolume(ct.geometry(), 0.0F);
  const float* out = multi->GetOutput()->GetBufferPointer();
  for (std::size_t v = 0; v < f.voxelCount(); ++v) {
    level.response.data()[v] = lungs.labels.voxels().data()[v] != 0 ? out[v] : 0.0F;
  }
  // No smoothed image: the maxima's eigenvalues are those of a zero Hessian.
  level.xy = FloatVolume(ct.geometry(), 0.0F);
  level.z.smooth = {1.0F};
  level.z.d1 = {0.0F};
  level.z.d2 = {0.0F};
  level.z.derivative = true;
  std::vector<BlobMaximum> maxima = localMaxima(level, 0, 1e-6, 4000);
  // The response is the objectness of the best scale; merge within 3 mm.
  std::vector<ScoredCandidate> c;
  const double top = maxima.empty() ? 1.0 : maxima.front().response;
  for (const BlobMaximum& m : maxima) {
    bool near = false;
    for (const ScoredCandidate& k : c) {
      near = near || norm(k.center_lps - m.center_lps) < 3.0;
    }
    if (!near && c.size() < 300) {
      c.push_back({m.center_lps, m.response / top, 0.0});
    }
  }
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

int run(const std::string& method, const std::string& ctDir, const std::string& truthFile,
        const std::string& outFile) {
  dicom::LoadedSeries s = dicom::loadPath(ctDir);
  CtVolume ct = std::move(s.int16_phases.front());
  s = dicom::LoadedSeries();
  const double inputMb = currentRssMb();
  std::ifstream tin(truthFile);
  const phantoms::PhantomTruth truth = phantoms::PhantomTruth::fromJson(nlohmann::json::parse(tin));
  nlohmann::json j;
  j["method"] = method;
  j["scan"] = ctDir;
  j["size"] = {ct.size().x, ct.size().y, ct.size().z};
  double ms = 0.0;
  std::vector<ScoredCandidate> candidates;
  if (method == "ours") {
    DetectionOptions o;
    o.model =
        NoduleModel::readFile(std::string(IDV_RESOURCES_DIR) + "/detection/nodule-model.json");
    o.probability_volume = true;
    const auto t0 = std::chrono::steady_clock::now();
    RssSampler rss;
    const DetectionResult r = detectNodules(ct, o);
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    rss.stop();
    for (const auto& c : r.candidates) {
      candidates.push_back({c.center_lps, c.probability, c.diameter_mm});
    }
    double start = 0.0;
    for (const auto& st : r.stages) {
      j["stages"].push_back(
          {{"name", st.name}, {"ms", st.ms}, {"peak_rss_mb", rss.peakIn(start, start + st.ms)}});
      start += st.ms;
    }
  } else if (method == "itk") {
    // The same lung mask restricts ITK's candidates (not timed: ITK has no lung mask).
    const LungMask lungs = segmentLungs(ct);
    candidates = runItk(ct, lungs, ms);
  } else {
    std::cerr << "unknown method " << method << "\n";
    return 2;
  }
  j["ms"] = ms;
  j["peak_rss_mb"] = peakRssMb();
  j["input_rss_mb"] = inputMb;
  for (const auto& c : candidates) {
    j["candidates"].push_back({{"c", c.center_lps}, {"p", c.probability}, {"d", c.diameter_mm}});
  }
  for (const auto& l : truth.lesions) {
    j["truth"].push_back({{"name", l.name},
                          {"c", l.center_lps},
                          {"d", l.diameter_mm},
                          {"type", std::string(toString(l.type))},
                          {"context", l.context}});
  }
  std::ofstream(outFile) << j.dump() << "\n";
  std::printf("%s %s: %.1f s, peak %.0f MB (input %.0f MB), %zu candidates\n", method.c_str(),
              ctDir.c_str(), ms / 1000.0, peakRssMb(), inputMb, candidates.size());
  return 0;
}

int summarise(const std::string& outFile, const std::vector<std::string>& files) {
  struct Method {
    std::vector<ScanOutcome> scans;
    std::vector<double> ms;
    double peak = 0.0;
  };
  std::map<std::string, Method> methods;
  for (const auto& f : files) {
    std::ifstream in(f);
    const auto j = nlohmann::json::parse(in);
    Method& m = methods[j["method"].get<std::string>()];
    ScanOutcome s;
    for (const auto& c : j["candidates"]) {
      s.candidates.push_back({c["c"].get<Vec3>(), c["p"].get<double>(), c["d"].get<double>()});
    }
    for (const auto& t : j["truth"]) {
      s.truth.push_back(
          {t["name"], t["c"].get<Vec3>(), t["d"].get<double>(),
           findingTypeFromString(t["type"].get<std::string>()).value_or(FindingType::Unknown),
           t["context"]});
    }
    m.scans.push_back(std::move(s));
    m.ms.push_back(j["ms"].get<double>());
    m.peak = std::max(m.peak, j["peak_rss_mb"].get<double>());
  }
  const auto solid = [](const TruthLesion& t) {
    return t.type == FindingType::Solid && t.diameter_mm >= 4.0;
  };
  std::ofstream csv(outFile);
  csv << "comparison,peer,scans,ours_ms,peer_ms,ratio,ours_peak_mb,peer_peak_mb,ours_sens_2fp,peer_"
         "sens_2fp\n";
  if (methods.count("ours") == 0) {
    std::cerr << "no runs of our detection\n";
    return 2;
  }
  const Method& ours = methods["ours"];
  {
    // Per stage of our detection: median time and the largest peak resident set over the scans.
    std::map<std::string, std::pair<std::vector<double>, double>> stages;
    std::vector<std::string> order;
    for (const auto& f : files) {
      std::ifstream in(f);
      const auto j = nlohmann::json::parse(in);
      if (j["method"] != "ours" || !j.contains("stages")) {
        continue;
      }
      for (const auto& st : j["stages"]) {
        const std::string name = st["name"].get<std::string>();
        if (stages.count(name) == 0) {
          order.push_back(name);
        }
        auto& [ms, peak] = stages[name];
        ms.push_back(st["ms"].get<double>());
        peak = std::max(peak, st.value("peak_rss_mb", 0.0));
      }
    }
    std::string stagesFile = outFile;
    const auto dot = stagesFile.rfind(".csv");
    stagesFile =
        (dot == std::string::npos ? stagesFile : stagesFile.substr(0, dot)) + "-stages.csv";
    std::ofstream sc(stagesFile);
    sc << "stage,ms,peak_rss_mb\n";
    for (const std::string& name : order) {
      sc << name << ',' << bench::median(stages[name].first) << ',' << stages[name].second << '\n';
    }
  }
  const FrocPoint po = operatingPoint(frocCurve(ours.scans, solid), 2.0);
  std::printf("ours: median %.1f s, peak %.0f MB, sensitivity %.3f (%d/%d) at <= 2 FP/scan\n",
              bench::median(ours.ms) / 1000.0, ours.peak, po.sensitivity, po.hits, po.targets);
  for (const auto& [name, m] : methods) {
    if (name == "ours") {
      continue;
    }
    const FrocPoint pp = operatingPoint(frocCurve(m.scans, solid), 2.0);
    std::printf("%s: median %.1f s, peak %.0f MB, sensitivity %.3f (%d/%d) at <= 2 FP/scan\n",
                name.c_str(), bench::median(m.ms) / 1000.0, m.peak, pp.sensitivity, pp.hits,
                pp.targets);
    csv << "detection," << name << ',' << m.scans.size() << ',' << bench::median(ours.ms) << ','
        << bench::median(m.ms) << ',' << bench::median(ours.ms) / bench::median(m.ms) << ','
        << ours.peak << ',' << m.peak << ',' << po.sensitivity << ',' << pp.sensitivity << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() >= 9 && args[0] == "run") {
      std::string method;
      std::string ct;
      std::string truth;
      std::string out;
      for (std::size_t i = 1; i + 1 < args.size(); i += 2) {
        (args[i] == "--method"  ? method
         : args[i] == "--ct"    ? ct
         : args[i] == "--truth" ? truth
                                : out) = args[i + 1];
      }
      return run(method, ct, truth, out);
    }
    if (args.size() >= 3 && args[0] == "summarise" && args[1] == "--out") {
      return summarise(args[2], {args.begin() + 3, args.end()});
    }
  } catch (const std::exception& e) {
    std::cerr << "idv_bench_detection: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: idv_bench_detection run --method ours|itk --ct DIR --truth truth.json --out "
               "scan.json\n"
               "       idv_bench_detection summarise --out results.csv scan.json...\n";
  return 2;
}
