// The logistic model (fit, JSON, bad files) and the FROC bookkeeping.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "idv/core/Errors.h"
#include "idv/core/FindingsJson.h"
#include "idv/detection/Froc.h"
#include "idv/detection/NoduleModel.h"

namespace idv::detection {
namespace {

namespace fs = std::filesystem;

TEST(NoduleModel, FitSeparatesTwoClassesAndRoundTripsThroughJson) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::vector<double>> x;
  std::vector<int> y;
  const std::size_t d = modelFeatureNames().size();
  for (int i = 0; i < 400; ++i) {
    const int label = i % 2;
    std::vector<double> row(d);
    for (std::size_t f = 0; f < d; ++f) {
      row[f] = n(rng) + (f == 0 ? 2.0 * label : 0.0);
    }
    row[3] = 5.0;  // a constant feature must not break the fit
    x.push_back(row);
    y.push_back(label);
  }
  FitReport rep;
  const NoduleModel m = NoduleModel::fit(x, y, 1.0, &rep);
  EXPECT_TRUE(rep.converged);
  EXPECT_LT(rep.log_loss, 0.45);
  EXPECT_GT(m.weights[0], 1.0);
  EXPECT_NEAR(m.weights[3], 0.0, 1e-12);
  std::vector<double> hi(d, 0.0);
  std::vector<double> lo(d, 0.0);
  hi[0] = 3.0;
  lo[0] = -1.0;
  EXPECT_GT(m.probability(hi), 0.9);
  EXPECT_LT(m.probability(lo), 0.1);
  const NoduleModel back = NoduleModel::fromJson(m.toJson());
  EXPECT_DOUBLE_EQ(back.probability(hi), m.probability(hi));
  // Non-finite features read as the mean: a finite probability.
  std::vector<double> bad(d, std::nan(""));
  EXPECT_TRUE(std::isfinite(m.probability(bad)));
}

TEST(NoduleModel, BadModelFilesNameTheFileAndTheProblem) {
  const fs::path dir = fs::temp_directory_path() / "idv-model-test";
  fs::create_directories(dir);
  std::ofstream(dir / "bad.json") << "{\"kind\": \"idv-nodule-model\", \"features\": [\"x\"]}";
  try {
    NoduleModel::readFile(dir / "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mean"), std::string::npos);
  }
  EXPECT_THROW(NoduleModel::readFile(dir / "missing.json"), InputError);
  std::ofstream(dir / "trunc.json") << "{\"kind\": ";
  EXPECT_THROW(NoduleModel::readFile(dir / "trunc.json"), InputError);
  fs::remove_all(dir);
}

TEST(Froc, CountsHitsOnceAndFalsePositivesPerScan) {
  ScanOutcome a;
  a.truth = {{"N1", {0, 0, 0}, 10.0, FindingType::Solid, "isolated"},
             {"N2", {50, 0, 0}, 4.0, FindingType::GroundGlass, "isolated"}};
  a.candidates = {{{1, 0, 0}, 0.9, 9.0},      // hits N1
                  {{0, 2, 0}, 0.8, 8.0},      // hits N1 again: neither TP nor FP
                  {{90, 0, 0}, 0.7, 5.0},     // FP
                  {{50, 2.5, 0}, 0.6, 4.0}};  // hits N2 (within 3 mm): not a target, not an FP
  ScanOutcome b;
  b.truth = {{"N1", {0, 0, 0}, 6.0, FindingType::Solid, "isolated"}};
  b.candidates = {{{0, 0, 3.5}, 0.5, 6.0}};  // 3.5 mm off a 6 mm nodule: a miss and an FP
  const auto solid = [](const TruthLesion& t) { return t.type == FindingType::Solid; };
  const auto curve = frocCurve({a, b}, solid);
  ASSERT_EQ(curve.size(), 5u);
  EXPECT_EQ(curve[0].hits, 1);
  EXPECT_EQ(curve[0].targets, 2);
  EXPECT_DOUBLE_EQ(curve[0].fp_per_scan, 0.0);
  EXPECT_DOUBLE_EQ(curve[2].fp_per_scan, 0.5);  // threshold 0.7: one FP over two scans
  EXPECT_DOUBLE_EQ(curve.back().fp_per_scan, 1.0);
  EXPECT_DOUBLE_EQ(curve.back().sensitivity, 0.5);
  EXPECT_DOUBLE_EQ(operatingPoint(curve, 0.0).sensitivity, 0.5);
  const auto err = diameterErrors({a, b}, solid, 0.0);
  ASSERT_EQ(err.size(), 1u);
  EXPECT_DOUBLE_EQ(err[0], 1.0);
  // No scans, no targets: defined zeros.
  EXPECT_TRUE(frocCurve({}, solid).empty());
  EXPECT_DOUBLE_EQ(operatingPoint({}, 2.0).sensitivity, 0.0);
}

TEST(FindingsJson, RoundTripAndBadEntries) {
  Finding f;
  f.id = "F01";
  f.center_lps = {1.5, -2.0, -100.0};
  f.diameter_mm = 6.2;
  f.volume_mm3 = 120.0;
  f.probability = 0.9;
  f.type = FindingType::PartSolid;
  f.side = BodySide::Left;
  const nlohmann::json j = findingsToJson("1.2.3", {f});
  EXPECT_EQ(j["series_uid"], "1.2.3");
  EXPECT_EQ(j["findings"][0]["type"], "part-solid");
  EXPECT_EQ(j["findings"][0]["side"], "left");
  const auto back = findingsFromJson(j, "test");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].type, FindingType::PartSolid);
  EXPECT_DOUBLE_EQ(back[0].center_lps[2], -100.0);
  nlohmann::json bad = j;
  bad["findings"][0]["probability"] = 1.5;
  EXPECT_THROW(findingsFromJson(bad, "x.json"), InputError);
  bad = j;
  bad["findings"][0]["center_lps"] = {1, 2};
  EXPECT_THROW(findingsFromJson(bad, "x.json"), InputError);
}

TEST(FindingsJson, MeasurementsRoundTripWithTheirEndpointsAndBadOnesAreNamed) {
  Finding f;
  f.id = "F02";
  f.probability = 0.7;
  f.type = FindingType::PartSolid;
  f.long_axis = {{10.0, 20.0, -50.0}, {22.5, 20.0, -50.0}, 12.5};
  f.short_axis = {{16.0, 15.5, -50.0}, {16.0, 24.0, -50.0}, 8.5};
  f.solid_long_axis = {{14.0, 20.0, -50.0}, {18.0, 20.0, -50.0}, 4.0};
  f.solid_volume_mm3 = 33.0;
  f.attachment = Attachment::JuxtaVascular;
  const nlohmann::json j = findingsToJson("1.2.3", {f});
  EXPECT_DOUBLE_EQ(j["findings"][0]["mean_diameter_mm"].get<double>(), 10.5);
  EXPECT_EQ(j["findings"][0]["attachment"], "juxta-vascular");
  const auto back = findingsFromJson(j, "test");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_DOUBLE_EQ(back[0].long_axis.length_mm, 12.5);
  EXPECT_DOUBLE_EQ(back[0].long_axis.to_lps[0], 22.5);
  EXPECT_DOUBLE_EQ(back[0].short_axis.from_lps[1], 15.5);
  EXPECT_DOUBLE_EQ(back[0].solid_long_axis.length_mm, 4.0);
  EXPECT_DOUBLE_EQ(back[0].solid_volume_mm3, 33.0);
  EXPECT_EQ(back[0].attachment, Attachment::JuxtaVascular);
  // A finding without measurements (an older file) reads with empty axes.
  nlohmann::json old = j;
  old["findings"][0].erase("long_axis");
  old["findings"][0].erase("short_axis");
  EXPECT_EQ(findingsFromJson(old, "old.json")[0].long_axis.length_mm, 0.0);
  nlohmann::json bad = j;
  bad["findings"][0]["long_axis"]["length_mm"] = -1.0;
  try {
    findingsFromJson(bad, "x.json");
    ADD_FAILURE() << "a negative axis was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.json: finding F02: long_axis"), std::string::npos)
        << e.what();
  }
  bad = j;
  bad["findings"][0]["short_axis"]["to_lps"] = {1.0, 2.0};
  EXPECT_THROW(findingsFromJson(bad, "x.json"), InputError);
}

}  // namespace
}  // namespace idv::detection
