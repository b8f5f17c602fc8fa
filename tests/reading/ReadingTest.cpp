// The reading model and its file: decisions, notes, edited axes and added nodules, what enters
// a report, the round trip through decisions.json, and the bad input a reading file meets
// (another series, an unknown finding, a malformed file, a folder that cannot be written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/reading/Reading.h"
#include "idv/reading/ReadingJson.h"

namespace idv::reading {
namespace {

namespace fs = std::filesystem;

std::vector<Finding> detected() {
  std::vector<Finding> out;
  for (int n = 1; n <= 3; ++n) {
    Finding f;
    f.id = "F0" + std::to_string(n);
    f.center_lps = {10.0 * n, -20.0, -100.0};
    f.diameter_mm = 5.0 + n;
    f.probability = 0.9 - 0.2 * n;
    f.type = FindingType::Solid;
    f.long_axis = {{0.0, 0.0, -100.0}, {8.0, 0.0, -100.0}, 8.0};
    f.short_axis = {{4.0, -3.0, -100.0}, {4.0, 3.0, -100.0}, 6.0};
    f.label = static_cast<std::uint16_t>(n);
    out.push_back(f);
  }
  return out;
}

struct TempDir {
  fs::path path =
      fs::temp_directory_path() /
      ("idv-reading-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::remove_all(path); }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path, ec);
  }
};

TEST(Reading, OnlyAcceptedAndAddedNodulesAreReportedWithTheReadersAxes) {
  Reading r("1.2.3");
  r.decide("F01", Decision::Accepted);
  r.decide("F02", Decision::Rejected);
  r.decide("F03", Decision::Uncertain);
  r.setNote("F03", "vessel crossing?");
  r.editLongAxis("F01", {0.0, 0.0, -100.0}, {6.0, 8.0, -100.0});
  Finding missed;
  missed.center_lps = {-50.0, 10.0, -120.0};
  missed.type = FindingType::GroundGlass;
  missed.long_axis = {{-55.0, 10.0, -120.0}, {-45.0, 10.0, -120.0}, 10.0};
  EXPECT_EQ(r.addNodule(missed), "A01");
  EXPECT_EQ(r.addNodule(missed), "A02");
  ASSERT_TRUE(r.removeAddedNodule("A01"));
  EXPECT_EQ(r.addNodule(missed), "A01");  // the freed id is used again

  const auto reported = reportedFindings(detected(), r);
  ASSERT_EQ(reported.size(), 3u);
  EXPECT_EQ(reported[0].finding.id, "F01");
  EXPECT_DOUBLE_EQ(reported[0].finding.long_axis.length_mm, 10.0);  // 6-8-10 triangle
  EXPECT_DOUBLE_EQ(reported[0].finding.short_axis.length_mm, 6.0);  // the detector's
  EXPECT_TRUE(reported[0].axes_edited);
  EXPECT_FALSE(reported[0].added_by_reader);
  EXPECT_EQ(reported[1].finding.id, "A02");
  EXPECT_TRUE(reported[1].added_by_reader);
  const auto uncertain = uncertainFindings(detected(), r);
  ASSERT_EQ(uncertain.size(), 1u);
  EXPECT_EQ(uncertain[0].finding.id, "F03");
  EXPECT_EQ(uncertain[0].note, "vessel crossing?");
  EXPECT_EQ(r.decisionOf("F02").decision, Decision::Rejected);
  EXPECT_EQ(r.decisionOf("F99").decision, Decision::Pending);
}

TEST(Reading, AxisEditsNeedTwoDistinctFiniteEndpoints) {
  Reading r("1.2.3");
  EXPECT_THROW(r.editLongAxis("F01", {1.0, 2.0, 3.0}, {1.0, 2.0, 3.0}), InputError);
  EXPECT_THROW(r.editShortAxis("F01", {1.0, 2.0, 3.0}, {std::nan(""), 2.0, 3.0}), InputError);
  EXPECT_FALSE(r.decisionOf("F01").long_axis.has_value());
  EXPECT_THROW(r.decide("", Decision::Accepted), InputError);
}

TEST(Reading, ChecksTheSeriesAndTheFindingIds) {
  Reading r("1.2.3");
  r.decide("F02", Decision::Accepted);
  EXPECT_NO_THROW(r.checkAgainst("1.2.3", detected()));
  try {
    r.checkAgainst("9.9.9", detected());
    FAIL() << "a reading of another series was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1.2.3"), std::string::npos) << e.what();
  }
  r.decide("F07", Decision::Rejected);
  try {
    r.checkAgainst("1.2.3", detected());
    FAIL() << "a decision on an unknown finding was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("F07"), std::string::npos) << e.what();
  }
}

TEST(ReadingJson, RoundTripKeepsEveryDecisionNoteEditAndAddedNodule) {
  const TempDir dir;
  Reading r("1.3.6.1.4.1.14519.5.2.1.6279");
  r.decide("F01", Decision::Accepted);
  r.setNote("F01", "spiculated, \"upper\" lobe");
  r.editLongAxis("F01", {1.5, -2.25, -100.0}, {11.5, -2.25, -101.25});
  r.editShortAxis("F01", {6.0, -5.0, -100.0}, {6.0, 1.0, -100.0});
  r.decide("F02", Decision::Uncertain);
  Finding a;
  a.center_lps = {-40.0, 5.0, -90.0};
  a.volume_mm3 = 113.1;
  a.diameter_mm = 6.0;
  a.type = FindingType::PartSolid;
  a.long_axis = {{-43.0, 5.0, -90.0}, {-37.0, 5.0, -90.0}, 6.0};
  a.short_axis = {{-40.0, 2.5, -90.0}, {-40.0, 7.5, -90.0}, 5.0};
  a.solid_long_axis = {{-41.0, 5.0, -90.0}, {-39.0, 5.0, -90.0}, 2.0};
  a.solid_short_axis = {{-40.0, 4.0, -90.0}, {-40.0, 6.0, -90.0}, 2.0};
  r.addNodule(a);

  const fs::path file = readingFileFor(r.seriesUid(), dir.path);
  EXPECT_EQ(file, dir.path / "readings" / "1.3.6.1.4.1.14519.5.2.1.6279" / "decisions.json");
  writeReadingFile(file, r);
  const Reading back = loadReading(r.seriesUid(), dir.path);
  EXPECT_EQ(back.seriesUid(), r.seriesUid());
  ASSERT_EQ(back.decisions().size(), 2u);
  const FindingDecision d = back.decisionOf("F01");
  EXPECT_EQ(d.decision, Decision::Accepted);
  EXPECT_EQ(d.note, "spiculated, \"upper\" lobe");
  ASSERT_TRUE(d.long_axis && d.short_axis);
  EXPECT_DOUBLE_EQ(d.long_axis->length_mm, r.decisionOf("F01").long_axis->length_mm);
  EXPECT_DOUBLE_EQ(d.long_axis->to_lps[2], -101.25);
  EXPECT_DOUBLE_EQ(d.short_axis->length_mm, 6.0);
  EXPECT_EQ(back.decisionOf("F02").decision, Decision::Uncertain);
  ASSERT_EQ(back.addedNodules().size(), 1u);
  const Finding& b = back.addedNodules()[0];
  EXPECT_EQ(b.id, "A01");
  EXPECT_EQ(b.type, FindingType::PartSolid);
  EXPECT_DOUBLE_EQ(b.solid_short_axis.length_mm, 2.0);
  EXPECT_DOUBLE_EQ(b.volume_mm3, 113.1);
  // An empty reading for a series never read.
  EXPECT_TRUE(loadReading("1.2.999", dir.path).decisions().empty());
}

TEST(ReadingJson, UidsNeverLeaveTheReadingsFolder) {
  const fs::path base = "/data";
  EXPECT_EQ(readingFileFor("..", base), base / "readings" / "_.." / "decisions.json");
  EXPECT_EQ(readingFileFor("1.2/../../etc", base).parent_path().parent_path(), base / "readings");
  EXPECT_THROW(readingFileFor("", base), InputError);
}

TEST(ReadingJson, BadFilesAreRefusedWithTheFileNamed) {
  const TempDir dir;
  fs::create_directories(dir.path);
  const auto refused = [&](const std::string& text, const std::string& says) {
    const fs::path f = dir.path / "decisions.json";
    std::ofstream(f) << text;
    try {
      readReadingFile(f);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(f.string()), std::string::npos) << what;
      EXPECT_NE(what.find(says), std::string::npos) << what;
    }
  };
  refused("{", "parse");
  refused(R"({"kind": "idv-findings"})", "not an idv reading file");
  refused(R"({"kind": "idv-reading", "version": 7, "series_uid": "1"})", "version 7");
  refused(R"({"kind": "idv-reading", "version": 1, "series_uid": "1",
              "decisions": [{"finding_id": "F01", "decision": "maybe"}]})",
          "\"maybe\" is not");
  refused(R"({"kind": "idv-reading", "version": 1, "series_uid": "1",
              "decisions": [{"finding_id": "F01", "decision": "accepted",
                             "long_axis": {"length_mm": 3, "from_lps": [0, 0], "to_lps": [1, 1, 1]}}]})",
          "long_axis");

  // A reading stored under one series' folder but naming another is refused on load.
  Reading other("4.5.6");
  writeReadingFile(readingFileFor("1.2.3", dir.path), other);
  EXPECT_THROW(loadReading("1.2.3", dir.path), InputError);
}

TEST(ReadingJson, AnUnwritablePlaceIsAnErrorAndLeavesNothingHalfWritten) {
  const TempDir dir;
  fs::create_directories(dir.path);
  Reading r("1.2.3");
  r.decide("F01", Decision::Accepted);
  // The data folder is a file: the reading's folder cannot be made (root included).
  std::ofstream(dir.path / "data") << "not a folder";
  try {
    writeReadingFile(readingFileFor("1.2.3", dir.path / "data"), r);
    ADD_FAILURE() << "wrote below a file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the folder"), std::string::npos)
        << e.what();
  }
  // The reading file's place is a folder with content: refused, the folder and its content kept.
  const fs::path file = readingFileFor("1.2.3", dir.path);
  fs::create_directories(file);
  std::ofstream(file / "keep.txt") << "x";
  EXPECT_THROW(writeReadingFile(file, r), InputError);
  EXPECT_TRUE(fs::exists(file / "keep.txt"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(file.parent_path())) {
    ++entries;
  }
  EXPECT_EQ(entries, 1u) << "a temporary file was left beside the target";
}

}  // namespace
}  // namespace idv::reading
