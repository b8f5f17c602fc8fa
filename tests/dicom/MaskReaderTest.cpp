// DICOM SEG and RTSTRUCT onto the grid of their series.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "DicomFixtures.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/MaskReader.h"
#include "idv/dicom/SegWriter.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

struct SegFixture {
  test::SyntheticSeries series;
  LabelVolume labels;
};

SegFixture writeSeg(const fs::path& dir) {
  SegFixture f{test::writeRampSeries(dir / "ct", {24, 16, 6}, {0.8, 0.8, 2.0}), {}};
  f.labels = LabelVolume(f.series.volume.geometry());
  f.labels.setLabel({1, "tumour", {255, 210, 0}});
  f.labels.setLabel({2, "node", {0, 128, 255}});
  for (std::int64_t k = 1; k < 5; ++k) {
    for (std::int64_t j = 3; j < 9; ++j) {
      for (std::int64_t i = 2 + k; i < 10; ++i) {
        f.labels.voxels().at(i, j, k) = 1;
      }
    }
  }
  f.labels.voxels().at(20, 12, 3) = 2;
  dicom::writeSegmentation(f.labels, f.series.written, {}, dir / "seg.dcm");
  return f;
}

bool sameLabels(const LabelVolume& a, const LabelVolume& b) {
  return std::equal(a.voxels().voxels().begin(), a.voxels().voxels().end(),
                    b.voxels().voxels().begin());
}

TEST(MaskReader, SegReadsBackOntoItsSeriesWithNamesAndColours) {
  test::TempDir dir("seg");
  const SegFixture f = writeSeg(dir.path());
  const auto mask = dicom::readSegmentation(dir / "seg.dcm", f.series.volume.geometry(),
                                            f.series.written.series_uid);
  EXPECT_TRUE(sameLabels(mask.labels, f.labels));
  ASSERT_EQ(mask.labels.labels().size(), 2u);
  EXPECT_EQ(mask.labels.label(1)->name, "tumour");
  const auto rgb = mask.labels.label(2)->rgb;
  EXPECT_NEAR(rgb[2], 255, 2);  // CIELab round trip keeps the colour
  EXPECT_NEAR(rgb[0], 0, 2);
  EXPECT_EQ(mask.referenced_series_uids, std::vector<std::string>{f.series.written.series_uid});
}

TEST(MaskReader, ALabelVolumeExportsAsSegReferencingTheLoadedSeries) {
  test::TempDir dir("seg-export");
  const auto s = test::writeRampSeries(dir / "ct", {24, 16, 6}, {0.8, 0.8, 2.0});
  const auto loaded = dicom::loadPath(dir / "ct");
  LabelVolume nodules(loaded.geometry);
  nodules.setLabel({1, "nodule 1", {230, 40, 40}});
  nodules.voxels().at(5, 5, 2) = 1;
  nodules.voxels().at(6, 5, 2) = 1;
  nodules.voxels().at(5, 5, 3) = 1;
  dicom::writeSegmentation(nodules, loaded.reference(), {}, dir / "export" / "nodules.dcm");
  const auto back =
      dicom::readSegmentation(dir / "export" / "nodules.dcm", loaded.geometry, loaded.series_uid);
  EXPECT_TRUE(sameLabels(back.labels, nodules));
  if (test::haveProgram("dciodvfy")) {
    std::string out;
    test::run("dciodvfy " + (dir / "export" / "nodules.dcm").string(), &out);
    EXPECT_EQ(out.find("\nError"), std::string::npos) << out;
    EXPECT_NE(out.rfind("Error", 0), 0u) << out;
  }
}

TEST(MaskReader, SegFramesStoredOutOfOrderArePlacedByTheirPositions) {
  test::TempDir dir("seg-order");
  const SegFixture f = writeSeg(dir.path());
  // Reverse the frames: per-frame items and the bit-packed frames with them.
  test::editFile(dir / "seg.dcm", [](DcmDataset& d) {
    DcmSequenceOfItems* frames = nullptr;
    d.findAndGetSequence(DCM_PerFrameFunctionalGroupsSequence, frames);
    const unsigned long n = frames->card();
    std::vector<DcmItem*> items;
    for (unsigned long i = 0; i < n; ++i)
      items.push_back(frames->remove(0UL));
    for (unsigned long i = 0; i < n; ++i)
      frames->insert(items[n - 1 - i]);
    const Uint8* px = nullptr;
    unsigned long bytes = 0;
    d.findAndGetUint8Array(DCM_PixelData, px, &bytes);
    const unsigned long perFrame = 24 * 16 / 8;
    std::vector<Uint8> reordered(bytes);
    for (unsigned long i = 0; i < n; ++i) {
      std::copy_n(px + (n - 1 - i) * perFrame, perFrame,
                  reordered.begin() + static_cast<long>(i * perFrame));
    }
    d.putAndInsertUint8Array(DCM_PixelData, reordered.data(), bytes);
  });
  const auto mask = dicom::readSegmentation(dir / "seg.dcm", f.series.volume.geometry());
  EXPECT_TRUE(sameLabels(mask.labels, f.labels));
}

TEST(MaskReader, FractionalSegIsThresholdedAtHalfItsMaximum) {
  test::TempDir dir("seg-frac");
  const SegFixture f = writeSeg(dir.path());
  // Rewrite the binary SEG as a fractional one: 200/255 where set, 100/255 (below half) in a
  // band around it, 0 elsewhere.
  test::editFile(dir / "seg.dcm", [](DcmDataset& d) {
    const Uint8* px = nullptr;
    unsigned long bytes = 0;
    d.findAndGetUint8Array(DCM_PixelData, px, &bytes);
    std::vector<Uint8> frac(bytes * 8);
    for (std::size_t i = 0; i < frac.size(); ++i) {
      const bool set = ((px[i / 8] >> (i % 8)) & 1u) != 0;
      frac[i] = set ? 200 : (i % 3 == 0 ? 100 : 0);
    }
    d.putAndInsertString(DCM_SegmentationType, "FRACTIONAL");
    d.putAndInsertString(DCM_SegmentationFractionalType, "PROBABILITY");
    d.putAndInsertUint16(DCM_MaximumFractionalValue, 255);
    d.putAndInsertUint16(DCM_BitsAllocated, 8);
    d.putAndInsertUint16(DCM_BitsStored, 8);
    d.putAndInsertUint16(DCM_HighBit, 7);
    d.putAndInsertUint8Array(DCM_PixelData, frac.data(), static_cast<unsigned long>(frac.size()));
  });
  const auto mask = dicom::readSegmentation(dir / "seg.dcm", f.series.volume.geometry(),
                                            f.series.written.series_uid);
  EXPECT_TRUE(sameLabels(mask.labels, f.labels));
}

TEST(MaskReader, SegReferencingAnotherSeriesIsRefused) {
  test::TempDir dir("seg-ref");
  const SegFixture f = writeSeg(dir.path());
  try {
    dicom::readSegmentation(dir / "seg.dcm", f.series.volume.geometry(), "1.2.3.4.5");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not the loaded series 1.2.3.4.5"), std::string::npos)
        << e.what();
  }
  // A grid the frames do not lie on is refused too.
  const Geometry shifted(f.series.volume.geometry().size(), f.series.volume.geometry().spacing(),
                         f.series.volume.geometry().origin() + Vec3{0, 0, 1.0});
  EXPECT_THROW(dicom::readSegmentation(dir / "seg.dcm", shifted), InputError);
}

/// An RTSTRUCT with one ROI: a circle of radius r (mm) and an inner hole of radius rh on
/// slices 1..3, as polygons of 72 points in LPS.
void writeRtStruct(const fs::path& file, const test::SyntheticSeries& s, double r, double rh) {
  DcmFileFormat ff;
  DcmDataset& d = *ff.getDataset();
  d.putAndInsertString(DCM_SOPClassUID, UID_RTStructureSetStorage);
  d.putAndInsertString(DCM_SOPInstanceUID, dicom::newUid().c_str());
  d.putAndInsertString(DCM_Modality, "RTSTRUCT");
  d.putAndInsertString(DCM_StudyInstanceUID, s.written.study_uid.c_str());
  d.putAndInsertString(DCM_SeriesInstanceUID, dicom::newUid().c_str());
  DcmItem* fr = nullptr;
  d.findOrCreateSequenceItem(DCM_ReferencedFrameOfReferenceSequence, fr, 0);
  DcmItem* st = nullptr;
  fr->findOrCreateSequenceItem(DCM_RTReferencedStudySequence, st, 0);
  DcmItem* se = nullptr;
  st->findOrCreateSequenceItem(DCM_RTReferencedSeriesSequence, se, 0);
  se->putAndInsertString(DCM_SeriesInstanceUID, s.written.series_uid.c_str());
  DcmItem* roi = nullptr;
  d.findOrCreateSequenceItem(DCM_StructureSetROISequence, roi, 0);
  roi->putAndInsertString(DCM_ROINumber, "7");
  roi->putAndInsertString(DCM_ROIName, "GTV");
  DcmItem* rc = nullptr;
  d.findOrCreateSequenceItem(DCM_ROIContourSequence, rc, 0);
  rc->putAndInsertString(DCM_ReferencedROINumber, "7");
  rc->putAndInsertString(DCM_ROIDisplayColor, "0\\255\\0");
  const Geometry& g = s.volume.geometry();
  const Vec3 c = g.indexToLps(Vec3{15.5, 15.5, 0});
  int n = 0;
  for (std::int64_t k = 1; k <= 3; ++k) {
    for (double radius : {r, rh}) {
      DcmItem* ci = nullptr;
      rc->findOrCreateSequenceItem(DCM_ContourSequence, ci, n++);
      ci->putAndInsertString(DCM_ContourGeometricType, "CLOSED_PLANAR");
      std::string data;
      for (int a = 0; a < 72; ++a) {
        const double t = 2.0 * std::numbers::pi * a / 72.0;
        const Vec3 p = g.indexToLps(Vec3{0, 0, static_cast<double>(k)});
        data += (a ? "\\" : "") + std::to_string(c[0] + radius * std::cos(t)) + "\\" +
                std::to_string(c[1] + radius * std::sin(t)) + "\\" + std::to_string(p[2]);
      }
      ci->putAndInsertString(DCM_ContourData, data.c_str());
      ci->putAndInsertString(DCM_NumberOfContourPoints, "72");
    }
  }
  ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
}

TEST(MaskReader, RtStructContoursRasteriseWithHolesToTheRightArea) {
  test::TempDir dir("rt");
  const auto s = test::writeRampSeries(dir / "ct", {32, 32, 5}, {0.5, 0.5, 2.0});
  writeRtStruct(dir / "rt.dcm", s, 6.0, 2.0);
  const auto mask = dicom::readRtStruct(dir / "rt.dcm", s.volume.geometry(), s.written.series_uid);
  ASSERT_EQ(mask.labels.labels().size(), 1u);
  EXPECT_EQ(mask.labels.label(1)->name, "GTV");
  EXPECT_EQ(mask.labels.label(1)->rgb, (std::array<std::uint8_t, 3>{0, 255, 0}));
  // Annulus area pi (6^2 - 2^2) = 100.5 mm^2 per slice, on 0.25 mm^2 pixels.
  for (std::int64_t k = 0; k < 5; ++k) {
    std::int64_t n = 0;
    for (auto v : mask.labels.voxels().slice(k))
      n += v == 1 ? 1 : 0;
    const double area = static_cast<double>(n) * 0.25;
    if (k >= 1 && k <= 3) {
      EXPECT_NEAR(area, std::numbers::pi * (36.0 - 4.0), 4.0) << k;
    } else {
      EXPECT_EQ(n, 0) << k;
    }
  }
  EXPECT_EQ(mask.labels.voxels().at(15, 15, 2), 0);  // the hole
  EXPECT_EQ(mask.labels.voxels().at(15, 23, 2), 1);  // 4 mm out: in the ring
  EXPECT_THROW(dicom::readRtStruct(dir / "rt.dcm", s.volume.geometry(), "9.9.9"), InputError);
}

}  // namespace
}  // namespace idv
