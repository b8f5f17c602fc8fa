// Eigenvalues of a real symmetric 3x3 matrix (a Hessian in HU/mm^2), closed form: the
// trigonometric solution of the characteristic cubic (Smith 1961), in double precision.
// Degenerate spectra (two or three equal eigenvalues, the zero matrix) are normal cases: the
// acos argument is clamped and a vanishing deviatoric part returns the triple root exactly.
// Accuracy: near a double root (acos of +-1) about sqrt(machine epsilon), i.e. 1e-8, relative
// to the largest eigenvalue; elsewhere a few ulps.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace idv::detection {

/// Upper triangle of a symmetric matrix.
struct SymMat3 {
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
};

/// Eigenvalues ordered by magnitude, |l1| >= |l2| >= |l3| (the blob-measure convention);
/// for equal magnitudes the negative one comes first.
struct Eigenvalues3 {
  double l1 = 0.0, l2 = 0.0, l3 = 0.0;
};

/// Eigenvalues in ascending order (a <= b <= c).
inline std::array<double, 3> eigenvaluesAscending(const SymMat3& m) {
  const double p1 = m.xy * m.xy + m.xz * m.xz + m.yz * m.yz;
  const double q = (m.xx + m.yy + m.zz) / 3.0;
  const double dxx = m.xx - q;
  const double dyy = m.yy - q;
  const double dzz = m.zz - q;
  const double p2 = dxx * dxx + dyy * dyy + dzz * dzz + 2.0 * p1;
  const double scale = std::max({std::abs(m.xx), std::abs(m.yy), std::abs(m.zz), std::abs(m.xy),
                                 std::abs(m.xz), std::abs(m.yz)});
  // A deviatoric part below rounding of the largest entry: three equal eigenvalues.
  if (p2 <= 1e-28 * scale * scale || p2 == 0.0) {
    return {q, q, q};
  }
  const double p = std::sqrt(p2 / 6.0);
  // B = (A - qI) / p; r = det(B) / 2, in [-1, 1] up to rounding.
  const double bxx = dxx / p;
  const double byy = dyy / p;
  const double bzz = dzz / p;
  const double bxy = m.xy / p;
  const double bxz = m.xz / p;
  const double byz = m.yz / p;
  const double det =
      bxx * (byy * bzz - byz * byz) - bxy * (bxy * bzz - byz * bxz) + bxz * (bxy * byz - byy * bxz);
  const double r = std::clamp(det / 2.0, -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  const double hi = q + 2.0 * p * std::cos(phi);
  const double lo = q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0);
  const double mid = 3.0 * q - hi - lo;
  return {lo, std::clamp(mid, lo, hi), hi};
}

/// Eigenvalues ordered by decreasing magnitude.
inline Eigenvalues3 eigenvaluesByMagnitude(const SymMat3& m) {
  std::array<double, 3> v = eigenvaluesAscending(m);
  std::sort(v.begin(), v.end(), [](double a, double b) {
    const double ma = std::abs(a);
    const double mb = std::abs(b);
    return ma != mb ? ma > mb : a < b;
  });
  return {v[0], v[1], v[2]};
}

/// True when the matrix is negative definite (all eigenvalues < 0), by Sylvester's criterion
/// on -m; much cheaper than the eigenvalues and exact in sign up to rounding.
inline bool negativeDefinite(const SymMat3& m) {
  if (m.xx >= 0.0) {
    return false;
  }
  const double minor2 = m.xx * m.yy - m.xy * m.xy;
  if (minor2 <= 0.0) {
    return false;
  }
  const double det = m.xx * (m.yy * m.zz - m.yz * m.yz) - m.xy * (m.xy * m.zz - m.yz * m.xz) +
                     m.xz * (m.xy * m.yz - m.yy * m.xz);
  return det < 0.0;
}

}  // namespace idv::detection
