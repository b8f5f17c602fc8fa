#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "idv/core/Errors.h"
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

TEST(SliceSorting, IrregularSpacingIsReportedAndResampledToTheMedian) {
  const auto frames = axialStack({0.0, 2.0, 4.0, 6.7, 8.7, 10.7});
  const SortedStack s = sortStack(frames, all(frames));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("irregular slice spacing: 2.7 mm between positions 4 and 6.7"),
            std::string::npos)
      << s.warnings[0];
  EXPECT_DOUBLE_EQ(s.geometry.spacing()[2], 2.0);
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
