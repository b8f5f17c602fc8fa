// The Lung-RADS v2022 baseline table (ACR Lung-RADS v2022, categories 1-4B by nodule type and
// mean diameter, rounded to one decimal): each threshold tested on both sides.
#include <gtest/gtest.h>

#include "idv/reading/LungRads.h"

namespace idv::reading {
namespace {

Finding nodule(FindingType type, double long_mm, double short_mm, double solid_long = 0.0,
               double solid_short = 0.0) {
  Finding f;
  f.id = "N";
  f.type = type;
  f.long_axis.length_mm = long_mm;
  f.short_axis.length_mm = short_mm;
  f.solid_long_axis.length_mm = solid_long;
  f.solid_short_axis.length_mm = solid_short;
  return f;
}

std::string category(const Finding& f) {
  return std::string(toString(categorize(f).category));
}

TEST(LungRads, SolidThresholdsAt6And8And15Millimetres) {
  using T = FindingType;
  EXPECT_EQ(category(nodule(T::Solid, 6.0, 5.8)), "2");  // mean 5.9
  EXPECT_EQ(category(nodule(T::Solid, 6.0, 6.0)), "3");
  EXPECT_EQ(category(nodule(T::Solid, 8.0, 7.8)), "3");  // 7.9
  EXPECT_EQ(category(nodule(T::Solid, 8.0, 8.0)), "4A");
  EXPECT_EQ(category(nodule(T::Solid, 15.0, 14.8)), "4A");  // 14.9
  EXPECT_EQ(category(nodule(T::Solid, 16.0, 14.0)), "4B");  // 15.0
  // The mean is rounded to one decimal before the threshold: 5.96 -> 6.0.
  EXPECT_EQ(categorize(nodule(T::Solid, 6.02, 5.9)).mean_diameter_mm, 6.0);
  EXPECT_EQ(category(nodule(T::Solid, 6.02, 5.9)), "3");
  EXPECT_EQ(category(nodule(T::Solid, 6.0, 5.88)), "2");  // 5.94 -> 5.9
}

TEST(LungRads, PartSolidByTotalSizeThenSolidComponent) {
  using T = FindingType;
  EXPECT_EQ(category(nodule(T::PartSolid, 6.0, 5.8, 3.0, 2.0)), "2");    // total 5.9
  EXPECT_EQ(category(nodule(T::PartSolid, 6.0, 6.0, 3.0, 2.0)), "3");    // solid 2.5
  EXPECT_EQ(category(nodule(T::PartSolid, 20.0, 14.0, 6.0, 5.8)), "3");  // solid 5.9
  EXPECT_EQ(category(nodule(T::PartSolid, 20.0, 14.0, 6.0, 6.0)), "4A");
  EXPECT_EQ(category(nodule(T::PartSolid, 20.0, 14.0, 8.0, 7.8)), "4A");  // solid 7.9
  EXPECT_EQ(category(nodule(T::PartSolid, 20.0, 14.0, 9.0, 7.0)), "4B");  // solid 8.0
  // A part-solid nodule whose solid component was not measured counts as solid < 6 mm.
  EXPECT_EQ(category(nodule(T::PartSolid, 12.0, 10.0)), "3");
}

TEST(LungRads, NonSolidAt30Millimetres) {
  using T = FindingType;
  EXPECT_EQ(category(nodule(T::GroundGlass, 30.0, 29.8)), "2");  // 29.9
  EXPECT_EQ(category(nodule(T::GroundGlass, 32.0, 28.0)), "3");  // 30.0
}

TEST(LungRads, TheScanTakesItsMostSuspiciousNodule) {
  using T = FindingType;
  const LungRadsSuggestion none = suggestLungRads({});
  EXPECT_EQ(toString(none.category), "1");
  EXPECT_TRUE(none.nodules.empty());
  const LungRadsSuggestion s =
      suggestLungRads({nodule(T::Solid, 5.0, 4.0), nodule(T::GroundGlass, 31.0, 30.0),
                       nodule(T::Solid, 10.0, 9.0), nodule(T::PartSolid, 7.0, 6.0, 2.0, 2.0)});
  EXPECT_EQ(toString(s.category), "4A");
  ASSERT_EQ(s.nodules.size(), 4u);
  EXPECT_EQ(toString(s.nodules[1].category), "3");
  EXPECT_EQ(s.nodules[2].reason, "solid >= 8 and < 15 mm");
  EXPECT_NE(s.management.find("3-month LDCT"), std::string::npos);
  // Unmeasured axes: the equivalent diameter stands in.
  Finding f = nodule(T::Solid, 0.0, 0.0);
  f.diameter_mm = 9.04;
  EXPECT_EQ(categorize(f).mean_diameter_mm, 9.0);
  EXPECT_EQ(category(f), "4A");
}

}  // namespace
}  // namespace idv::reading
