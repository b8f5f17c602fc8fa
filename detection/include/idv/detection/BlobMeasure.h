// Local shape measures from Hessian eigenvalues (Li, Sone and Doi 2003, "Selective enhancement
// filters for nodules, vessels, and airway walls in two- and three-dimensional CT scans"),
// with |l1| >= |l2| >= |l3| and bright structures on a dark background (l < 0 across them):
//   dot   z_d = |l3|^2 / |l1|             if l1, l2, l3 < 0   (blob: all three large and equal)
//   line  z_l = |l2| (|l2| - |l3|) / |l1| if l1, l2 < 0        (tube: two large, one small)
//   plane z_p = |l1| - |l2|               if l1 < 0            (plate: one large)
// and 0 otherwise. Each is in the Hessian's units (HU/mm^2); scale-normalised by sigma^2 they
// are in HU. Unlike Frangi-type objectness, the dot measure is exactly 0 for an ideal tube
// (l3 = 0) and an ideal plate, so vessels and fissures do not look like nodules; we chose it
// over ITK's objectness for that margin. The zero matrix gives 0 everywhere (no division).
#pragma once

#include <cmath>

#include "idv/detection/SymmetricEigen.h"

namespace idv::detection {

enum class LocalShape { Flat, Blob, Tube, Plate };

inline double dotMeasure(const Eigenvalues3& e) {
  if (!(e.l1 < 0.0 && e.l2 < 0.0 && e.l3 < 0.0)) {
    return 0.0;
  }
  return e.l3 * e.l3 / std::abs(e.l1);
}

inline double lineMeasure(const Eigenvalues3& e) {
  if (!(e.l1 < 0.0 && e.l2 < 0.0)) {
    return 0.0;
  }
  return std::abs(e.l2) * (std::abs(e.l2) - std::abs(e.l3)) / std::abs(e.l1);
}

inline double planeMeasure(const Eigenvalues3& e) {
  if (!(e.l1 < 0.0)) {
    return 0.0;
  }
  return std::abs(e.l1) - std::abs(e.l2);
}

/// The largest of the three measures decides; Flat when all are zero or |l1| <= flat_tol.
inline LocalShape classifyShape(const Eigenvalues3& e, double flat_tol = 0.0) {
  if (std::abs(e.l1) <= flat_tol) {
    return LocalShape::Flat;
  }
  const double d = dotMeasure(e);
  const double l = lineMeasure(e);
  const double p = planeMeasure(e);
  if (d == 0.0 && l == 0.0 && p == 0.0) {
    return LocalShape::Flat;
  }
  if (d >= l && d >= p) {
    return LocalShape::Blob;
  }
  return l >= p ? LocalShape::Tube : LocalShape::Plate;
}

}  // namespace idv::detection
