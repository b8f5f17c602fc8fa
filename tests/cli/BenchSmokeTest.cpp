// `idv bench --quick --out DIR` writes its CSV files and report.md (and the plots when idv-plot
// is built), with the peers (VTK, ITK) and the micro-benchmarks of the same run. A smoke test:
// the report is produced and holds every section; no timing asserted.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "TestSupport.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

TEST(BenchSmoke, QuickReportIsProduced) {
  test::TempDir dir("bench");
  std::string out;
  ASSERT_EQ(test::run(std::string(IDV_CLI) + " bench --quick --out " + (dir / "r").string(), &out),
            0)
      << out;
  for (const char* f : {"effects.csv", "sampling.csv", "preview.csv", "scaling.csv", "report.md"}) {
    EXPECT_TRUE(fs::exists(dir / "r" / f)) << f;
  }
  std::ifstream in(dir / "r" / "report.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string md = ss.str();
  for (const char* section :
       {"## Effect costs", "## Sampling distance", "## Preview resolution", "## Scaling",
        "## Peak memory", "unused effects configured but off", "+ global VPImC"}) {
    EXPECT_NE(md.find(section), std::string::npos) << section;
  }
  // Every effect row has a finite ratio to plain DVR.
  std::ifstream csv(dir / "r" / "effects.csv");
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    const double ratio = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_GT(ratio, 0.0) << line;
    EXPECT_LT(ratio, 1000.0) << line;
    ++rows;
  }
  EXPECT_GE(rows, 11);

  // Peers in the same run (the bench programs are built by default): VTK's ray caster when an
  // X server can be started, ITK's objectness always; each ratio is ours / peer and finite.
  EXPECT_NE(md.find("## Peers (same input and settings, same run)"), std::string::npos);
  std::ifstream peers(dir / "r" / "peers.csv");
  std::getline(peers, line);
  EXPECT_EQ(line, "peer,case,ours_ms,peer_ms,ratio");
  int itk = 0;
  int vtk = 0;
  while (std::getline(peers, line)) {
    const double ratio = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_GT(ratio, 0.0) << line;
    EXPECT_LT(ratio, 100.0) << line;
    itk += line.find("ITK") != std::string::npos ? 1 : 0;
    vtk += line.find("VTK") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(itk, 1);
  if (std::system("command -v xvfb-run > /dev/null 2>&1") == 0) {
    EXPECT_GE(vtk, 3);
  }
  EXPECT_NE(md.find("## Micro-benchmarks"), std::string::npos);
  // Per-stage memory of our detection (time and peak resident set of each stage).
  EXPECT_NE(md.find("## Detection stages (ours): time and peak resident memory"),
            std::string::npos);
  EXPECT_NE(md.find("| lung_mask |"), std::string::npos);
  // Detection by slice thickness: the 1.25 mm chest searched on 2 mm slices and its own.
  EXPECT_NE(md.find("## Detection by slice thickness"), std::string::npos);
  EXPECT_NE(md.find("| 1.25 | 2 mm working grid |"), std::string::npos);
  EXPECT_NE(md.find("| 1.25 | native slices |"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "r" / "micro.csv"));
}

}  // namespace
}  // namespace idv
