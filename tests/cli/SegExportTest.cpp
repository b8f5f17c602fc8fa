// Privacy of an exported SEG: `idv detect --seg` writes a Segmentation that keeps what it needs
// to be filed with its source -- patient name and ID, study, frame of reference and the
// referenced series and images -- and nothing more: institution, operators, physicians, birth
// date and private attributes of the source stay out of it.
#include <gtest/gtest.h>

#include "TestSupport.h"

namespace idv {
namespace {

TEST(SegExport, KeepsTheReferencesItNeedsAndNothingMore) {
  if (!test::haveProgram("dcmodify") || !test::haveProgram("dcmdump")) {
    GTEST_SKIP() << "dcmodify/dcmdump (package dcmtk) not installed";
  }
  test::TempDir dir("seg-privacy");
  const std::string cli = IDV_CLI;
  std::string out;
  ASSERT_EQ(test::run(cli + " phantom thorax --out " + (dir / "t").string() +
                          " --size 256x256x80 --spacing 1.4,1.4,4.0 --effects noise",
                      &out),
            0)
      << out;
  // The source carries what a real export would: identifying attributes beyond the references.
  ASSERT_EQ(test::run("dcmodify -nb -i \"(0008,0080)=General Hospital\" -i "
                      "\"(0008,1070)=OPERATOR^ONE\" -i \"(0008,0090)=REFERRER^DR\" -i "
                      "\"(0010,0030)=19600101\" -i \"(0029,0010)=ACME 1.0\" " +
                          (dir / "t" / "CT").string() + "/*",
                      &out),
            0)
      << out;
  ASSERT_EQ(test::run(cli + " detect " + (dir / "t" / "CT").string() + " --out " +
                          (dir / "f.json").string() + " --seg " + (dir / "seg.dcm").string() +
                          " --timings",
                      &out),
            0)
      << out;
  // --timings lists every stage, from the lung mask to the report.
  for (const char* stage : {"lung_mask ", "crop ", "hessian_sigma_", "subsolid_sigma_", "merge ",
                            "features ", "report "}) {
    EXPECT_NE(out.find(std::string("  ") + stage), std::string::npos) << stage << "\n" << out;
  }
  std::string source;
  ASSERT_EQ(
      test::run("ls " + (dir / "t" / "CT").string() + "/* | head -1 | xargs dcmdump -q", &source),
      0);
  std::string seg;
  ASSERT_EQ(test::run("dcmdump -q +P 0010,0010 +P 0010,0020 +P 0020,000d +P 0020,0052 +P "
                      "0008,1115 +P 0008,0080 +P 0008,1070 +P 0008,0090 +P 0010,0030 +P "
                      "0029,0010 " +
                          (dir / "seg.dcm").string(),
                      &seg),
            0)
      << seg;
  // Present and equal to the source.
  for (const char* tag : {"(0010,0010)", "(0010,0020)", "(0020,000d)", "(0020,0052)"}) {
    const auto a = source.find(tag);
    ASSERT_NE(a, std::string::npos) << tag;
    const std::string value = source.substr(a, source.find('\n', a) - a);
    EXPECT_NE(seg.find(value.substr(0, value.find('#'))), std::string::npos)
        << tag << " differs or is missing: " << seg;
  }
  EXPECT_NE(seg.find("(0008,1115)"), std::string::npos) << "no ReferencedSeriesSequence";
  // None of the other identifying values (type 2 attributes the IOD requires may be present,
  // empty).
  for (const char* value :
       {"General Hospital", "OPERATOR^ONE", "REFERRER^DR", "19600101", "ACME"}) {
    EXPECT_EQ(seg.find(value), std::string::npos) << value << " leaked into the SEG: " << seg;
  }
  EXPECT_EQ(seg.find("(0029,0010)"), std::string::npos) << "a private attribute leaked";
}

}  // namespace
}  // namespace idv
