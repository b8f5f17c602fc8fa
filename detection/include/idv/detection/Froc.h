// Free-response ROC of a detector against ground truth: a candidate hits a lesion when its
// centre lies within max(lesion radius, 3 mm) of the lesion's centre (LPS mm); a candidate
// that hits no lesion of any kind is a false positive; further hits on an already found
// lesion are neither. Sensitivity counts only the target lesions (a filter), false positives
// are per scan.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "idv/core/Finding.h"

namespace idv::detection {

struct TruthLesion {
  std::string name;
  Vec3 center_lps{};
  double diameter_mm = 0.0;
  FindingType type = FindingType::Solid;
  std::string context;  ///< isolated | juxta-vascular | juxta-pleural
};

struct ScoredCandidate {
  Vec3 center_lps{};
  double probability = 0.0;
  double diameter_mm = 0.0;
};

struct ScanOutcome {
  std::vector<ScoredCandidate> candidates;
  std::vector<TruthLesion> truth;
};

struct FrocPoint {
  double threshold = 0.0;    ///< candidates with probability >= threshold count
  double sensitivity = 0.0;  ///< hits / targets (0 when there are no targets)
  double fp_per_scan = 0.0;
  int hits = 0;
  int targets = 0;
};

using LesionFilter = std::function<bool(const TruthLesion&)>;

bool hits(const ScoredCandidate& c, const TruthLesion& t);

/// The curve, from the highest threshold down to the lowest (one point per distinct probability).
std::vector<FrocPoint> frocCurve(const std::vector<ScanOutcome>& scans, const LesionFilter& target);

/// Best sensitivity at no more than `fp_per_scan` false positives per scan.
FrocPoint operatingPoint(const std::vector<FrocPoint>& curve, double fp_per_scan);

/// For each target lesion found at `threshold`: |diameter of the most probable hit - truth|.
std::vector<double> diameterErrors(const std::vector<ScanOutcome>& scans,
                                   const LesionFilter& target, double threshold);

}  // namespace idv::detection
