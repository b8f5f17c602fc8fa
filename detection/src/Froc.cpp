#include "idv/detection/Froc.h"

#include <algorithm>
#include <cmath>

namespace idv::detection {

bool hits(const ScoredCandidate& c, const TruthLesion& t) {
  const double r = std::max(0.5 * t.diameter_mm, 3.0);
  const Vec3 d = c.center_lps - t.center_lps;
  return dot(d, d) <= r * r;
}

namespace {

/// Hits and false positives of one scan at a threshold.
void countScan(const ScanOutcome& s, const LesionFilter& target, double threshold, int& hitCount,
               int& targets, int& fps) {
  std::vector<bool> found(s.truth.size(), false);
  for (const ScoredCandidate& c : s.candidates) {
    if (c.probability < threshold) {
      continue;
    }
    bool any = false;
    for (std::size_t t = 0; t < s.truth.size(); ++t) {
      if (hits(c, s.truth[t])) {
        any = true;
        found[t] = true;
      }
    }
    fps += any ? 0 : 1;
  }
  for (std::size_t t = 0; t < s.truth.size(); ++t) {
    if (target(s.truth[t])) {
      ++targets;
      hitCount += found[t] ? 1 : 0;
    }
  }
}

}  // namespace

std::vector<FrocPoint> frocCurve(const std::vector<ScanOutcome>& scans,
                                 const LesionFilter& target) {
  std::vector<double> thresholds;
  for (const ScanOutcome& s : scans) {
    for (const ScoredCandidate& c : s.candidates) {
      thresholds.push_back(c.probability);
    }
  }
  std::sort(thresholds.begin(), thresholds.end(), std::greater<>());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
  std::vector<FrocPoint> curve;
  for (const double t : thresholds) {
    FrocPoint p;
    p.threshold = t;
    int fps = 0;
    for (const ScanOutcome& s : scans) {
      countScan(s, target, t, p.hits, p.targets, fps);
    }
    p.sensitivity = p.targets > 0 ? static_cast<double>(p.hits) / p.targets : 0.0;
    p.fp_per_scan =
        scans.empty() ? 0.0 : static_cast<double>(fps) / static_cast<double>(scans.size());
    curve.push_back(p);
  }
  return curve;
}

FrocPoint operatingPoint(const std::vector<FrocPoint>& curve, double fp_per_scan) {
  FrocPoint best;
  best.threshold = 1.0;
  bool have = false;
  for (const FrocPoint& p : curve) {
    if (p.fp_per_scan <= fp_per_scan && (!have || p.sensitivity > best.sensitivity)) {
      best = p;
      have = true;
    }
  }
  return best;
}

std::vector<double> diameterErrors(const std::vector<ScanOutcome>& scans,
                                   const LesionFilter& target, double threshold) {
  std::vector<double> errors;
  for (const ScanOutcome& s : scans) {
    for (const TruthLesion& t : s.truth) {
      if (!target(t)) {
        continue;
      }
      const ScoredCandidate* best = nullptr;
      for (const ScoredCandidate& c : s.candidates) {
        if (c.probability >= threshold && hits(c, t) &&
            (best == nullptr || c.probability > best->probability)) {
          best = &c;
        }
      }
      if (best != nullptr) {
        errors.push_back(std::abs(best->diameter_mm - t.diameter_mm));
      }
    }
  }
  return errors;
}

}  // namespace idv::detection
