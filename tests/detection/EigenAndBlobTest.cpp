// The eigen-solver and the blob measures on the degenerate and ideal cases: finite,
// correctly ordered, correctly classified.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "idv/detection/BlobMeasure.h"
#include "idv/detection/SymmetricEigen.h"

namespace idv::detection {
namespace {

TEST(SymmetricEigen, ThreeEqualEigenvaluesOfASphere) {
  const SymMat3 m{-2.5, 0.0, 0.0, -2.5, 0.0, -2.5};
  const auto e = eigenvaluesByMagnitude(m);
  EXPECT_DOUBLE_EQ(e.l1, -2.5);
  EXPECT_DOUBLE_EQ(e.l2, -2.5);
  EXPECT_DOUBLE_EQ(e.l3, -2.5);
  EXPECT_EQ(classifyShape(e), LocalShape::Blob);
  EXPECT_DOUBLE_EQ(dotMeasure(e), 2.5);
}

TEST(SymmetricEigen, ZeroMatrixIsFlatWithoutDivision) {
  const auto e = eigenvaluesByMagnitude(SymMat3{});
  EXPECT_EQ(e.l1, 0.0);
  EXPECT_EQ(e.l2, 0.0);
  EXPECT_EQ(e.l3, 0.0);
  EXPECT_EQ(dotMeasure(e), 0.0);
  EXPECT_EQ(lineMeasure(e), 0.0);
  EXPECT_EQ(planeMeasure(e), 0.0);
  EXPECT_EQ(classifyShape(e), LocalShape::Flat);
}

TEST(SymmetricEigen, IdealPlaneAndLine) {
  // A bright plate across z: one large negative eigenvalue.
  // A double root through acos near +-1 is accurate to about sqrt(eps) of the largest value.
  const auto plate = eigenvaluesByMagnitude(SymMat3{0.0, 0.0, 0.0, 0.0, 0.0, -4.0});
  EXPECT_NEAR(plate.l1, -4.0, 4e-7);
  EXPECT_NEAR(plate.l2, 0.0, 4e-7);
  EXPECT_NEAR(plate.l3, 0.0, 4e-7);
  EXPECT_EQ(dotMeasure(plate), 0.0);
  EXPECT_NEAR(lineMeasure(plate), 0.0, 1e-6);
  EXPECT_NEAR(planeMeasure(plate), 4.0, 1e-6);
  EXPECT_EQ(classifyShape(plate), LocalShape::Plate);
  // A bright tube along t = (0, sin a, cos a): H = -3 (I - t t^T), two equal eigenvalues.
  const double c = std::cos(0.5236);
  const double s = std::sin(0.5236);
  const SymMat3 tube{-3.0, 0.0, 0.0, -3.0 * (1.0 - s * s), 3.0 * s * c, -3.0 * (1.0 - c * c)};
  const auto line = eigenvaluesByMagnitude(tube);
  EXPECT_NEAR(line.l1, -3.0, 1e-12);
  EXPECT_NEAR(line.l2, -3.0, 1e-12);
  EXPECT_NEAR(line.l3, 0.0, 1e-12);
  EXPECT_EQ(dotMeasure(line), 0.0);  // l3 = 0 is not negative: no blob response on a vessel
  EXPECT_NEAR(lineMeasure(line), 3.0, 1e-12);
  EXPECT_EQ(classifyShape(line), LocalShape::Tube);
}

TEST(SymmetricEigen, RotatedDegenerateSpectrumStaysExact) {
  // diag(-1, -1, -5) rotated: the double root must not turn into NaN through acos.
  const double a = 0.3;
  const double c = std::cos(a);
  const double s = std::sin(a);
  // R = rotation about x; M = R diag R^T
  const double l[3] = {-1.0, -1.0, -5.0};
  const SymMat3 m{l[0],
                  0.0,
                  0.0,
                  c * c * l[1] + s * s * l[2],
                  c * s * (l[1] - l[2]),
                  s * s * l[1] + c * c * l[2]};
  const auto e = eigenvaluesAscending(m);
  EXPECT_NEAR(e[0], -5.0, 1e-12);
  EXPECT_NEAR(e[1], -1.0, 1e-12);
  EXPECT_NEAR(e[2], -1.0, 1e-12);
}

TEST(SymmetricEigen, RandomMatricesKeepTraceAndDeterminantAndOrder) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int n = 0; n < 2000; ++n) {
    const SymMat3 m{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    const auto a = eigenvaluesAscending(m);
    ASSERT_TRUE(std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]));
    EXPECT_LE(a[0], a[1]);
    EXPECT_LE(a[1], a[2]);
    const double trace = m.xx + m.yy + m.zz;
    const double det = m.xx * (m.yy * m.zz - m.yz * m.yz) - m.xy * (m.xy * m.zz - m.yz * m.xz) +
                       m.xz * (m.xy * m.yz - m.yy * m.xz);
    EXPECT_NEAR(a[0] + a[1] + a[2], trace, 1e-9 * 300.0);
    EXPECT_NEAR(a[0] * a[1] * a[2], det, 1e-8 * 1e6);
    const auto b = eigenvaluesByMagnitude(m);
    EXPECT_GE(std::abs(b.l1), std::abs(b.l2));
    EXPECT_GE(std::abs(b.l2), std::abs(b.l3));
    EXPECT_EQ(negativeDefinite(m), a[2] < 0.0);
  }
}

TEST(BlobMeasure, DarkBlobsAndSaddlesGiveNoResponse) {
  EXPECT_EQ(dotMeasure({3.0, 2.0, 1.0}), 0.0);    // dark blob (minimum)
  EXPECT_EQ(dotMeasure({-3.0, 2.0, -1.0}), 0.0);  // saddle
  EXPECT_DOUBLE_EQ(dotMeasure({-4.0, -2.0, -1.0}), 0.25);
}

}  // namespace
}  // namespace idv::detection
