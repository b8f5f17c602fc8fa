// The reading room's round trip through `idv pacs` against a real PACS (Orthanc on 127.0.0.1,
// started by the test): find the chest CT, get it, detect, report, send the report's SR and SEG
// back -- and Orthanc then holds them in the CT's study. Bad node arguments fail before any
// network with the text named.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "OrthancServer.h"
#include "TestSupport.h"
#include "idv/core/FindingsJson.h"
#include "idv/reading/Reading.h"
#include "idv/reading/ReadingJson.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

std::string cli() {
  return IDV_CLI;
}

TEST(PacsCli, FindGetDetectReportAndSendTheSrBack) {
  if (!test::OrthancServer::available()) {
    GTEST_SKIP() << "Orthanc is not installed (Debian package orthanc): PACS round trip skipped";
  }
  const int movePort = test::freePort();
  test::OrthancServer orthanc(movePort);
  test::TempDir dir("pacs-cli");
  std::string log;
  ASSERT_EQ(test::run(cli() + " phantom thorax --seed 7 --size 256x256x80 --spacing 1.4,1.4,4 " +
                          "--out " + (dir / "phantom").string() + " 2>&1",
                      &log),
            0)
      << log;
  ASSERT_GE(orthanc.upload(dir / "phantom" / "CT"), 80);
  const std::string pacs = " --pacs " + orthanc.node() + " --aet IDV";

  ASSERT_EQ(test::run(cli() + " pacs echo" + pacs, &log), 0) << log;
  EXPECT_NE(log.find("C-ECHO answered"), std::string::npos) << log;
  ASSERT_EQ(test::run(cli() + " pacs find --json --modality CT" + pacs + " 2>/dev/null", &log), 0)
      << log;
  const nlohmann::json found = nlohmann::json::parse(log);
  ASSERT_EQ(found["patients"].size(), 1U) << log;
  const auto& study = found["patients"][0]["studies"][0];
  ASSERT_EQ(study["series"].size(), 1U);
  const std::string series = study["series"][0]["uid"];
  EXPECT_EQ(study["series"][0]["instances"], 80);

  // C-MOVE this time (the library test covers C-GET): idv listens on movePort while it lasts.
  ASSERT_EQ(
      test::run(cli() + " pacs get --series " + series + " --port " + std::to_string(movePort) +
                    " --out " + (dir / "data").string() + pacs + " 2>&1",
                &log),
      0)
      << log;
  EXPECT_NE(log.find("retrieved 80 instances of 1 series by C-MOVE"), std::string::npos) << log;
  const fs::path ct = dir / "data" / series;
  ASSERT_TRUE(fs::is_directory(ct));

  ASSERT_EQ(test::run(cli() + " detect " + ct.string() + " --out " +
                          (dir / "findings.json").string() + " 2>&1",
                      &log),
            0)
      << log;
  const FindingsFile findings = readFindingsReport(dir / "findings.json");
  ASSERT_FALSE(findings.findings.empty()) << "the phantom's nodules were not found";
  reading::Reading r(findings.series_uid);
  for (std::size_t n = 0; n < findings.findings.size(); ++n) {
    r.decide(findings.findings[n].id,
             n == 0 ? reading::Decision::Accepted : reading::Decision::Rejected);
  }
  reading::writeReadingFile(dir / "decisions.json", r);
  ASSERT_EQ(test::run(cli() + " report " + ct.string() + " --findings " +
                          (dir / "findings.json").string() + " --decisions " +
                          (dir / "decisions.json").string() + " --no-view --out " +
                          (dir / "report").string() + " 2>&1",
                      &log),
            0)
      << log;

  ASSERT_EQ(test::run(cli() + " pacs send " + (dir / "report").string() + pacs + " 2>&1", &log), 0)
      << log;
  EXPECT_NE(log.find("sent 2 files"), std::string::npos) << log;  // the SR and the SEG
  int sr = 0;
  int seg = 0;
  const std::string studyUid = study["uid"];
  for (const auto& s : orthanc.get("/series?expand")) {
    const std::string modality = s["MainDicomTags"].value("Modality", "");
    const nlohmann::json parent = orthanc.get("/studies/" + s["ParentStudy"].get<std::string>());
    if (parent["MainDicomTags"].value("StudyInstanceUID", "") == studyUid) {
      sr += modality == "SR" ? 1 : 0;
      seg += modality == "SEG" ? 1 : 0;
    }
  }
  EXPECT_EQ(sr, 1);
  EXPECT_EQ(seg, 1);
}

TEST(PacsCli, BadNodesAndRequestsAreRefusedWithTheTextNamed) {
  test::TempDir dir("pacs-cli-bad");
  const std::string none = "env IDV_PACS_CONFIG=" + (dir / "none.json").string() + " ";
  std::string log;
  EXPECT_NE(test::run(none + cli() + " pacs echo --pacs ORTHANC:4242 2>&1", &log), 0);
  EXPECT_NE(log.find("PACS node 'ORTHANC:4242': expected AET@HOST:PORT"), std::string::npos) << log;
  EXPECT_NE(test::run(none + cli() + " pacs echo 2>&1", &log), 0);
  EXPECT_NE(log.find("no PACS node: give --pacs AET@HOST:PORT"), std::string::npos) << log;
  EXPECT_NE(test::run(none + cli() + " pacs get --out x --pacs A@127.0.0.1:9 2>&1", &log), 0);
  EXPECT_NE(log.find("give --study UID or --series UID"), std::string::npos) << log;
  EXPECT_NE(
      test::run(none + cli() + " pacs find --from 2026-01-01 --pacs A@127.0.0.1:9 2>&1", &log), 0);
  EXPECT_NE(log.find("'2026-01-01' is not a date (YYYYMMDD)"), std::string::npos) << log;
  EXPECT_NE(test::run(none + cli() + " pacs send " + (dir / "nothing").string() +
                          " --pacs A@127.0.0.1:9 2>&1",
                      &log),
            0);
  EXPECT_NE(log.find("no such file or folder"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists("x"));
}

}  // namespace
}  // namespace idv
