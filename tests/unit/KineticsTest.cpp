#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idv/breast/Kinetics.h"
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
    const auto a = breast::assessKinetics(t, s);
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(breast::toString(a->type), toString(k)) << toString(k);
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

/// The type of a 4-phase curve, "" when there is none.
std::string typeOf(const std::vector<double>& t, const std::vector<double>& s) {
  const auto a = breast::assessKinetics(t, s);
  return a ? std::string(breast::toString(a->type)) : std::string();
}

TEST(Kinetics, ClassifierBoundariesAreTenPercent) {
  const std::vector<double> t{0, 75, 150, 300};
  EXPECT_EQ(typeOf(t, {100, 200, 200, 221}), "persistent");
  EXPECT_EQ(typeOf(t, {100, 200, 200, 219}), "plateau");
  EXPECT_EQ(typeOf(t, {100, 200, 200, 181}), "plateau");
  EXPECT_EQ(typeOf(t, {100, 200, 200, 179}), "washout");
  // Too few phases or no baseline: no type rather than a guess from noise.
  EXPECT_EQ(typeOf({0, 60}, {1, 2}), "");
  EXPECT_EQ(typeOf(t, {0, 200, 200, 179}), "");
  EXPECT_EQ(typeOf(t, {-5, 200, 200, 179}), "");
}

TEST(Kinetics, InitialRateAndPeakFollowTheInitialWindow) {
  const std::vector<double> t{0, 75, 150, 225, 300};
  // The peak is the largest signal within 150 s: phase 2 here, not the later phase 3.
  auto a = breast::assessKinetics(t, std::vector<double>{100, 160, 180, 250, 240});
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->peak_phase, 2U);
  EXPECT_NEAR(a->initial_enhancement, 0.8, 1e-12);
  EXPECT_EQ(a->initial, breast::InitialRate::Medium);
  EXPECT_NEAR(a->delayed_change, 240.0 / 180.0 - 1.0, 1e-12);
  EXPECT_EQ(a->type, breast::CurveType::Persistent);
  a = breast::assessKinetics(t, std::vector<double>{100, 149, 149, 149, 149});
  EXPECT_EQ(a->initial, breast::InitialRate::Slow);
  a = breast::assessKinetics(t, std::vector<double>{100, 150, 150, 150, 150});
  EXPECT_EQ(a->initial, breast::InitialRate::Medium);
  a = breast::assessKinetics(t, std::vector<double>{100, 201, 150, 150, 150});
  EXPECT_EQ(a->initial, breast::InitialRate::Fast);
  EXPECT_EQ(a->type, breast::CurveType::Washout);
  // Still rising at the last phase, inside the window: persistent.
  a = breast::assessKinetics(std::vector<double>{0, 60, 120}, std::vector<double>{100, 150, 170});
  EXPECT_EQ(a->type, breast::CurveType::Persistent);
}

}  // namespace
}  // namespace idv::phantoms
