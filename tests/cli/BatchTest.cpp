// Screening at scale: `idv batch` over a list of chest CTs (detection and a pre-read report per
// study, one JSON line each, resumable, a failing study reported and the others done), the
// Snakemake workflow of deploy/ running the same over two cores, and Orthanc's routing script
// queueing a new chest CT that `idv batch` then retrieves and screens.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "OrthancServer.h"
#include "TestSupport.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

std::string cli() {
  return IDV_CLI;
}

std::vector<nlohmann::json> jsonLines(const fs::path& f) {
  std::vector<nlohmann::json> out;
  std::ifstream in(f);
  std::string line;
  while (std::getline(in, line)) {
    out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

/// Three small chest phantoms (different seeds) as DICOM folders p1/CT .. p3/CT under `dir`.
void writeStudies(const fs::path& dir) {
  for (int s = 1; s <= 3; ++s) {
    std::string log;
    ASSERT_EQ(test::run(cli() + " phantom thorax --seed " + std::to_string(400 + s) +
                            " --size 160x160x48 --spacing 2.2,2.2,6 --effects noise --out " +
                            (dir / ("p" + std::to_string(s))).string() + " 2>&1",
                        &log),
              0)
        << log;
  }
}

TEST(Batch, ScreensEveryStudyResumesAndReportsAFailingOneApart) {
  test::TempDir dir("batch");
  writeStudies(dir.path());
  std::ofstream(dir / "studies.txt") << "# screening list\np1/CT\np2/CT\nmissing/CT  # not there\n"
                                        "\np3/CT\n";
  std::string log;
  EXPECT_NE(test::run(cli() + " batch " + (dir / "studies.txt").string() + " --no-view --out " +
                          (dir / "out").string() + " 2>&1",
                      &log),
            0);  // one study failed: the run says so
  EXPECT_NE(log.find("idv batch: 4 run, 0 done before, 1 failed"), std::string::npos) << log;
  const auto lines = jsonLines(dir / "out" / "results.jsonl");
  ASSERT_EQ(lines.size(), 4U);
  for (const std::size_t n : {0U, 1U, 3U}) {
    EXPECT_EQ(lines[n]["status"], "ok") << lines[n].dump();
    EXPECT_GT(lines[n]["findings"].get<int>(), 0) << lines[n].dump();
    EXPECT_TRUE(fs::exists(dir / "out" / lines[n]["sr"].get<std::string>())) << lines[n].dump();
    std::string dump;
    test::run("dcmdump +P SeriesDescription " +
                  (dir / "out" / lines[n]["sr"].get<std::string>()).string(),
              &dump);
    EXPECT_NE(dump.find("pre-read, not reviewed"), std::string::npos) << dump;
  }
  EXPECT_EQ(lines[0]["key"], "p1_CT");
  EXPECT_EQ(lines[2]["status"], "failed");
  EXPECT_NE(lines[2]["error"].get<std::string>().find("missing/CT"), std::string::npos)
      << lines[2].dump();
  // No half study is left: every entry is a study folder.
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }
  // Again: the three done are skipped, the failed one is tried again.
  EXPECT_NE(test::run(cli() + " batch " + (dir / "studies.txt").string() + " --no-view --out " +
                          (dir / "out").string() + " 2>&1",
                      &log),
            0);
  EXPECT_NE(log.find("idv batch: 1 run, 3 done before, 1 failed"), std::string::npos) << log;
  EXPECT_EQ(jsonLines(dir / "out" / "results.jsonl").size(), 4U);
}

TEST(Batch, AManifestThatCannotBeReadIsRefusedWithTheLine) {
  test::TempDir dir("batch-bad");
  const auto refusal = [&](const std::string& text) {
    std::ofstream(dir / "m.txt") << text;
    std::string log;
    EXPECT_NE(test::run(cli() + " batch " + (dir / "m.txt").string() + " --out " +
                            (dir / "out").string() + " 2>&1",
                        &log),
              0);
    return log;
  };
  const std::string m = (dir / "m.txt").string();
  EXPECT_NE(refusal("a/CT\na/CT\n").find(m + ":2: study 'a_CT' is also on line 1"),
            std::string::npos);
  EXPECT_NE(refusal("pacs:1.2.x\n").find(m + ":1: '1.2.x' is not a Study Instance UID"),
            std::string::npos);
  EXPECT_NE(refusal("# nothing\n").find(m + ": no study listed"), std::string::npos);
  EXPECT_NE(refusal("pacs:1.2.3\n").find("give --pacs AET@HOST:PORT"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out" / "1.2.3" / "report"));
}

TEST(Batch, TheSnakemakeWorkflowRunsTheStudiesOnTwoCores) {
  if (!test::haveProgram("snakemake")) {
    GTEST_SKIP() << "snakemake is not installed (Debian package snakemake): workflow not run";
  }
  test::TempDir dir("batch-snakemake");
  writeStudies(dir.path());
  std::ofstream(dir / "studies.txt") << "p1/CT\np2/CT\np3/CT\n";
  std::string log;
  ASSERT_EQ(
      test::run("cd " + dir.path().string() + " && snakemake -s " +
                    (fs::path(IDV_SOURCE_DIR) / "deploy" / "snakemake" / "Snakefile").string() +
                    " --cores 2 --config manifest=studies.txt out=screening idv=" + cli() + " 2>&1",
                &log),
      0)
      << log;
  const auto lines = jsonLines(dir / "screening" / "results.jsonl");
  ASSERT_EQ(lines.size(), 3U) << log;
  for (const auto& l : lines) {
    EXPECT_EQ(l["status"], "ok") << l.dump();
  }
  EXPECT_NE(log.find("5 of 5 steps (100%) done"), std::string::npos) << log;
}

TEST(Batch, OrthancQueuesANewChestCtAndBatchScreensItFromThePacs) {
  if (!test::OrthancServer::available()) {
    GTEST_SKIP() << "Orthanc is not installed: routing not tested";
  }
  test::TempDir dir("batch-orthanc");
  std::ofstream(dir / "prelude.lua") << "QUEUE = '" << (dir / "queue.txt").string() << "'\n";
  test::OrthancServer::Options o;
  o.modality_port = test::freePort();
  o.lua_scripts = {dir / "prelude.lua",
                   fs::path(IDV_SOURCE_DIR) / "deploy" / "orthanc" / "queue-chest-ct.lua"};
  test::OrthancServer orthanc(o);
  std::string log;
  ASSERT_EQ(test::run(cli() + " phantom thorax --seed 411 --size 160x160x48 --spacing 2.2,2.2,6 " +
                          "--out " + (dir / "p").string() + " 2>&1",
                      &log),
            0);
  ASSERT_EQ(orthanc.upload(dir / "p" / "CT"), 48);
  // The study becomes stable StableAge (1 s) after its last instance; Orthanc then runs the hook.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::string queued;
  while (queued.empty() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    std::ifstream in(dir / "queue.txt");
    std::getline(in, queued);
  }
  ASSERT_EQ(queued.rfind("pacs:", 0), 0U) << "nothing queued within 30 s";
  ASSERT_EQ(test::run(cli() + " batch " + (dir / "queue.txt").string() + " --no-view --pacs " +
                          orthanc.node() + " --out " + (dir / "out").string() + " 2>&1",
                      &log),
            0)
      << log;
  const auto lines = jsonLines(dir / "out" / "results.jsonl");
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0]["status"], "ok") << lines[0].dump();
  EXPECT_EQ("pacs:" + lines[0]["key"].get<std::string>(), queued);
  EXPECT_GT(lines[0]["findings"].get<int>(), 0);
}

}  // namespace
}  // namespace idv
