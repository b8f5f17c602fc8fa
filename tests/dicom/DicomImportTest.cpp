// Import edge cases built with DCMTK, as PACS exports produce them.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "DicomFixtures.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/dicom/SeriesWriter.h"

namespace idv {
namespace {

namespace fs = std::filesystem;
using dicom::filesIn;

bool sameVoxels(const dicom::LoadedSeries& l, const CtVolume& v) {
  if (l.isFloat() || !l.geometry.sameGrid(v.geometry(), 1e-4)) {
    return false;
  }
  const auto& a = l.int16_phases.at(0);
  return std::equal(a.voxels().begin(), a.voxels().end(), v.voxels().begin());
}

TEST(DicomImport, ShuffledNamesAndReversedInstanceNumbersSortByPosition) {
  test::TempDir dir("shuffle");
  const auto s = test::writeRampSeries(dir / "in");
  std::vector<fs::path> files = filesIn(dir / "in");
  std::mt19937 rng(3);
  std::vector<int> names(files.size());
  std::iota(names.begin(), names.end(), 0);
  std::shuffle(names.begin(), names.end(), rng);
  fs::create_directories(dir / "out");
  for (std::size_t i = 0; i < files.size(); ++i) {
    test::editFile(files[i], [&](DcmDataset& d) {
      d.putAndInsertString(DCM_InstanceNumber, std::to_string(100 - i).c_str());
    });
    fs::rename(files[i], dir / "out" / ("x" + std::to_string(names[i])));  // no extension
  }
  const auto loaded = dicom::loadPath(dir / "out");
  EXPECT_TRUE(sameVoxels(loaded, s.volume));
  EXPECT_TRUE(loaded.warnings.empty());
}

TEST(DicomImport, NonDicomFilesAreSkippedAndCountedInNestedFolders) {
  test::TempDir dir("nested");
  test::writeRampSeries(dir / "a" / "b" / "series");
  std::ofstream(dir / "README.txt") << "not dicom";
  std::ofstream(dir / "a" / "thumb.png") << "\x89PNG....";
  const auto scanned = dicom::scan(dir.path());
  EXPECT_EQ(scanned.dicom_files, 8u);
  EXPECT_EQ(scanned.non_dicom_skipped, 2u);
  ASSERT_EQ(scanned.allSeries().size(), 1u);
  EXPECT_EQ(scanned.allSeries().front()->images.size(), 8u);
}

TEST(DicomImport, GantryTiltIsCorrectedByShearWithAWarning) {
  test::TempDir dir("tilt");
  const auto s = test::writeRampSeries(dir / "ct", {20, 20, 6}, {1.0, 1.0, 2.0});
  // A rod along the patient axis at fixed (x, y): a tilted acquisition sees it move by
  // 2 tan(20) = 0.728 mm per slice in y; its slices are positioned accordingly.
  const double shift = 2.0 * std::tan(20.0 * std::numbers::pi / 180.0);
  const auto files = filesIn(dir / "ct");
  for (std::size_t k = 0; k < files.size(); ++k) {
    test::editFile(files[k], [&](DcmDataset& d) {
      const Vec3 p = s.volume.geometry().indexToLps(Index3{0, 0, static_cast<std::int64_t>(k)});
      const std::string ipp = std::to_string(p[0]) + "\\" +
                              std::to_string(p[1] + shift * static_cast<double>(k)) + "\\" +
                              std::to_string(p[2]);
      d.putAndInsertString(DCM_ImagePositionPatient, ipp.c_str());
      // Content linear in physical y: HU = 100 + 20 (y - y0) mm. Slice k's row j sits at
      // y = y0 + shift k + j, so a correct shear brings every slice back to 100 + 20 j.
      std::vector<Uint16> px(400, 0);
      for (int j = 0; j < 20; ++j) {
        for (int i = 0; i < 20; ++i) {
          px[static_cast<std::size_t>(i + 20 * j)] = static_cast<Uint16>(
              std::lround(1024 + 100 + 20.0 * (j + shift * static_cast<double>(k))));
        }
      }
      d.putAndInsertUint16Array(DCM_PixelData, px.data(), 400);
    });
  }
  const auto loaded = dicom::loadPath(dir / "ct");
  ASSERT_FALSE(loaded.warnings.empty());
  EXPECT_NE(loaded.warnings.front().find("gantry tilt of 20 degrees"), std::string::npos)
      << loaded.warnings.front();
  // After the shear every slice shows the same physical rows (rows 4.. are inside every
  // shifted source slice).
  const auto& v = loaded.int16_phases.at(0);
  for (std::int64_t k = 0; k < v.size().z; ++k) {
    for (std::int64_t j = 4; j < 20; ++j) {
      EXPECT_NEAR(v.at(7, j, k), 100 + 20 * j, 1.0) << "slice " << k << " row " << j;
    }
  }
}

TEST(DicomImport, LocalizersAreListedApartAndNotStacked) {
  test::TempDir dir("scout");
  dicom::SeriesMetadata meta;
  const auto s = test::writeRampSeries(dir / "ct", {16, 12, 8}, {0.8, 0.7, 2.5}, identity3(), meta);
  // A sagittal scout and a LOCALIZER-typed image in the same series.
  const Mat3 sag{0, 0, 1, 1, 0, 0, 0, 1, 0};
  CtVolume scout(Geometry({16, 12, 1}, {1, 1, 1}, {0, -50, -120}, sag), 0);
  meta.series_uid = s.written.series_uid;
  meta.study_uid = s.written.study_uid;
  meta.frame_of_reference_uid = s.written.frame_of_reference_uid;
  dicom::writeCtSeries(scout, meta, dir / "scout1");
  dicom::writeCtSeries(CtVolume(Geometry({16, 12, 1}, {0.8, 0.7, 1}, {-20, 15.5, 300}), 0), meta,
                       dir / "scout2");
  test::editFile(filesIn(dir / "scout2").front(), [](DcmDataset& d) {
    d.putAndInsertString(DCM_ImageType, "ORIGINAL\\PRIMARY\\LOCALIZER");
  });
  const auto scanned = dicom::scan(dir.path());
  ASSERT_EQ(scanned.allSeries().size(), 1u);
  const auto* series = scanned.allSeries().front();
  EXPECT_EQ(series->localizers.size(), 2u);
  EXPECT_EQ(series->stacks.size(), 1u);
  EXPECT_TRUE(sameVoxels(dicom::loadSeries(*series), s.volume));
}

TEST(DicomImport, TwoSeriesAndTwoOrientationsInOneFolderAreNeverMixed) {
  test::TempDir dir("mixed");
  const auto axial = test::writeRampSeries(dir / "a");
  const Mat3 coronal{1, 0, 0, 0, 0, -1, 0, 1, 0};
  const auto cor = test::writeRampSeries(dir / "b", {16, 12, 5}, {0.8, 0.7, 3.0}, coronal);
  // And a third series holding two orientations under one SeriesInstanceUID.
  dicom::SeriesMetadata meta;
  meta.series_uid = "1.2.826.0.1.3680043.10.999.1";
  test::writeRampSeries(dir / "c1", {16, 12, 4}, {0.8, 0.7, 2.5}, identity3(), meta);
  test::writeRampSeries(dir / "c2", {16, 12, 4}, {0.8, 0.7, 2.5}, coronal, meta);
  const auto scanned = dicom::scan(dir.path());
  ASSERT_EQ(scanned.allSeries().size(), 3u);
  EXPECT_TRUE(
      sameVoxels(dicom::loadSeries(*scanned.findSeries(axial.written.series_uid)), axial.volume));
  EXPECT_TRUE(
      sameVoxels(dicom::loadSeries(*scanned.findSeries(cor.written.series_uid)), cor.volume));
  const auto* mixed = scanned.findSeries(meta.series_uid);
  ASSERT_NE(mixed, nullptr);
  EXPECT_EQ(mixed->stacks.size(), 2u);
  ASSERT_FALSE(mixed->warnings.empty());
  EXPECT_NE(mixed->warnings.front().find("2 image layouts"), std::string::npos);
  EXPECT_EQ(dicom::loadSeries(*mixed, 1).geometry.size().z, 4);
}

TEST(DicomImport, Monochrome1KeepsValuesAndFlagsDisplayInversion) {
  test::TempDir dir("mono1");
  const auto s = test::writeRampSeries(dir / "ct");
  for (const auto& f : filesIn(dir / "ct")) {
    test::editFile(f, [](DcmDataset& d) {
      d.putAndInsertString(DCM_PhotometricInterpretation, "MONOCHROME1");
    });
  }
  const auto loaded = dicom::loadPath(dir / "ct");
  EXPECT_TRUE(loaded.monochrome1);
  EXPECT_TRUE(sameVoxels(loaded, s.volume));
}

TEST(DicomImport, EveryLosslessTransferSyntaxLoadsToIdenticalVoxels) {
  const std::pair<E_TransferSyntax, const char*> syntaxes[] = {
      {EXS_LittleEndianImplicit, "implicit LE"},     {EXS_BigEndianExplicit, "big endian"},
      {EXS_DeflatedLittleEndianExplicit, "deflate"}, {EXS_JPEGProcess14SV1, "JPEG lossless"},
      {EXS_JPEGLSLossless, "JPEG-LS lossless"},      {EXS_RLELossless, "RLE"},
  };
  for (const auto& [xfer, name] : syntaxes) {
    test::TempDir dir("xfer");
    const auto s = test::writeRampSeries(dir / "ct");
    for (const auto& f : filesIn(dir / "ct")) {
      test::reencode(f, xfer);
    }
    const auto h = dicom::readImageHeader(filesIn(dir / "ct").front());
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(h->transfer_syntax_uid, DcmXfer(xfer).getXferID()) << name;
    EXPECT_TRUE(sameVoxels(dicom::loadPath(dir / "ct"), s.volume)) << name;
  }
}

TEST(DicomImport, LossyJpegBaselineAndExtendedLoadCloseToTheOriginal) {
  for (const auto xfer : {EXS_JPEGProcess2_4, EXS_JPEGProcess1}) {
    test::TempDir dir("jpeg");
    dicom::SeriesMetadata meta;
    auto s = test::writeRampSeries(dir / "ct", {32, 32, 3}, {1, 1, 2}, identity3(), meta);
    if (xfer == EXS_JPEGProcess1) {
      // Baseline is 8 bits: store the image as 8-bit unsigned first.
      for (const auto& f : filesIn(dir / "ct")) {
        test::editFile(f, [](DcmDataset& d) {
          const Uint16* px = nullptr;
          d.findAndGetUint16Array(DCM_PixelData, px);
          std::vector<Uint8> bytes(1024);
          for (std::size_t i = 0; i < bytes.size(); ++i)
            bytes[i] = static_cast<Uint8>(px[i] / 16);
          d.putAndInsertUint16(DCM_BitsAllocated, 8);
          d.putAndInsertUint16(DCM_BitsStored, 8);
          d.putAndInsertUint16(DCM_HighBit, 7);
          d.putAndInsertUint8Array(DCM_PixelData, bytes.data(), 1024);
          d.putAndInsertString(DCM_RescaleSlope, "16");
        });
      }
    }
    for (const auto& f : filesIn(dir / "ct")) {
      test::reencode(f, xfer);
    }
    const auto loaded = dicom::loadPath(dir / "ct");
    double worst = 0.0;
    double sum = 0.0;
    const FloatVolume v = loaded.floatCopy();
    for (std::size_t i = 0; i < v.voxelCount(); ++i) {
      const double d =
          std::abs(static_cast<double>(v.data()[i]) - static_cast<double>(s.volume.data()[i]));
      worst = std::max(worst, d);
      sum += d;
    }
    // Lossy, but close: the ramp's steps are 11-101 HU, quantisation adds up to 16 HU (8 bit).
    EXPECT_LT(sum / static_cast<double>(v.voxelCount()), 40.0) << DcmXfer(xfer).getXferName();
    EXPECT_GT(worst, 0.0) << "lossy coding changed nothing?";
  }
}

TEST(DicomImport, DicomdirIndexedExportReadsTheFilesItNames) {
  test::TempDir dir("dicomdir");
  const auto s = test::writeRampSeries(dir / "tmp");
  fs::create_directories(dir / "DICOM" / "S1");
  std::vector<std::string> ids;
  int n = 0;
  for (const auto& f : filesIn(dir / "tmp")) {
    const std::string id = "IM" + std::to_string(100000 + n++);
    fs::rename(f, dir / "DICOM" / "S1" / id);
    ids.push_back("DICOM/S1/" + id);
  }
  test::writeDicomdir(dir.path(), ids);
  // A stray series next to it that the DICOMDIR does not name is not read.
  test::writeRampSeries(dir / "STRAY", {8, 8, 3});
  const auto scanned = dicom::scan(dir.path());
  EXPECT_TRUE(scanned.from_dicomdir);
  ASSERT_EQ(scanned.allSeries().size(), 1u);
  EXPECT_TRUE(sameVoxels(dicom::loadSeries(*scanned.allSeries().front()), s.volume));
  EXPECT_TRUE(dicom::scan(dir / "DICOMDIR").from_dicomdir);
}

TEST(DicomImport, DcePhasesInOneSeriesSplitByEachTemporalAttribute) {
  for (const std::string key : {"TemporalPositionIdentifier", "TriggerTime", "AcquisitionTime"}) {
    test::TempDir dir("dce1");
    dicom::SeriesMetadata meta;
    meta.series_uid = dicom::newUid();
    meta.study_uid = dicom::newUid();
    meta.frame_of_reference_uid = dicom::newUid();
    std::vector<CtVolume> phases;
    for (int p = 0; p < 3; ++p) {
      auto s = test::writeRampSeries(dir / ("p" + std::to_string(p)), {8, 8, 4}, {1, 1, 2},
                                     identity3(), meta);
      for (const auto& f : filesIn(dir / ("p" + std::to_string(p)))) {
        test::editFile(f, [&](DcmDataset& d) {
          // Distinct content per phase, and the temporal attribute under test.
          const Uint16* px = nullptr;
          d.findAndGetUint16Array(DCM_PixelData, px);
          std::vector<Uint16> copy(px, px + 64);
          for (auto& v : copy)
            v = static_cast<Uint16>(v + 100 * p);
          d.putAndInsertUint16Array(DCM_PixelData, copy.data(), 64);
          if (key == "TemporalPositionIdentifier") {
            d.putAndInsertString(DCM_TemporalPositionIdentifier, std::to_string(3 - p).c_str());
            d.putAndInsertString(DCM_AcquisitionTime,
                                 ("0900" + std::to_string(10 + 20 * (2 - p))).c_str());
          } else if (key == "TriggerTime") {
            d.putAndInsertString(DCM_TriggerTime, std::to_string(60000 * p).c_str());
            d.putAndInsertString(DCM_AcquisitionTime, "090000");
            d.putAndInsertString(DCM_AcquisitionNumber, "1");
          } else {
            d.putAndInsertString(DCM_AcquisitionTime,
                                 ("0901" + std::to_string(10 + 15 * p)).c_str());
            d.putAndInsertString(DCM_AcquisitionNumber, "1");
          }
        });
      }
      for (auto& v : s.volume.voxels())
        v = static_cast<std::int16_t>(v + 100 * p);
      phases.push_back(std::move(s.volume));
    }
    const auto loaded = dicom::loadPath(dir.path());
    EXPECT_EQ(loaded.phase_key, key);
    ASSERT_EQ(loaded.phaseCount(), 3u) << key;
    // TemporalPositionIdentifier 3 is phase 0's content written last: phases follow the key.
    for (std::size_t p = 0; p < 3; ++p) {
      const std::size_t expected = key == "TemporalPositionIdentifier" ? 2 - p : p;
      const auto& v = loaded.int16_phases.at(p);
      EXPECT_TRUE(
          std::equal(v.voxels().begin(), v.voxels().end(), phases[expected].voxels().begin()))
          << key << p;
    }
    if (key == "TriggerTime") {
      EXPECT_DOUBLE_EQ(loaded.phase_times_s[2], 120.0);
    } else if (key == "AcquisitionTime") {
      EXPECT_DOUBLE_EQ(loaded.phase_times_s[1], 15.0);
    } else {
      EXPECT_DOUBLE_EQ(loaded.phase_times_s[2], 40.0);
    }
  }
}

TEST(DicomImport, DcePhasesAsSeparateSeriesCombineInPhaseOrder) {
  test::TempDir dir("dce2");
  dicom::SeriesMetadata meta;
  meta.study_uid = dicom::newUid();
  meta.frame_of_reference_uid = dicom::newUid();
  meta.temporal_positions = 3;
  for (int p : {2, 0, 1}) {
    meta.series_uid.clear();
    meta.temporal_position = p + 1;
    meta.series_number = 10 + p;
    meta.acquisition_time = "09" + std::to_string(10 + p) + "00";  // 09:10, 09:11, 09:12
    test::writeRampSeries(dir / ("s" + std::to_string(p)), {8, 8, 4}, {1, 1, 2}, identity3(), meta);
  }
  const auto scanned = dicom::scan(dir.path());
  const auto groups = dicom::findPhaseSeriesGroups(scanned);
  ASSERT_EQ(groups.size(), 1u);
  ASSERT_EQ(groups.front().size(), 3u);
  const auto loaded = dicom::loadPhaseSeries(groups.front());
  ASSERT_EQ(loaded.phaseCount(), 3u);
  EXPECT_EQ(loaded.phase_times_s, (std::vector<double>{0.0, 60.0, 120.0}));
}

TEST(DicomImport, DcePhasesWithDifferentGridsAreAnErrorNamingThePhase) {
  test::TempDir dir("dce3");
  dicom::SeriesMetadata meta;
  meta.study_uid = dicom::newUid();
  meta.frame_of_reference_uid = dicom::newUid();
  meta.temporal_positions = 2;
  meta.temporal_position = 1;
  test::writeRampSeries(dir / "s1", {8, 8, 4}, {1, 1, 2}, identity3(), meta);
  meta.series_uid.clear();
  meta.temporal_position = 2;
  const auto second =
      test::writeRampSeries(dir / "s2", {8, 8, 4}, {1.2, 1.2, 2}, identity3(), meta);
  const auto scanned = dicom::scan(dir.path());
  std::vector<const dicom::SeriesInfo*> all = scanned.allSeries();
  try {
    dicom::loadPhaseSeries(all);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different grid than phase 1"), std::string::npos)
        << e.what();
  }
}

TEST(DicomImport, EnhancedMultiFrameWithTemporalIndexLoadsAs4D) {
  test::TempDir dir("enh");
  // One object, 2 phases x 3 slices, geometry and time in the functional groups.
  DcmFileFormat ff;
  DcmDataset& d = *ff.getDataset();
  d.putAndInsertString(DCM_SOPClassUID, UID_EnhancedMRImageStorage);
  d.putAndInsertString(DCM_SOPInstanceUID, dicom::newUid().c_str());
  d.putAndInsertString(DCM_SeriesInstanceUID, dicom::newUid().c_str());
  d.putAndInsertString(DCM_StudyInstanceUID, dicom::newUid().c_str());
  d.putAndInsertString(DCM_Modality, "MR");
  d.putAndInsertUint16(DCM_Rows, 4);
  d.putAndInsertUint16(DCM_Columns, 5);
  d.putAndInsertString(DCM_NumberOfFrames, "6");
  d.putAndInsertUint16(DCM_SamplesPerPixel, 1);
  d.putAndInsertString(DCM_PhotometricInterpretation, "MONOCHROME2");
  d.putAndInsertUint16(DCM_BitsAllocated, 16);
  d.putAndInsertUint16(DCM_BitsStored, 12);
  d.putAndInsertUint16(DCM_HighBit, 11);
  d.putAndInsertUint16(DCM_PixelRepresentation, 0);
  DcmItem* shared = nullptr;
  d.findOrCreateSequenceItem(DCM_SharedFunctionalGroupsSequence, shared, 0);
  DcmItem* pm = nullptr;
  shared->findOrCreateSequenceItem(DCM_PixelMeasuresSequence, pm, 0);
  pm->putAndInsertString(DCM_PixelSpacing, "0.9\\0.8");
  DcmItem* po = nullptr;
  shared->findOrCreateSequenceItem(DCM_PlaneOrientationSequence, po, 0);
  po->putAndInsertString(DCM_ImageOrientationPatient, "1\\0\\0\\0\\1\\0");
  std::vector<Uint16> px;
  for (int f = 0; f < 6; ++f) {
    const int phase = f % 2;      // frames interleaved: time fastest
    const int slice = 2 - f / 2;  // and slices stored top-down
    DcmItem* item = nullptr;
    d.findOrCreateSequenceItem(DCM_PerFrameFunctionalGroupsSequence, item, f);
    DcmItem* pp = nullptr;
    item->findOrCreateSequenceItem(DCM_PlanePositionSequence, pp, 0);
    pp->putAndInsertString(DCM_ImagePositionPatient,
                           ("0\\0\\" + std::to_string(3 * slice)).c_str());
    DcmItem* fc = nullptr;
    item->findOrCreateSequenceItem(DCM_FrameContentSequence, fc, 0);
    fc->putAndInsertUint32(DCM_TemporalPositionIndex, static_cast<Uint32>(phase + 1));
    fc->putAndInsertString(DCM_FrameAcquisitionDateTime,
                           phase == 0 ? "20260101090000" : "20260101090130");
    for (int p = 0; p < 20; ++p)
      px.push_back(static_cast<Uint16>(1000 * phase + 100 * slice + p));
  }
  d.putAndInsertUint16Array(DCM_PixelData, px.data(), static_cast<unsigned long>(px.size()));
  ASSERT_TRUE(ff.saveFile((dir / "enh.dcm").c_str(), EXS_LittleEndianExplicit).good());
  const auto loaded = dicom::loadPath(dir.path());
  ASSERT_EQ(loaded.phaseCount(), 2u);
  EXPECT_EQ(loaded.phase_key, "TemporalPositionIdentifier");
  EXPECT_DOUBLE_EQ(loaded.phase_times_s[1], 90.0);
  EXPECT_EQ(loaded.geometry.size(), (Size3{5, 4, 3}));
  EXPECT_DOUBLE_EQ(loaded.geometry.spacing()[0], 0.8);
  EXPECT_DOUBLE_EQ(loaded.geometry.spacing()[2], 3.0);
  const auto& p1 = loaded.int16_phases.at(1);
  EXPECT_EQ(p1.at(2, 1, 2), 1000 + 200 + 7);  // phase 2, slice z = 6 mm, pixel 7
  EXPECT_EQ(loaded.int16_phases.at(0).at(0, 0, 0), 0);
}

TEST(DicomImport, OneCorruptFileAmongGoodOnesStillLoadsAndTheWarningNamesIt) {
  test::TempDir dir("corrupt");
  const auto s = test::writeRampSeries(dir / "ct", {16, 12, 10});
  const fs::path victim = filesIn(dir / "ct")[4];
  fs::resize_file(victim, fs::file_size(victim) - 100);  // truncated pixel data
  const auto loaded = dicom::loadPath(dir / "ct");
  ASSERT_FALSE(loaded.warnings.empty());
  bool named = false;
  for (const auto& w : loaded.warnings) {
    named = named || w.find(victim.string()) != std::string::npos;
  }
  EXPECT_TRUE(named) << loaded.warnings.front();
  EXPECT_EQ(loaded.geometry.size().z, 10);  // the gap is interpolated, not lost
  EXPECT_EQ(loaded.int16_phases.at(0).at(3, 3, 0), s.volume.at(3, 3, 0));
}

TEST(DicomImport, MemoryLimitRefusesBeforeAllocating) {
  test::TempDir dir("limit");
  test::writeRampSeries(dir / "ct", {64, 64, 8});
  dicom::LoadOptions options;
  options.memory_limit_bytes = 32 * 1024;
  try {
    dicom::loadPath(dir / "ct", "", options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("above the memory limit"), std::string::npos) << e.what();
  }
}

TEST(DicomImport, LoadingReportsProgressAndCanBeCancelled) {
  test::TempDir dir("cancel");
  test::writeRampSeries(dir / "ct", {16, 12, 20});
  CancelFlag flag;
  dicom::loadPath(dir / "ct", "", {}, &flag);
  EXPECT_DOUBLE_EQ(flag.last(), 1.0);
  CancelFlag cancelled;
  cancelled.cancel();
  EXPECT_THROW(dicom::loadPath(dir / "ct", "", {}, &cancelled), Cancelled);
}

}  // namespace
}  // namespace idv
