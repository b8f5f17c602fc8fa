// The reading flow on a real chest CT (LIDC-IDRI-0001 in ../shared/data; skipped with a message
// when absent): detect -> accept the first finding, reject the rest -> `idv report` gives an SR
// and a SEG that dciodvfy accepts and that carry the accepted nodule's long axis, short axis and
// volume; rejected findings stay out; bad readings and folders are refused with nothing written.
#include <gtest/gtest.h>

#include <fstream>

#include "TestSupport.h"
#include "idv/core/FindingsJson.h"
#include "idv/dicom/MaskReader.h"
#include "idv/dicom/MeasurementReport.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/reading/ReadingJson.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

const fs::path kCt = fs::path(IDV_SHARED_DATA_DIR) / "lidc-idri-0001";

/// One detection run on LIDC-IDRI-0001 (about 15 s) that every part of the flow reads.
struct Flow {
  fs::path dir;
  FindingsFile findings;

  [[nodiscard]] fs::path writeReading(const reading::Reading& r, const std::string& name) const {
    const fs::path f = dir / name;
    reading::writeReadingFile(f, r);
    return f;
  }
  int report(const fs::path& decisions, const fs::path& out, std::string* log) const {
    return test::run(std::string(IDV_CLI) + " report " + kCt.string() + " --findings " +
                         (dir / "findings.json").string() + " --decisions " + decisions.string() +
                         " --out " + out.string() + " 2>&1",
                     log);
  }
};

void expectDciodvfyAccepts(const fs::path& file) {
  if (!test::haveProgram("dciodvfy")) {
    std::printf("dciodvfy not installed: %s not validated\n", file.c_str());
    return;
  }
  std::string out;
  test::run("dciodvfy " + file.string() + " 2>&1", &out);
  EXPECT_EQ(out.find("\nError"), std::string::npos) << out;
  EXPECT_NE(out.rfind("Error", 0), 0u) << out;
}

void acceptFirstRejectRest(const Flow& flow) {
  const auto& found = flow.findings.findings;
  if (found.empty()) {
    ADD_FAILURE() << "LIDC-IDRI-0001: no finding to accept";
    return;
  }
  EXPECT_FALSE(flow.findings.series_uid.empty());
  reading::Reading r(flow.findings.series_uid);
  r.decide(found[0].id, reading::Decision::Accepted);
  r.setNote(found[0].id, "right lower lobe <check>");
  for (std::size_t n = 1; n < found.size(); ++n) {
    r.decide(found[n].id, reading::Decision::Rejected);
  }
  const fs::path out = flow.dir / "report";
  std::string log;
  EXPECT_EQ(flow.report(flow.writeReading(r, "decisions.json"), out, &log), 0) << log;
  std::printf("%s", log.c_str());
  expectDciodvfyAccepts(out / "sr.dcm");
  expectDciodvfyAccepts(out / "seg.dcm");

  const dicom::ReadReport sr = dicom::readMeasurementReport(out / "sr.dcm");
  if (sr.nodules.size() != 1u) {
    ADD_FAILURE() << sr.nodules.size() << " nodules in the SR: rejected findings entered it";
    return;
  }
  const dicom::SrNodule& n = sr.nodules[0];
  const Finding& f = found[0];
  EXPECT_EQ(n.tracking_id, f.id);
  EXPECT_NEAR(n.long_axis_mm, f.long_axis.length_mm, 0.05);
  EXPECT_NEAR(n.short_axis_mm, f.short_axis.length_mm, 0.05);
  EXPECT_NEAR(n.volume_mm3, f.volume_mm3, 0.5);
  EXPECT_NEAR(n.probability, f.probability, 5e-4);
  EXPECT_EQ(n.type, f.type);
  EXPECT_GT(n.long_axis_mm, 3.0);
  EXPECT_EQ(sr.source_series_uid, flow.findings.series_uid);
  EXPECT_FALSE(sr.seg_sop_instance_uid.empty());
  EXPECT_EQ(n.segment, 1);
  // The SEG's segment is the segmentation the volume was measured on.
  const dicom::LoadedSeries ct = dicom::loadPath(kCt);
  const dicom::LoadedMask seg =
      dicom::readSegmentation(out / "seg.dcm", ct.geometry, ct.series_uid);
  const double segmented =
      static_cast<double>(seg.labels.countVoxels(1)) * ct.geometry.voxelVolumeMm3();
  EXPECT_NEAR(segmented, n.volume_mm3, 1.0) << "the SEG is not the nodule the SR measures";

  std::ifstream html(out / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("Suggested Lung-RADS v2022"), std::string::npos);
  EXPECT_NE(page.find("&lt;check&gt;"), std::string::npos) << "the note is not escaped";
  EXPECT_TRUE(fs::exists(out / ("nodule-" + f.id + "-axial.png")));
  EXPECT_TRUE(fs::exists(out / "view-3d.png"));
  if (found.size() > 1) {
    EXPECT_EQ(page.find(">" + found[1].id + "<"), std::string::npos) << "a rejected finding";
  }
}

void noAcceptedNodule(const Flow& flow) {
  reading::Reading r(flow.findings.series_uid);
  for (const Finding& f : flow.findings.findings) {
    r.decide(f.id, reading::Decision::Rejected);
  }
  if (!flow.findings.findings.empty()) {
    r.decide(flow.findings.findings[0].id, reading::Decision::Uncertain);
  }
  const fs::path out = flow.dir / "empty-report";
  std::string log;
  EXPECT_EQ(flow.report(flow.writeReading(r, "none.json"), out, &log), 0) << log;
  const dicom::ReadReport sr = dicom::readMeasurementReport(out / "sr.dcm");
  EXPECT_TRUE(sr.nodules.empty());
  EXPECT_TRUE(sr.no_nodule_statement);
  EXPECT_FALSE(fs::exists(out / "seg.dcm")) << "a SEG needs a segment";
  expectDciodvfyAccepts(out / "sr.dcm");
  std::ifstream html(out / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("No lung nodule reported"), std::string::npos);
  EXPECT_NE(page.find("Uncertain findings"), std::string::npos);
}

void badReadingsAndFolders(const Flow& flow) {
  std::string log;
  // A reading of another series.
  reading::Reading other("1.2.3.4");
  EXPECT_NE(flow.report(flow.writeReading(other, "other.json"), flow.dir / "r1", &log), 0);
  EXPECT_NE(log.find("1.2.3.4"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(flow.dir / "r1"));
  // A decision on a finding the findings file does not hold.
  reading::Reading unknown(flow.findings.series_uid);
  unknown.decide("F99", reading::Decision::Accepted);
  EXPECT_NE(flow.report(flow.writeReading(unknown, "unknown.json"), flow.dir / "r2", &log), 0);
  EXPECT_NE(log.find("F99"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(flow.dir / "r2"));
  // An output folder that cannot be made (a file is in the way) or already holds files.
  reading::Reading ok(flow.findings.series_uid);
  std::ofstream(flow.dir / "file") << "x";
  EXPECT_NE(flow.report(flow.writeReading(ok, "ok.json"), flow.dir / "file" / "r3", &log), 0);
  EXPECT_NE(log.find("file"), std::string::npos) << log;
  fs::create_directories(flow.dir / "full");
  std::ofstream(flow.dir / "full" / "keep.txt") << "x";
  EXPECT_NE(flow.report(flow.dir / "ok.json", flow.dir / "full", &log), 0);
  EXPECT_TRUE(fs::exists(flow.dir / "full" / "keep.txt"));
  for (const auto& e : fs::directory_iterator(flow.dir)) {
    EXPECT_EQ(e.path().filename().string().rfind(".", 0), std::string::npos)
        << "a staging folder was left: " << e.path();
  }
}

TEST(ReportFlow, DetectDecideAndReportOnLidc0001) {
  if (!fs::exists(kCt)) {
    GTEST_SKIP() << "shared data not found at " << kCt << "; the reading flow is not tested";
  }
  const test::TempDir dir("report-flow");
  std::string out;
  ASSERT_EQ(test::run(std::string(IDV_CLI) + " detect " + kCt.string() + " --out " +
                          (dir.path() / "findings.json").string() + " 2>&1",
                      &out),
            0)
      << out;
  const Flow flow{dir.path(), readFindingsReport(dir.path() / "findings.json")};
  {
    SCOPED_TRACE("accept the first finding, reject the rest");
    acceptFirstRejectRest(flow);
  }
  {
    SCOPED_TRACE("no accepted nodule");
    noAcceptedNodule(flow);
  }
  {
    SCOPED_TRACE("bad readings and folders");
    badReadingsAndFolders(flow);
  }
}

}  // namespace
}  // namespace idv
