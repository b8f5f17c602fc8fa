// idv-fit-nodule-model: fits the nodule probability model on thorax phantoms of training
// seeds (with and without noise and partial-volume effects) and reports the FROC on test
// seeds. Reproducible: the same seeds give the same model. The model shipped in
// resources/detection/nodule-model.json comes from the command in that file's "provenance".
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "idv/core/Errors.h"
#include "idv/core/MemoryPolicy.h"
#include "idv/core/StagedPath.h"
#include "idv/detection/Froc.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace {

using namespace idv;
using namespace idv::detection;

std::vector<std::uint64_t> parseSeeds(const std::string& list) {
  std::vector<std::uint64_t> seeds;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto dash = item.find('-');
    if (dash != std::string::npos) {
      const auto a = std::stoull(item.substr(0, dash));
      const auto b = std::stoull(item.substr(dash + 1));
      for (auto s = a; s <= b; ++s) {
        seeds.push_back(s);
      }
    } else if (!item.empty()) {
      seeds.push_back(std::stoull(item));
    }
  }
  return seeds;
}

std::vector<TruthLesion> truthOf(const phantoms::PhantomTruth& t) {
  std::vector<TruthLesion> out;
  for (const auto& l : t.lesions) {
    out.push_back({l.name, l.center_lps, l.diameter_mm, l.type, l.context});
  }
  return out;
}

struct Case {
  std::uint64_t seed;
  std::string effects;
  bool training = false;  ///< training phantoms carry extra attached nodules (see below)
  bool subsolid = false;  ///< the sub-solid set (ThoraxSpec::subsolidNodules) on seed + 1000
};

/// Training phantoms: the default 14 nodules plus attached ones (juxta-vascular and
/// juxta-pleural, 4-8 mm), the hard cases the default set holds only twice each.
std::vector<phantoms::NoduleRequest> trainingNodules() {
  auto list = phantoms::ThoraxSpec::defaultNodules();
  for (const double d : {4.0, 5.0, 7.0, 8.0}) {
    list.push_back({FindingType::Solid, d, "sphere", "juxta-vascular"});
  }
  for (const double d : {5.0, 9.0}) {
    list.push_back({FindingType::Solid, d, "sphere", "juxta-pleural"});
  }
  return list;
}

struct Run {
  DetectionResult result;
  std::vector<TruthLesion> truth;
  double ms = 0.0;
};

Run detect(const Case& c, const DetectionOptions& o) {
  phantoms::ThoraxSpec spec;
  spec.seed = c.subsolid ? c.seed + 1000 : c.seed;
  spec.effects = phantoms::EffectSpec::parse(c.effects);
  if (c.subsolid) {
    spec.nodules = phantoms::ThoraxSpec::subsolidNodules();
  } else if (c.training) {
    spec.nodules = trainingNodules();
  }
  const phantoms::ThoraxPhantom ph = phantoms::makeThorax(spec);
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  r.result = detectNodules(ph.hu, o);
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.truth = truthOf(ph.truth);
  if (std::getenv("IDV_FIT_STAGES") != nullptr) {
    for (const auto& s : r.result.stages) {
      std::printf("  stage %-22s %8.1f ms\n", s.name.c_str(), s.ms);
    }
    std::printf("  lungs: right %.0f mL, left %.0f mL, trachea removed %d\n",
                r.result.lungs.right_ml, r.result.lungs.left_ml,
                r.result.lungs.trachea_removed ? 1 : 0);
  }
  return r;
}

ScanOutcome outcome(const Run& r) {
  ScanOutcome s;
  s.truth = r.truth;
  for (const auto& c : r.result.candidates) {
    s.candidates.push_back({c.center_lps, c.probability, c.diameter_mm});
  }
  return s;
}

void dump(const Run& r, const Case& c) {
  for (const auto& t : r.truth) {
    double best = 1e9;
    const CandidateFeatures* near = nullptr;
    for (const auto& f : r.result.candidates) {
      const double d = norm(f.center_lps - t.center_lps);
      if (d < best) {
        best = d;
        near = &f;
      }
    }
    if (near != nullptr) {
      std::printf(
          "truth %s %s %.1f mm at (%.0f %.0f %.0f): nearest candidate %.1f mm away (blob %.1f mm), "
          "p=%.3f\n",
          t.name.c_str(), t.context.c_str(), t.diameter_mm, t.center_lps[0], t.center_lps[1],
          t.center_lps[2], best, norm(near->blob.center_lps - t.center_lps), near->probability);
    }
  }
  for (const auto& f : r.result.candidates) {
    std::string hit = "-";
    for (const auto& t : r.truth) {
      if (hits({f.center_lps, 0.0, 0.0}, t)) {
        hit = t.name + "/" + t.context + "/" + std::to_string(t.diameter_mm).substr(0, 4);
      }
    }
    const auto x = modelFeatures(f);
    std::printf(
        "%llu %-10s p=%.3f R=%7.1f s=%.2f d=%5.1f ds=%5.1f core=%6.0f bg=%6.0f sph=%.2f leak=%.2f "
        "ex=%d "
        "ves=%.2f r31=%.2f solid=%.2f rin=%.1f at (%.0f %.0f %.0f) %s\n",
        static_cast<unsigned long long>(c.seed), c.effects.c_str(), f.probability, f.blob.response,
        f.blob.sigma_mm, f.diameter_mm, f.scale_diameter_mm, f.core_hu, f.background_hu,
        f.sphericity, f.leak_fraction, f.exits, f.vesselness, x[1], f.solid_fraction,
        f.inscribed_radius_mm, f.center_lps[0], f.center_lps[1], f.center_lps[2], hit.c_str());
  }
}

bool solidTarget(const TruthLesion& t) {
  return t.type == FindingType::Solid && t.diameter_mm >= 4.0;
}

bool anyTarget(const TruthLesion& t) {
  return t.type != FindingType::Solid || t.diameter_mm >= 4.0;
}

/// The classes the FROC is reported for.
std::vector<std::pair<const char*, LesionFilter>> targetClasses() {
  return {
      {"solid>=4mm", solidTarget},
      {"part-solid", [](const TruthLesion& t) { return t.type == FindingType::PartSolid; }},
      {"ground-glass", [](const TruthLesion& t) { return t.type == FindingType::GroundGlass; }}};
}

}  // namespace

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  CLI::App app{"Fit the nodule probability model on thorax phantoms and report the FROC"};
  std::string train = "101-106";
  std::string test = "201-203";
  std::string out;
  std::string evaluate;
  std::string froc_csv;
  bool verbose = false;
  double l2 = 1.0;
  app.add_option("--train", train, "training seeds, e.g. 101-106");
  app.add_option("--test", test, "test seeds (FROC), e.g. 201-203");
  app.add_option("--out", out, "model JSON to write");
  app.add_option("--evaluate", evaluate,
                 "evaluate this model on the test seeds instead of fitting");
  app.add_option("--froc-csv", froc_csv, "write the test FROC curve as CSV");
  app.add_option("--l2", l2, "L2 regularisation of the standardised weights");
  app.add_flag("--verbose", verbose, "print every candidate");
  double minLevel = -1.0;
  app.add_option("--min-level-sigma-vox", minLevel,
                 "working resolution of the scales (0: native; default: the detector's default)");
  CLI11_PARSE(app, argc, argv);
  try {
    DetectionOptions o;
    if (minLevel >= 0.0) {
      o.scales.min_level_sigma_vox = minLevel;
    }
    NoduleModel model;
    if (evaluate.empty()) {
      std::vector<std::vector<double>> x;
      std::vector<int> y;
      for (const auto seed : parseSeeds(train)) {
        for (const auto& [effects, subsolid] : std::vector<std::pair<std::string, bool>>{
                 {"none", false}, {"noise,pve", false}, {"none", true}, {"noise,pve", true}}) {
          const Case c{seed, effects, true, subsolid};
          const Run r = detect(c, o);
          if (verbose) {
            dump(r, c);
          }
          // Positive: the strongest candidate on a lesion; further hits on it are left out of
          // the fit (they are neither nodules of their own nor false positives).
          int positives = 0;
          std::vector<bool> found(r.truth.size(), false);
          for (const auto& f : r.result.candidates) {
            bool hit = false;
            bool repeat = false;
            for (std::size_t t = 0; t < r.truth.size(); ++t) {
              if (hits({f.center_lps, 0.0, 0.0}, r.truth[t])) {
                (found[t] ? repeat : hit) = true;
                found[t] = true;
              }
            }
            if (repeat && !hit) {
              continue;
            }
            x.push_back(modelFeatures(f));
            y.push_back(hit ? 1 : 0);
            positives += hit ? 1 : 0;
          }
          std::printf("train seed %llu %-9s %-9s: %zu candidates, %d on nodules, %.1f s\n",
                      static_cast<unsigned long long>(c.subsolid ? seed + 1000 : seed),
                      effects.c_str(), subsolid ? "sub-solid" : "default",
                      r.result.candidates.size(), positives, r.ms / 1000.0);
        }
      }
      FitReport rep;
      model = NoduleModel::fit(x, y, l2, &rep);
      model.provenance =
          "idv-fit-nodule-model --train " + train + " --l2 " + std::to_string(l2) +
          " (thorax phantoms 512x512x160: 20 nodules on the seed, the 13 sub-solid ones on seed + "
          "1000; effects none and noise,pve)";
      std::printf("fit: %zu samples, %d iterations, %s, log loss %.4f\n", x.size(), rep.iterations,
                  rep.converged ? "converged" : "iteration cap", rep.log_loss);
      for (std::size_t i = 0; i < model.names.size(); ++i) {
        std::printf("  %-20s w=%+.3f\n", model.names[i].c_str(), model.weights[i]);
      }
      if (!out.empty()) {
        StagedPath staged(out);
        std::ofstream(staged.temp()) << model.toJson().dump(2) << '\n';
        staged.commit();
      }
    } else {
      model = NoduleModel::readFile(evaluate);
    }
    o.model = model;
    if (!froc_csv.empty()) {
      std::ofstream(froc_csv, std::ios::trunc)
          << "effects,class,threshold,fp_per_scan,sensitivity\n";
    }
    for (const std::string effects : {"none", "noise,pve"}) {
      // Both sets of each test seed: the default phantom and the sub-solid one; one operating
      // point per FP rate over all of them, sensitivity per class.
      std::vector<ScanOutcome> scans;
      std::vector<Case> cases;
      double ms = 0.0;
      for (const auto seed : parseSeeds(test)) {
        for (const bool subsolid : {false, true}) {
          const Case c{seed, effects, false, subsolid};
          const Run r = detect(c, o);
          if (verbose) {
            dump(r, c);
          }
          scans.push_back(outcome(r));
          cases.push_back(c);
          ms += r.ms;
        }
      }
      std::printf("test %-9s (%zu scans, %.1f s per scan)\n", effects.c_str(), scans.size(),
                  ms / 1000.0 / static_cast<double>(scans.size()));
      std::printf("  %-16s %s\n", "class", "sensitivity at 0.5 / 1 / 2 / 4 / 8 FP per scan");
      for (const auto& [name, target] : targetClasses()) {
        const auto curve = frocCurve(scans, target);
        std::printf("  %-16s", name);
        for (const double fp : {0.5, 1.0, 2.0, 4.0, 8.0}) {
          const FrocPoint p = operatingPoint(curve, fp);
          std::printf(" %.3f (%d/%d)", p.sensitivity, p.hits, p.targets);
        }
        std::printf("\n");
        if (!froc_csv.empty()) {
          std::ofstream csv(froc_csv, std::ios::app);
          for (const auto& p : curve) {
            csv << '"' << effects << "\"," << name << ',' << p.threshold << ',' << p.fp_per_scan
                << ',' << p.sensitivity << '\n';
          }
        }
      }
      // What the 2 FP/scan operating point misses, and the best candidate on it.
      const FrocPoint at2 = operatingPoint(frocCurve(scans, anyTarget), 2.0);
      for (std::size_t n = 0; n < scans.size(); ++n) {
        for (const auto& t : scans[n].truth) {
          double best = -1.0;
          for (const auto& c : scans[n].candidates) {
            if (hits(c, t)) {
              best = std::max(best, c.probability);
            }
          }
          if (anyTarget(t) && best < at2.threshold) {
            std::printf("  missed: %s seed %llu %s %s %s %.1f mm (best candidate p=%.3f)\n",
                        cases[n].subsolid ? "sub-solid" : "default",
                        static_cast<unsigned long long>(cases[n].seed), t.name.c_str(),
                        std::string(toString(t.type)).c_str(), t.context.c_str(), t.diameter_mm,
                        best);
          }
        }
      }
      auto err = diameterErrors(scans, solidTarget, at2.threshold);
      std::sort(err.begin(), err.end());
      std::printf("  solid diameter error at 2 FP/scan: median %.2f mm (n=%zu)\n",
                  err.empty() ? 0.0 : err[err.size() / 2], err.size());
    }
  } catch (const std::exception& e) {
    std::cerr << "idv-fit-nodule-model: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
