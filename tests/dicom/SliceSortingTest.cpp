#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include <gtest/gtest.h>

#include "idv/core/Errors.h"
#include "idv/dicom/ImageHeader.h"
#include "idv/dicom/SliceSorting.h"

namespace idv::dicom {
namespace {

std::vector<FrameInfo> axialStack(const std::vector<double>& zs) {
  std::vector<FrameInfo> frames;
  for (double z : zs) {
    FrameInfo f;
    f.file = "z" + std::to_string(z);
    f.position = {-10.0, -20.0, z};
    f.rows = 4;
    f.columns = 5;
    f.row_spacing = 0.5;
    f.col_spacing = 0.6;
    frames.push_back(f);
  }
  return frames;
}

std::vector<std::size_t> all(const std::vector<FrameInfo>& f) {
  std::vector<std::size_t> v(f.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = i;
  return v;
}

TEST(SliceSorting, OrdersByPositionAlongTheNormalNotByInput) {
  const auto frames = axialStack({7.5, 0.0, 5.0, 2.5});
  const SortedStack s = sortStack(frames, all(frames));
  EXPECT_EQ(s.order, (std::vector<std::size_t>{1, 3, 2, 0}));
  EXPECT_DOUBLE_EQ(s.geometry.spacing()[2], 2.5);
  EXPECT_EQ(s.geometry.size(), (Size3{5, 4, 4}));
  EXPECT_DOUBLE_EQ(s.geometry.spacing()[0], 0.6);  // column spacing runs along i
  EXPECT_DOUBLE_EQ(s.geometry.origin()[2], 0.0);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_FALSE(s.resampled);
}

TEST(SliceSorting, ReversedNormalStillGivesIncreasingK) {
  // Feet-first style: row x column points to -z, so k grows as z falls.
  auto frames = axialStack({0.0, 2.0, 4.0});
  for (auto& f : frames) {
    f.col = {0, -1, 0};
  }
  const SortedStack s = sortStack(frames, all(frames));
  EXPECT_EQ(s.order, (std::vector<std::size_t>{2, 1, 0}));
  EXPECT_NEAR(s.geometry.sliceNormal()[2], -1.0, 1e-12);
}

TEST(SliceSorting, MissingSliceIsReportedWithPositionsAndInterpolated) {
  const auto frames = axialStack({0.0, 2.0, 6.0, 8.0});
  const SortedStack s = sortStack(frames, all(frames));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("1 missing slice(s) between 2 and 6 mm"), std::string::npos)
      << s.warnings[0];
  ASSERT_EQ(s.recipes.size(), 5u);
  EXPECT_EQ(s.recipes[2].a, 1u);
  EXPECT_EQ(s.recipes[2].b, 2u);
  EXPECT_DOUBLE_EQ(s.recipes[2].weight, 0.5);
  EXPECT_TRUE(s.resampled);
}

TEST(SliceSorting, IrregularSpacingIsReportedAndResampledKeepingFirstAndLastSlice) {
  const auto frames = axialStack({0.0, 2.0, 4.0, 6.7, 8.7, 10.7});
  const SortedStack s = sortStack(frames, all(frames));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("irregular slice spacing: 2.7 mm between positions 4 and 6.7"),
            std::string::npos)
      << s.warnings[0];
  EXPECT_TRUE(s.irregular);
  // Five steps of about the median (2 mm) from 0 to 10.7 mm: 2.14 mm, last slice in place.
  EXPECT_DOUBLE_EQ(s.geometry.spacing()[2], 10.7 / 5.0);
  EXPECT_NEAR(s.geometry.indexToLps(Index3{0, 0, 5})[2], 10.7, 1e-12);
  EXPECT_EQ(s.recipes.back().a, 5u);
  EXPECT_EQ(s.recipes.back().weight, 0.0);
}

/// `count` slices `step` mm apart along the normal of an oblique orientation (rotated 20 degrees
/// about x and 10 about z), positions written to `decimals` digits after the point.
std::vector<FrameInfo> roundedObliqueStack(int count, double step, int decimals,
                                           const std::vector<int>& skip = {}) {
  const double a = 20.0 * std::numbers::pi / 180.0;
  const double b = 10.0 * std::numbers::pi / 180.0;
  const Vec3 row{std::cos(b), std::sin(b), 0.0};
  const Vec3 col0{-std::sin(b), std::cos(b), 0.0};
  const Vec3 col = normalized(std::cos(a) * col0 + std::sin(a) * Vec3{0, 0, 1});
  const Vec3 n = normalized(cross(row, col));
  const double unit = std::pow(10.0, -decimals);
  std::vector<FrameInfo> frames;
  for (int k = 0; k < count; ++k) {
    if (std::find(skip.begin(), skip.end(), k) != skip.end()) {
      continue;
    }
    FrameInfo f = axialStack({0.0}).front();
    f.row = row;
    f.col = col;
    const Vec3 p = Vec3{-101.37, 23.81, -250.06} + (step * k) * n;
    for (int c = 0; c < 3; ++c) {
      f.position[c] = std::round(p[c] / unit) * unit;
      f.position_quantum[c] = unit;
    }
    frames.push_back(f);
  }
  return frames;
}

/// The least-squares slope of depth along n against the slice number (slice numbers given).
double fittedSlope(const std::vector<FrameInfo>& frames, const std::vector<double>& number) {
  const Vec3 n = normalized(cross(frames[0].row, frames[0].col));
  double mx = 0.0;
  double my = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    mx += number[i];
    my += dot(frames[i].position, n);
  }
  mx /= static_cast<double>(frames.size());
  my /= static_cast<double>(frames.size());
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    sxy += (number[i] - mx) * (dot(frames[i].position, n) - my);
    sxx += (number[i] - mx) * (number[i] - mx);
  }
  return sxy / sxx;
}

TEST(SliceSorting, PositionsRoundedToATenthOnAnObliqueGridAreRegular) {
  const auto frames = roundedObliqueStack(60, 1.25, 1);
  std::vector<double> number(frames.size());
  std::iota(number.begin(), number.end(), 0.0);
  const double slope = fittedSlope(frames, number);
  const SortedStack s = sortStack(frames, all(frames));
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  EXPECT_FALSE(s.resampled);
  EXPECT_FALSE(s.irregular);
  EXPECT_EQ(s.tilt_deg, 0.0);
  EXPECT_EQ(s.geometry.size().z, 60);
  EXPECT_NEAR(s.geometry.spacing()[2], slope, 1e-12);
  EXPECT_NEAR(s.geometry.spacing()[2], 1.25, 5e-4);
  for (std::size_t k = 0; k < s.recipes.size(); ++k) {
    EXPECT_EQ(s.recipes[k].a, k);
    EXPECT_EQ(s.recipes[k].weight, 0.0);
  }
  // The rounding is real: single gaps stray far from 1.25 mm (what the median rule judged).
  const Vec3 n = s.geometry.sliceNormal();
  double worstGap = 0.0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    worstGap =
        std::max(worstGap, std::abs(dot(frames[i].position - frames[i - 1].position, n) - 1.25));
  }
  EXPECT_GT(worstGap, 0.05);
  EXPECT_GT(s.max_residual_mm, 0.02);
}

TEST(SliceSorting, TheSameRoundedPositionsClaimedExactAreIrregular) {
  // The tolerance comes from the precision written, nothing else: claimed exact, the same
  // positions stray from any grid and are resampled with a warning.
  auto frames = roundedObliqueStack(60, 1.25, 1);
  for (auto& f : frames) {
    f.position_quantum = {0.0, 0.0, 0.0};
  }
  const SortedStack s = sortStack(frames, all(frames));
  EXPECT_TRUE(s.irregular);
  EXPECT_TRUE(s.resampled);
  EXPECT_FALSE(s.warnings.empty());
}

TEST(SliceSorting, AMissingSliceAmongRoundedPositionsIsStillFoundAndTheSpacingFitted) {
  const auto frames = roundedObliqueStack(40, 1.25, 1, {17});
  std::vector<double> number;
  for (int k = 0; k < 40; ++k) {
    if (k != 17) {
      number.push_back(k);
    }
  }
  const SortedStack s = sortStack(frames, all(frames));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("1 missing slice(s) between"), std::string::npos) << s.warnings[0];
  EXPECT_FALSE(s.irregular);
  EXPECT_EQ(s.geometry.size().z, 40);
  EXPECT_NEAR(s.geometry.spacing()[2], fittedSlope(frames, number), 1e-12);
  EXPECT_DOUBLE_EQ(s.recipes[17].weight, 0.5);
  EXPECT_EQ(s.recipes[16].weight, 0.0);
  EXPECT_EQ(s.recipes[18].a, 17u);  // input 17 is slice 18
}

TEST(SliceSorting, OneFourSevenMillimetreStepsStayIrregularEvenWhenRounded) {
  std::vector<double> zs{0.0};
  const double steps[] = {1.0, 4.0, 7.0};
  for (int i = 0; i < 9; ++i) {
    zs.push_back(zs.back() + steps[i % 3]);
  }
  auto frames = axialStack(zs);
  for (auto& f : frames) {
    f.position_quantum = {0.1, 0.1, 0.1};
  }
  const SortedStack s = sortStack(frames, all(frames));
  EXPECT_TRUE(s.irregular);
  EXPECT_TRUE(s.resampled);
  EXPECT_GE(s.warnings.size(), 3u);
  EXPECT_NE(s.warnings[0].find("irregular slice spacing"), std::string::npos) << s.warnings[0];
  const auto last = static_cast<std::int64_t>(s.recipes.size()) - 1;
  EXPECT_NEAR(s.geometry.origin()[2], 0.0, 1e-12);
  EXPECT_NEAR(s.geometry.indexToLps(Index3{0, 0, last})[2], zs.back(), 1e-9);
  EXPECT_EQ(s.recipes.front().weight, 0.0);
  EXPECT_EQ(s.recipes.back().a, frames.size() - 1);
  EXPECT_EQ(s.recipes.back().weight, 0.0);
}

TEST(SliceSorting, ARealTiltIsFoundThroughRoundingAndItsShearIsTheFittedLine) {
  const double tilt = 12.0 * std::numbers::pi / 180.0;
  std::vector<double> zs;
  for (int k = 0; k < 30; ++k) {
    zs.push_back(2.5 * k);
  }
  auto frames = axialStack(zs);
  for (std::size_t s = 0; s < frames.size(); ++s) {
    frames[s].position[1] = std::round((frames[s].position[1] + zs[s] * std::tan(tilt)) * 10) / 10;
    frames[s].position_quantum = {0.1, 0.1, 0.1};
  }
  const SortedStack st = sortStack(frames, all(frames));
  EXPECT_NEAR(st.tilt_deg, 12.0, 0.05);
  ASSERT_EQ(st.warnings.size(), 1u);
  // Shifts grow linearly (no rounding jitter): slice k is sheared by k times slice 1's shift.
  for (std::size_t k = 2; k < st.recipes.size(); ++k) {
    EXPECT_NEAR(st.recipes[k].dv_a, static_cast<double>(k) * st.recipes[1].dv_a, 1e-9);
  }
  EXPECT_NEAR(st.recipes[29].dv_a, 29 * 2.5 * std::tan(tilt) / 0.5, 0.2);
}

TEST(SliceSorting, DecimalQuantumIsTheUnitOfTheLastDigitWritten) {
  EXPECT_DOUBLE_EQ(decimalQuantum("-80.1"), 0.1);
  EXPECT_DOUBLE_EQ(decimalQuantum("12"), 1.0);
  EXPECT_DOUBLE_EQ(decimalQuantum(" -171.699997"), 1e-6);
  EXPECT_DOUBLE_EQ(decimalQuantum("1.5e-3"), 1e-4);
  EXPECT_DOUBLE_EQ(decimalQuantum("2E2"), 100.0);
  EXPECT_EQ(decimalQuantum(""), 0.0);
  EXPECT_EQ(decimalQuantum("-"), 0.0);
}

TEST(SliceSorting, DuplicatePositionsWithoutTemporalKeyAreAnErrorNamingFiles) {
  auto frames = axialStack({0.0, 2.0, 2.0, 4.0});
  frames[2].file = "second.dcm";
  try {
    splitPhases(frames);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate slice position 2 mm"), std::string::npos)
        << e.what();
  }
}

TEST(SliceSorting, PhasesSplitByTheFirstUsableTemporalKeyAndSortByTime) {
  for (const char* key : {"TemporalPositionIdentifier", "TriggerTime", "AcquisitionTime"}) {
    std::vector<FrameInfo> frames;
    for (int phase : {2, 0, 1}) {
      for (double z : {0.0, 3.0, 6.0}) {
        FrameInfo f = axialStack({z}).front();
        if (std::string(key) == "TemporalPositionIdentifier") {
          f.temporal_position = phase + 1;
          f.acquisition_time_s = 3600.0 + 60.0 * phase;
        } else if (std::string(key) == "TriggerTime") {
          f.trigger_time_ms = 1000.0 * 90.0 * phase;
        } else {
          f.acquisition_time_s = 3600.0 + 45.0 * phase;
        }
        frames.push_back(f);
      }
    }
    const PhaseSplit split = splitPhases(frames);
    EXPECT_EQ(split.key, key);
    ASSERT_EQ(split.phases.size(), 3u) << key;
    const double step = std::string(key) == "TriggerTime"       ? 90.0
                        : std::string(key) == "AcquisitionTime" ? 45.0
                                                                : 60.0;
    EXPECT_DOUBLE_EQ(split.times_s[1], step) << key;
    EXPECT_DOUBLE_EQ(split.times_s[2], 2 * step) << key;
    EXPECT_EQ(split.phases[0].front(), 3u) << key;  // phase 0 came second in the input
  }
}

TEST(SliceSorting, AKeyThatDoesNotGiveEveryPhaseTheSamePositionsIsNotUsed) {
  std::vector<FrameInfo> frames = axialStack({0.0, 3.0, 0.0, 3.0});
  frames[0].acquisition_number = 1;
  frames[1].acquisition_number = 2;  // splits positions, not phases
  frames[2].acquisition_number = 1;
  frames[3].acquisition_number = 2;
  for (std::size_t i = 0; i < 4; ++i) {
    frames[i].acquisition_time_s = i < 2 ? 10.0 : 20.0;  // the real phases
  }
  const PhaseSplit split = splitPhases(frames);
  EXPECT_EQ(split.key, "AcquisitionTime");
  EXPECT_EQ(split.phases.size(), 2u);
}

TEST(SliceSorting, GantryTiltIsDetectedAndShearedSliceBySlice) {
  // 15 degrees of tilt: each 2 mm step along the normal moves 2 tan(15) mm posteriorly.
  const double tilt = 15.0 * std::numbers::pi / 180.0;
  std::vector<FrameInfo> frames = axialStack({0.0, 2.0, 4.0, 6.0});
  for (std::size_t s = 0; s < frames.size(); ++s) {
    frames[s].position[1] += static_cast<double>(s) * 2.0 * std::tan(tilt);
  }
  const SortedStack st = sortStack(frames, all(frames));
  EXPECT_NEAR(st.tilt_deg, 15.0, 1e-6);
  ASSERT_EQ(st.warnings.size(), 1u);
  EXPECT_NE(st.warnings[0].find("gantry tilt of 15 degrees"), std::string::npos) << st.warnings[0];
  // Slice 3 is shifted by 3 * 2 tan(15) mm = 1.6077 mm = 3.215 rows of 0.5 mm.
  EXPECT_NEAR(st.recipes[3].dv_a, 3.0 * 2.0 * std::tan(tilt) / 0.5, 1e-9);
  EXPECT_NEAR(st.recipes[3].du_a, 0.0, 1e-12);
  EXPECT_TRUE(st.resampled);
  // The output grid stays orthonormal.
  EXPECT_NEAR(dot(column(st.geometry.direction(), 1), st.geometry.sliceNormal()), 0.0, 1e-12);
}

TEST(SliceSorting, MixedLayoutsAreRefused) {
  auto frames = axialStack({0.0, 2.0});
  frames[1].rows = 8;
  EXPECT_THROW(sortStack(frames, all(frames)), InputError);
}

TEST(SliceSorting, SingleSliceUsesInPlaneSpacing) {
  const auto frames = axialStack({5.0});
  const SortedStack s = sortStack(frames, all(frames));
  EXPECT_EQ(s.geometry.size().z, 1);
  EXPECT_DOUBLE_EQ(s.geometry.spacing()[2], 0.5);
}

}  // namespace
}  // namespace idv::dicom
