// Bad DICOM input: each case fails with a clear error that names the file and the problem.
#include <gtest/gtest.h>

#include "DicomFixtures.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

/// Writes a 3-slice series, applies `edit` to the middle file (or to all when `all`), loads the
/// folder and returns the error message ("" when it loaded).
std::string loadEdited(const test::TempDir& dir, const std::function<void(DcmDataset&)>& edit,
                       bool all = false) {
  test::writeRampSeries(dir / "ct", {8, 8, 3});
  const auto files = dicom::filesIn(dir / "ct");
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (all || i == 1) {
      test::editFile(files[i], edit);
    }
  }
  try {
    dicom::loadPath(dir / "ct");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expectError(const std::string& message, const std::string& fragment) {
  EXPECT_FALSE(message.empty()) << "expected an error containing: " << fragment;
  EXPECT_NE(message.find(fragment), std::string::npos) << message;
  EXPECT_NE(message.find("IM000"), std::string::npos) << "the error names no file: " << message;
}

TEST(BadDicomInput, TruncatedHeader) {
  test::TempDir dir("bad");
  test::writeRampSeries(dir / "ct", {8, 8, 1});
  const fs::path f = dicom::filesIn(dir / "ct").front();
  fs::resize_file(f, 300);
  try {
    dicom::loadPath(dir / "ct");
    FAIL();
  } catch (const InputError& e) {
    expectError(e.what(), "not readable as DICOM");
  }
}

TEST(BadDicomInput, PixelDataShorterThanRowsTimesColumns) {
  test::TempDir dir("bad");
  expectError(loadEdited(
                  dir, [](DcmDataset& d) { d.putAndInsertUint16(DCM_Rows, 16); }, true),
              "PixelData holds 64 values, Rows x Columns x Frames needs 128");
}

TEST(BadDicomInput, MissingPixelData) {
  test::TempDir dir("bad");
  expectError(loadEdited(
                  dir, [](DcmDataset& d) { delete d.remove(DCM_PixelData); }, true),
              "no PixelData");
}

TEST(BadDicomInput, AbsurdDimensionsAreRefusedBeforeAllocation) {
  test::TempDir dir("bad");
  test::writeRampSeries(dir / "ct", {8, 8, 3});
  const fs::path victim = dicom::filesIn(dir / "ct")[1];
  test::editFile(victim, [](DcmDataset& d) {
    d.putAndInsertUint16(DCM_Rows, 65535);
    d.putAndInsertUint16(DCM_Columns, 65535);
    d.putAndInsertString(DCM_NumberOfFrames, "2000000000");
  });
  // The header read refuses it (nothing is allocated for its frames); the series loads
  // without that file and the warning names it.
  const auto scanned = dicom::scan(dir / "ct");
  EXPECT_EQ(scanned.unreadable, 1u);
  const auto loaded = dicom::loadPath(dir / "ct");
  ASSERT_FALSE(loaded.warnings.empty());
  EXPECT_NE(loaded.warnings.front().find(
                victim.string() + ": 65535 x 65535 x 2000000000 frames is not a plausible image"),
            std::string::npos)
      << loaded.warnings.front();
}

TEST(BadDicomInput, ZeroAndNanSpacing) {
  {
    test::TempDir dir("bad");
    expectError(
        loadEdited(
            dir, [](DcmDataset& d) { d.putAndInsertString(DCM_PixelSpacing, "0\\0.5"); }, true),
        "PixelSpacing is missing, zero, negative or not finite");
  }
  {
    test::TempDir dir("bad");
    expectError(
        loadEdited(
            dir, [](DcmDataset& d) { d.putAndInsertString(DCM_PixelSpacing, "nan\\nan"); }, true),
        "PixelSpacing");
  }
  {
    test::TempDir dir("bad");
    expectError(loadEdited(
                    dir, [](DcmDataset& d) { delete d.remove(DCM_PixelSpacing); }, true),
                "PixelSpacing");
  }
}

TEST(BadDicomInput, NonOrthonormalOrNanOrientation) {
  {
    test::TempDir dir("bad");
    expectError(loadEdited(
                    dir,
                    [](DcmDataset& d) {
                      d.putAndInsertString(DCM_ImageOrientationPatient, "1\\0\\0\\0.5\\0.5\\0");
                    },
                    true),
                "ImageOrientationPatient is not two orthonormal unit vectors");
  }
  {
    test::TempDir dir("bad");
    expectError(loadEdited(
                    dir,
                    [](DcmDataset& d) {
                      d.putAndInsertString(DCM_ImageOrientationPatient, "nan\\0\\0\\0\\1\\0");
                    },
                    true),
                "ImageOrientationPatient");
  }
}

TEST(BadDicomInput, DuplicatePositionsOfOneAcquisition) {
  test::TempDir dir("bad");
  const std::string msg = loadEdited(dir, [](DcmDataset& d) {
    d.putAndInsertString(DCM_ImagePositionPatient, "-20\\15.5\\-100.25");  // slice 0's position
  });
  expectError(msg, "duplicate slice position -100.25 mm");
}

TEST(BadDicomInput, NonexistentPathAndEmptyFolder) {
  test::TempDir dir("bad");
  try {
    dicom::loadPath(dir / "nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope: no such file or folder"), std::string::npos)
        << e.what();
  }
  try {
    dicom::loadPath(dir.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no image series found (0 DICOM objects)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace idv
