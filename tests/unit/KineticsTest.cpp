#include <vector>

#include <gtest/gtest.h>

#include "idv/phantoms/Kinetics.h"

namespace idv::phantoms {
namespace {

std::vector<double> sample(const KineticCurve& c, const std::vector<double>& t, double s0) {
  std::vector<double> s;
  for (double x : t) {
    s.push_back(s0 * (1.0 + c.relative(x)));
  }
  return s;
}

TEST(Kinetics, TypicalCurvesClassifyAsTheirType) {
  const std::vector<double> t{0, 75, 150, 225, 300, 375};
  for (KineticType k : {KineticType::Persistent, KineticType::Plateau, KineticType::Washout}) {
    const auto s = sample(KineticCurve::typical(k, 1.5), t, 300.0);
    EXPECT_EQ(classifyCurve(t, s), k) << toString(k);
  }
}

TEST(Kinetics, NoEnhancementBeforeArrivalAndRoundTripNames) {
  const KineticCurve c = KineticCurve::typical(KineticType::Washout, 1.0);
  EXPECT_EQ(c.relative(0.0), 0.0);
  EXPECT_EQ(c.relative(c.arrival_s), 0.0);
  EXPECT_GT(c.relative(60.0), 0.5);
  EXPECT_EQ(kineticFromString(toString(KineticType::Plateau)), KineticType::Plateau);
  EXPECT_FALSE(kineticFromString("fast").has_value());
}

TEST(Kinetics, ClassifierBoundariesAreTenPercent) {
  const std::vector<double> t{0, 75, 150, 300};
  EXPECT_EQ(classifyCurve(t, std::vector<double>{100, 200, 200, 221}), KineticType::Persistent);
  EXPECT_EQ(classifyCurve(t, std::vector<double>{100, 200, 200, 219}), KineticType::Plateau);
  EXPECT_EQ(classifyCurve(t, std::vector<double>{100, 200, 200, 181}), KineticType::Plateau);
  EXPECT_EQ(classifyCurve(t, std::vector<double>{100, 200, 200, 179}), KineticType::Washout);
  // Too few phases: a defined answer, not a guess from noise.
  EXPECT_EQ(classifyCurve(std::vector<double>{0, 60}, std::vector<double>{1, 2}),
            KineticType::Plateau);
}

}  // namespace
}  // namespace idv::phantoms
