// `idv bench --quick --out DIR` writes its CSV files and report.md (and the plots when idv-plot
// is built), with the peers (VTK, ITK) and the micro-benchmarks of the same run. A smoke test:
// the report is produced and holds every section, and its ratios are what their own columns
// say; no timing asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.h"

namespace idv {
namespace {

/// The last n comma-separated fields of a CSV line as numbers (the leading fields may be quoted
/// text with commas); fewer when the line has fewer or one does not parse.
std::vector<double> lastNumbers(const std::string& line, int n) {
  std::vector<double> out;
  std::size_t end = line.size();
  for (int f = 0; f < n; ++f) {
    const std::size_t comma = line.rfind(',', end == 0 ? 0 : end - 1);
    if (comma == std::string::npos) {
      return {};
    }
    try {
      out.insert(out.begin(), std::stod(line.substr(comma + 1, end - comma - 1)));
    } catch (const std::exception&) {
      return {};
    }
    end = comma;
  }
  return out;
}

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
  // Every effect row is measured against the same plain-DVR frame time, and its ratio is its
  // time over that one (no bound on the times themselves: speed targets live in bench/); the
  // plain row is its own reference.
  std::ifstream csv(dir / "r" / "effects.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "case,ours_ms,plain_dvr_ms,ratio");
  int rows = 0;
  double reference = -1.0;
  while (std::getline(csv, line)) {
    const std::vector<double> v = lastNumbers(line, 3);  // ours_ms, plain_dvr_ms, ratio
    ASSERT_EQ(v.size(), 3u) << line;
    EXPECT_TRUE(std::isfinite(v[0]) && v[0] > 0.0) << line;
    if (reference < 0.0) {
      reference = v[1];
      EXPECT_EQ(line.rfind("\"plain DVR\",", 0), 0u) << "the first row is plain DVR: " << line;
      EXPECT_DOUBLE_EQ(v[0], v[1]) << line;
    }
    EXPECT_DOUBLE_EQ(v[1], reference) << line;
    EXPECT_NEAR(v[2], v[0] / v[1], 1e-4 * v[2]) << line;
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
    const std::vector<double> v = lastNumbers(line, 3);  // ours_ms, peer_ms, ratio
    ASSERT_EQ(v.size(), 3u) << line;
    EXPECT_TRUE(std::isfinite(v[0]) && v[0] > 0.0 && std::isfinite(v[1]) && v[1] > 0.0) << line;
    EXPECT_NEAR(v[2], v[0] / v[1], 1e-4 * v[2]) << line;  // ours / peer, from the same run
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
  // Breast DCE: the same study with motion correction off and on.
  EXPECT_NE(md.find("## Breast DCE-MRI: motion correction on and off"), std::string::npos);
  EXPECT_NE(md.find("| 301 | off |"), std::string::npos);
  EXPECT_NE(md.find("| 301 | on |"), std::string::npos);
}

}  // namespace
}  // namespace idv
