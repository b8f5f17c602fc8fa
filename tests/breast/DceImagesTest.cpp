// Subtraction, MIP, kinetic map, the study's checks, the analysis without a mask, and motion
// correction of a known translation: each with the number it must give.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "idv/breast/DceAnalysis.h"
#include "idv/breast/KineticMap.h"
#include "idv/breast/MotionCorrection.h"
#include "idv/breast/Subtraction.h"
#include "idv/core/Errors.h"
#include "idv/core/Progress.h"

namespace idv::breast {
namespace {

/// Phases of a 4 x 1 x 1 grid from per-voxel curves (one column per phase).
DceSeries series(const std::vector<std::vector<std::int16_t>>& curves,
                 const std::vector<double>& times) {
  const Geometry g({static_cast<std::int64_t>(curves.size()), 1, 1}, {1, 1, 1}, {0, 0, 0});
  DceSeries d;
  d.times_s = times;
  for (std::size_t p = 0; p < times.size(); ++p) {
    auto v = std::make_shared<CtVolume>(g);
    for (std::size_t i = 0; i < curves.size(); ++i) {
      v->data()[i] = curves[i][p];
    }
    d.phases.push_back(std::move(v));
  }
  return d;
}

TEST(DceImages, SubtractionIsPostMinusPreAndChecksItsPhase) {
  const DceSeries d = series({{100, 250, 180}, {0, -5, 7}}, {0, 90, 180});
  const FloatVolume s = subtraction(d, 1);
  EXPECT_EQ(s.data()[0], 150.0F);
  EXPECT_EQ(s.data()[1], -5.0F);
  EXPECT_EQ(subtraction(d, 2).data()[0], 80.0F);
  EXPECT_THROW((void)subtraction(d, 0), InputError);
  EXPECT_THROW((void)subtraction(d, 3), InputError);
}

TEST(DceImages, MipTakesTheMaximumAlongItsAxis) {
  FloatVolume v(Geometry({3, 2, 4}, {1, 1, 2}, {0, 0, 0}), -7.0F);
  v.at(1, 0, 2) = 5.0F;
  v.at(2, 1, 3) = 9.0F;
  const FloatVolume z = maximumIntensityProjection(v, 2);
  ASSERT_EQ(z.size().z, 1);
  EXPECT_EQ(z.at(1, 0, 0), 5.0F);
  EXPECT_EQ(z.at(2, 1, 0), 9.0F);
  EXPECT_EQ(z.at(0, 0, 0), -7.0F);
  const FloatVolume x = maximumIntensityProjection(v, 0);
  EXPECT_EQ(x.size().x, 1);
  EXPECT_EQ(x.at(0, 1, 3), 9.0F);
  EXPECT_THROW((void)maximumIntensityProjection(v, 3), InputError);
}

TEST(DceImages, KineticMapClassifiesEnhancingVoxelsOnly) {
  const std::vector<double> t{0, 75, 150, 300, 450};
  const DceSeries d = series({{100, 180, 200, 190, 160},   // fast uptake, washout (-20%)
                              {100, 160, 170, 175, 172},   // medium, plateau (+1%)
                              {100, 140, 160, 190, 220},   // medium, persistent
                              {100, 120, 130, 140, 150}},  // slow (30%): not mapped
                             t);
  const LabelVolume map = kineticMap(d);
  EXPECT_EQ(map.voxels().data()[0], 3);
  EXPECT_EQ(map.voxels().data()[1], 2);
  EXPECT_EQ(map.voxels().data()[2], 1);
  EXPECT_EQ(map.voxels().data()[3], 0);
  EXPECT_EQ(map.label(3)->name, "washout");
  // Air (no baseline) and too few phases.
  const DceSeries air = series({{0, 50, 60}, {-3, 100, 50}, {0, 0, 0}, {1, 3, 1}}, {0, 60, 120});
  const LabelVolume none = kineticMap(air);
  EXPECT_EQ(none.voxels().data()[0], 0);
  EXPECT_EQ(none.voxels().data()[1], 0);
  EXPECT_EQ(none.voxels().data()[3], 3);  // 1 -> 3 -> 1: fast, washout (its baseline counts)
  EXPECT_THROW((void)kineticMap(series({{1, 2}}, {0, 60})), InputError);
}

TEST(DceImages, StudyChecksNameTheProblem) {
  DceSeries d = series({{1, 2, 3}}, {0, 60, 120});
  EXPECT_NO_THROW(d.validate());
  d.times_s = {0, 60};
  EXPECT_THROW(d.validate(), InputError);
  d.times_s = {0, 60, 60};
  EXPECT_THROW(d.validate(), InputError);
  d.times_s = {0, 60, 120};
  d.phases[2] = std::make_shared<CtVolume>(Geometry({2, 1, 1}, {1, 1, 1}, {0, 0, 0}));
  EXPECT_THROW(d.validate(), InputError);
  EXPECT_THROW(DceSeries{}.validate(), InputError);
}

TEST(DceImages, AnalysisWithoutAMaskWarnsAndAMaskOffTheGridIsAnError) {
  const DceSeries d = series({{100, 200, 150}, {100, 200, 150}}, {0, 60, 120});
  DceOptions o;
  o.motion_correction = false;
  const DceAnalysis a = analyseDce(d, nullptr, o);
  EXPECT_TRUE(a.lesions.empty());
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_NE(a.warnings[0].find("no tumour mask"), std::string::npos);
  const LabelVolume other(Geometry({3, 3, 3}, {1, 1, 1}, {0, 0, 0}));
  EXPECT_THROW((void)analyseDce(d, &other, o), InputError);
}

/// A smooth blob image (Gaussian of 6 mm) with its centre at c, scaled by `contrast`.
std::shared_ptr<CtVolume> blob(const Geometry& g, const Vec3& c, double contrast) {
  auto v = std::make_shared<CtVolume>(g);
  for (std::int64_t k = 0; k < g.size().z; ++k) {
    for (std::int64_t j = 0; j < g.size().y; ++j) {
      for (std::int64_t i = 0; i < g.size().x; ++i) {
        const Vec3 p = g.indexToLps(Index3{i, j, k});
        const Vec3 d = p - c;
        const Vec3 d2 = p - (c + Vec3{12.0, -8.0, 4.0});
        const double s = 800.0 * std::exp(-dot(d, d) / (2.0 * 36.0)) +
                         contrast * 500.0 * std::exp(-dot(d2, d2) / (2.0 * 16.0));
        v->at(i, j, k) = static_cast<std::int16_t>(std::lround(100.0 + s));
      }
    }
  }
  return v;
}

TEST(MotionCorrection, RecoversAKnownSubvoxelTranslationDespiteEnhancement) {
  const Geometry g({48, 48, 24}, {1.5, 1.5, 3.0}, {-36.0, -36.0, -36.0});
  const Vec3 shift{1.7, -2.2, 2.0};  // phase 1's content moved by this (mm)
  DceSeries d;
  d.phases = {blob(g, {0, 0, 0}, 1.0), blob(g, shift, 1.8)};
  d.times_s = {0.0, 90.0};
  const MotionCorrected m = correctMotion(d);
  ASSERT_EQ(m.alignments.size(), 1U);
  const PhaseAlignment& al = m.alignments[0];
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(al.translation_mm[a], shift[a], 0.25 * g.spacing()[a]) << "axis " << a;
  }
  EXPECT_LT(norm(al.rotation_deg), 1.0);
  EXPECT_NEAR(al.max_displacement_mm, norm(shift), 1.0);
  EXPECT_LT(al.metric_after, al.metric_before);
  // The corrected phase puts the blob back where phase 0 has it.
  const CtVolume& c = *m.dce.phases[1];
  EXPECT_GT(c.at(24, 24, 12), 850);
  EXPECT_EQ(m.dce.phases[0].get(), d.phases[0].get());  // phase 0 shared, not copied
}

/// Records every fraction reported; asks to cancel from the `cancel_at`-th update on (0: never).
class Recorder final : public ProgressDelegate {
 public:
  explicit Recorder(std::size_t cancel_at = 0) : cancel_at_(cancel_at) {}
  void start(std::string_view) override {}
  bool update(double f) override {
    seen.push_back(f);
    return cancel_at_ == 0 || seen.size() < cancel_at_;
  }
  void complete() override {}
  std::vector<double> seen;

 private:
  std::size_t cancel_at_;
};

// The analysis reports the registration's iterations (not only whole phases), in order, and a
// cancel during the first phase's registration ends it there: Cancelled, no further update.
TEST(MotionCorrection, ProgressFollowsTheIterationsAndACancelStopsMidPhase) {
  const Geometry g({48, 48, 24}, {1.5, 1.5, 3.0}, {-36.0, -36.0, -36.0});
  DceSeries d;
  d.phases = {blob(g, {0, 0, 0}, 1.0), blob(g, {1.7, -2.2, 2.0}, 1.8),
              blob(g, {-1.0, 1.5, -2.0}, 1.5)};
  d.times_s = {0.0, 90.0, 300.0};
  Recorder all;
  (void)analyseDce(d, nullptr, {}, &all);
  const auto registering =
      std::count_if(all.seen.begin(), all.seen.end(), [](double f) { return f < 0.6; });
  EXPECT_GT(registering, 10);  // iterations of two phases, not just the phase ends
  EXPECT_TRUE(std::is_sorted(all.seen.begin(), all.seen.end()));
  EXPECT_LE(all.seen.back(), 1.0);

  Recorder stop(3);
  EXPECT_THROW((void)analyseDce(d, nullptr, {}, &stop), Cancelled);
  EXPECT_EQ(stop.seen.size(), 3U);
  EXPECT_LT(stop.seen.back(), 0.3);  // inside phase 1's half of the registration's 0..0.6
}

TEST(MotionCorrection, AFewSliceStudyIsRefusedAndTheAnalysisGoesOnWithoutIt) {
  const Geometry g({48, 48, 3}, {1.5, 1.5, 3.0}, {-36.0, -36.0, -4.5});
  DceSeries d;
  d.phases = {blob(g, {0, 0, 0}, 1.0), blob(g, {0, 0, 0}, 1.5), blob(g, {0, 0, 0}, 1.2)};
  d.times_s = {0.0, 60.0, 120.0};
  try {
    (void)correctMotion(d);
    FAIL() << "a 3-slice study was registered";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("48 x 48 x 3"), std::string::npos) << e.what();
  }
  const DceAnalysis a = analyseDce(d, nullptr);
  EXPECT_TRUE(a.motion.empty());
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_NE(a.warnings[0].find("motion correction skipped"), std::string::npos);
  EXPECT_EQ(a.dce.phases[1].get(), d.phases[1].get());  // as acquired
}

}  // namespace
}  // namespace idv::breast
