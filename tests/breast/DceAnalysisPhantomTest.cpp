// Breast DCE analysis against the phantom's truth, on test seeds with noise, partial volume and
// motion: every tumour its own lesion, its kinetic type as simulated, volume within 15%, largest
// diameter within 25% of its own, distances to skin, chest wall and nipple within 2 mm, and the
// motion correction's residual under half a voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "idv/breast/DceAnalysis.h"
#include "idv/breast/KineticMap.h"
#include "idv/phantoms/BreastPhantom.h"

namespace idv::breast {
namespace {

struct Study {
  phantoms::BreastPhantom phantom;
  DceSeries dce;
};

Study makeStudy(std::uint64_t seed, const std::string& effects) {
  phantoms::BreastDceSpec spec;
  spec.seed = seed;
  spec.effects = phantoms::EffectSpec::parse(effects);
  Study s{phantoms::makeBreastDce(spec), {}};
  s.dce = DceSeries::fromMr(s.phantom.dce);
  return s;
}

const LesionReport* lesionOfLabel(const DceAnalysis& a, std::uint16_t label) {
  for (const LesionReport& r : a.lesions) {
    if (r.lesion.mask_label == label) {
      return &r;
    }
  }
  return nullptr;
}

class DcePhantomSeeds : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(DcePhantomSeeds, LesionsMeasuresKineticsAndMotionMatchTheTruth) {
  const Study s = makeStudy(GetParam(), "noise,pve,motion");
  const DceAnalysis a = analyseDce(s.dce, &s.phantom.tumours);
  const auto& truth = s.phantom.truth;
  ASSERT_EQ(a.lesions.size(), truth.lesions.size());
  const Vec3 spacing = s.dce.geometry().spacing();
  for (const auto& t : truth.lesions) {
    SCOPED_TRACE(t.name);
    const LesionReport* r = lesionOfLabel(a, t.label);
    ASSERT_NE(r, nullptr);
    const LesionMeasures& m = r->measures;
    ASSERT_TRUE(r->curve.kinetics.has_value());
    EXPECT_EQ(toString(r->curve.kinetics->type), t.kinetics);
    EXPECT_NEAR(m.volume_mm3, t.analytic_volume_mm3, 0.15 * t.analytic_volume_mm3);
    EXPECT_NEAR(m.largest_diameter_mm, t.diameter_mm, 0.25 * t.diameter_mm);
    EXPECT_LT(norm(m.center_lps - t.center_lps), 3.0);
    EXPECT_EQ(m.side, t.side);
    ASSERT_TRUE(m.distance_to_skin_mm.has_value());
    EXPECT_NEAR(*m.distance_to_skin_mm, t.distance_to_skin_mm, 2.0);
    ASSERT_TRUE(m.distance_to_chest_wall_mm.has_value());
    EXPECT_NEAR(*m.distance_to_chest_wall_mm, t.distance_to_chest_wall_mm, 2.0);
    ASSERT_TRUE(m.distance_to_nipple_mm.has_value());
    EXPECT_NEAR(*m.distance_to_nipple_mm, t.distance_to_nipple_mm, 2.0);
  }
  ASSERT_EQ(a.motion.size(), truth.phase_shifts_mm.size() - 1);
  for (const PhaseAlignment& al : a.motion) {
    SCOPED_TRACE("phase " + std::to_string(al.phase));
    const Vec3 shift = truth.phase_shifts_mm[al.phase];
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_LT(std::abs(al.translation_mm[axis] - shift[axis]) / spacing[axis], 0.5)
          << "axis " << axis << ": " << al.translation_mm[axis] << " mm against " << shift[axis];
    }
    EXPECT_LT(al.metric_after, al.metric_before);
  }
}

INSTANTIATE_TEST_SUITE_P(TestSeeds, DcePhantomSeeds, ::testing::Values(301, 302, 303));

// The workstation's demo case: both tumours drawn with one label. Each is its own lesion with
// its own diameter and kinetics (not one 171 mm "lesion" of mixed kinetics).
TEST(DcePhantom, OneLabelForTwoTumoursGivesTwoLesionsWithTheirOwnKinetics) {
  const Study s = makeStudy(7, "noise");
  LabelVolume merged(s.phantom.tumours.geometry());
  merged.setLabel({1, "tumour", {255, 210, 0}});
  for (std::size_t v = 0; v < merged.voxels().voxelCount(); ++v) {
    merged.voxels().data()[v] = s.phantom.tumours.voxels().data()[v] != 0 ? 1 : 0;
  }
  DceOptions o;
  o.motion_correction = false;
  const DceAnalysis a = analyseDce(s.dce, &merged, o);
  ASSERT_EQ(a.lesions.size(), 2U);
  for (const auto& t : s.phantom.truth.lesions) {
    SCOPED_TRACE(t.name);
    const auto hit = std::find_if(a.lesions.begin(), a.lesions.end(), [&](const LesionReport& r) {
      return norm(r.measures.center_lps - t.center_lps) < 3.0;
    });
    ASSERT_NE(hit, a.lesions.end());
    EXPECT_NE(hit->lesion.name.find("tumour part"), std::string::npos) << hit->lesion.name;
    EXPECT_NEAR(hit->measures.largest_diameter_mm, t.diameter_mm, 0.25 * t.diameter_mm);
    ASSERT_TRUE(hit->curve.kinetics.has_value());
    EXPECT_EQ(toString(hit->curve.kinetics->type), t.kinetics);
  }
}

// The kinetic map: each tumour's voxels mostly carry its simulated type; lung and air, whose
// baseline is noise, none.
TEST(DcePhantom, KineticMapShowsEachTumoursTypeAndLeavesAirAndLungOut) {
  const Study s = makeStudy(302, "noise,pve");
  const LabelVolume map = kineticMap(s.dce);
  for (const auto& t : s.phantom.truth.lesions) {
    SCOPED_TRACE(t.name);
    std::array<std::size_t, 4> votes{};
    for (std::size_t v = 0; v < map.voxels().voxelCount(); ++v) {
      if (s.phantom.tumours.voxels().data()[v] == t.label) {
        ++votes[map.voxels().data()[v]];
      }
    }
    const auto best =
        static_cast<std::size_t>(std::max_element(votes.begin() + 1, votes.end()) - votes.begin());
    EXPECT_EQ(map.label(static_cast<std::uint16_t>(best))->name, t.kinetics);
    const std::size_t total = votes[0] + votes[1] + votes[2] + votes[3];
    EXPECT_GT(votes[best], total / 2);
  }
  // The grid's corner voxels are air, the thorax behind the pectoral muscle is lung (30 units).
  const Geometry& g = map.geometry();
  std::size_t mapped = 0;
  std::size_t lowBaseline = 0;
  for (std::size_t v = 0; v < map.voxels().voxelCount(); ++v) {
    if (s.dce.phases[0]->data()[v] < 60) {
      ++lowBaseline;
      mapped += map.voxels().data()[v] != 0 ? 1 : 0;
    }
  }
  EXPECT_GT(lowBaseline, g.voxelCount() / 4);
  EXPECT_EQ(mapped, 0U);
}

}  // namespace
}  // namespace idv::breast
