// The TID 1500 measurement report: written through dcmsr, read back with equal values, valid
// for dciodvfy and readable by dsrdump; its patient and study are the CT's; an empty report
// says "no nodule"; bad input is refused with the file named and nothing written.
#include <gtest/gtest.h>

#include "DicomFixtures.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/MeasurementReport.h"
#include "idv/dicom/SegWriter.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

struct Written {
  dicom::LoadedSeries ct;
  dicom::WrittenSegmentation seg;
  dicom::SrReferences refs;
};

Written writeCtAndSeg(const fs::path& dir) {
  test::writeRampSeries(dir / "ct", {24, 16, 6}, {0.8, 0.8, 2.0});
  Written w{dicom::loadPath(dir / "ct"), {}, {}};
  LabelVolume nodules(w.ct.geometry);
  nodules.setLabel({1, "F01", {230, 40, 40}});
  nodules.setLabel({2, "A01", {230, 40, 40}});
  nodules.voxels().at(5, 5, 2) = 1;
  nodules.voxels().at(6, 5, 2) = 1;
  nodules.voxels().at(15, 9, 3) = 2;
  w.seg = dicom::writeSegmentation(nodules, w.ct.reference(), {}, dir / "seg.dcm");
  w.refs.ct_file = w.ct.source_files.front();
  w.refs.ct = w.ct.reference();
  w.refs.seg_sop_instance_uid = w.seg.sop_instance_uid;
  w.refs.seg_series_uid = w.seg.series_uid;
  return w;
}

void expectDciodvfyAccepts(const fs::path& file) {
  if (test::haveProgram("dciodvfy")) {
    std::string out;
    test::run("dciodvfy " + file.string() + " 2>&1", &out);
    EXPECT_EQ(out.find("\nError"), std::string::npos) << out;
    EXPECT_NE(out.rfind("Error", 0), 0u) << out;
  }
}

void expectValid(const fs::path& file) {
  expectDciodvfyAccepts(file);
  if (test::haveProgram("dsrdump")) {
    std::string out;
    EXPECT_EQ(test::run("dsrdump " + file.string() + " 2>&1", &out), 0) << out;
    EXPECT_NE(out.find("Imaging Measurement Report"), std::string::npos) << out;
  }
}

TEST(MeasurementReport, RoundTripKeepsEveryNodulesValuesAndReferences) {
  test::TempDir dir("sr");
  const Written w = writeCtAndSeg(dir.path());
  ASSERT_EQ(w.seg.segments.size(), 2u);
  dicom::SrNodule a;
  a.tracking_id = "F01";
  a.type = FindingType::PartSolid;
  a.side = BodySide::Left;
  a.long_axis_mm = 30.04;
  a.short_axis_mm = 16.36;
  a.volume_mm3 = 7264.4;
  a.probability = 0.8734;
  a.segment = w.seg.segments[0].second;
  dicom::SrNodule b;
  b.tracking_id = "A01";
  b.tracking_uid = "1.2.826.0.1.3680043.8.498.1";
  b.type = FindingType::GroundGlass;
  b.side = BodySide::Right;
  b.long_axis_mm = 6.0;
  b.short_axis_mm = 5.0;
  b.volume_mm3 = 80.0;
  b.segment = w.seg.segments[1].second;
  const fs::path file = dir / "sr.dcm";
  const dicom::WrittenReport written = dicom::writeMeasurementReport(file, w.refs, {a, b});

  const dicom::ReadReport back = dicom::readMeasurementReport(file);
  EXPECT_EQ(back.sop_instance_uid, written.sop_instance_uid);
  EXPECT_EQ(back.study_uid, w.ct.study_uid);
  EXPECT_EQ(back.patient_id, w.ct.patient_id);
  EXPECT_EQ(back.source_series_uid, w.ct.series_uid);
  EXPECT_EQ(back.seg_sop_instance_uid, w.seg.sop_instance_uid);
  EXPECT_FALSE(back.no_nodule_statement);
  ASSERT_EQ(back.nodules.size(), 2u);
  const dicom::SrNodule& x = back.nodules[0];
  EXPECT_EQ(x.tracking_id, "F01");
  EXPECT_FALSE(x.tracking_uid.empty());
  EXPECT_EQ(x.type, FindingType::PartSolid);
  EXPECT_EQ(x.side, BodySide::Left);
  EXPECT_DOUBLE_EQ(x.long_axis_mm, 30.0);  // written to 0.1 mm
  EXPECT_DOUBLE_EQ(x.short_axis_mm, 16.4);
  EXPECT_DOUBLE_EQ(x.volume_mm3, 7264.0);  // to 1 mm3
  EXPECT_DOUBLE_EQ(x.probability, 0.873);
  EXPECT_EQ(x.segment, a.segment);
  const dicom::SrNodule& y = back.nodules[1];
  EXPECT_EQ(y.tracking_id, "A01");
  EXPECT_EQ(y.tracking_uid, b.tracking_uid);
  EXPECT_EQ(y.type, FindingType::GroundGlass);
  EXPECT_EQ(y.side, BodySide::Right);
  EXPECT_LT(y.probability, 0.0) << "a reader's nodule has no detection probability";
  EXPECT_EQ(y.segment, b.segment);
  expectValid(file);
  expectDciodvfyAccepts(dir / "seg.dcm");
}

TEST(MeasurementReport, AReportWithNoNoduleIsStillAValidReport) {
  test::TempDir dir("sr-empty");
  const Written w = writeCtAndSeg(dir.path());
  dicom::SrReferences refs = w.refs;
  refs.seg_sop_instance_uid.clear();
  const fs::path file = dir / "empty.dcm";
  dicom::writeMeasurementReport(file, refs, {});
  const dicom::ReadReport back = dicom::readMeasurementReport(file);
  EXPECT_TRUE(back.nodules.empty());
  EXPECT_TRUE(back.no_nodule_statement);
  EXPECT_EQ(back.study_uid, w.ct.study_uid);
  expectValid(file);
}

TEST(MeasurementReport, BadInputIsRefusedAndNothingIsWritten) {
  test::TempDir dir("sr-bad");
  const Written w = writeCtAndSeg(dir.path());
  dicom::SrNodule n;
  n.tracking_id = "F01";
  n.long_axis_mm = std::nan("");
  EXPECT_THROW(dicom::writeMeasurementReport(dir / "nan.dcm", w.refs, {n}), InputError);
  EXPECT_FALSE(fs::exists(dir / "nan.dcm"));
  dicom::SrReferences noCt = w.refs;
  noCt.ct_file = dir / "missing.dcm";
  try {
    dicom::writeMeasurementReport(dir / "x.dcm", noCt, {});
    FAIL() << "wrote a report with no CT to take the patient from";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.dcm"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "x.dcm"));
  // Not an SR, and an SR that is not a measurement report.
  EXPECT_THROW(dicom::readMeasurementReport(w.ct.source_files.front()), InputError);
  EXPECT_THROW(dicom::readMeasurementReport(dir / "nothing.dcm"), InputError);
}

}  // namespace
}  // namespace idv
