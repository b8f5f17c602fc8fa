// Bad DICOM input: each case fails with a clear error that names the file and the problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <iterator>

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

TEST(BadDicomInput, NegativeSpacing) {
  test::TempDir dir("bad");
  expectError(
      loadEdited(
          dir, [](DcmDataset& d) { d.putAndInsertString(DCM_PixelSpacing, "-0.5\\-0.5"); }, true),
      "PixelSpacing is missing, zero, negative or not finite");
}

/// Offset of the first occurrence of `pattern` in `bytes` (npos when absent).
std::size_t find(const std::vector<char>& bytes, const std::vector<unsigned char>& pattern) {
  const auto it =
      std::search(bytes.begin(), bytes.end(), pattern.begin(), pattern.end(),
                  [](char a, unsigned char b) { return static_cast<unsigned char>(a) == b; });
  return it == bytes.end() ? std::string::npos : static_cast<std::size_t>(it - bytes.begin());
}

std::vector<char> readBytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& f, const std::vector<char>& b) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

/// Loads the folder: "" when it loaded, else the InputError's message. Any other exception
/// fails the test.
std::string tryLoad(const fs::path& dir) {
  try {
    dicom::loadPath(dir);
  } catch (const InputError& e) {
    return e.what();
  } catch (const GeometryError& e) {
    return e.what();
  }
  return "";
}

TEST(BadDicomInput, WrongVrOrLengthInTheRawBytes) {
  // Rows (0028,0010) US 2 in explicit VR little endian: 28 00 10 00 'U' 'S' 02 00.
  const std::vector<unsigned char> rows = {0x28, 0x00, 0x10, 0x00, 'U', 'S', 0x02, 0x00};
  struct Case {
    const char* what;
    std::function<void(std::vector<char>&, std::size_t)> patch;
  };
  const Case cases[] = {
      {"VR FD for a 2-byte value",
       [](std::vector<char>& b, std::size_t at) {
         b[at + 4] = 'F';
         b[at + 5] = 'D';
       }},
      {"length 0xFFFF past the end",
       [](std::vector<char>& b, std::size_t at) {
         b[at + 6] = static_cast<char>(0xFF);
         b[at + 7] = static_cast<char>(0xFF);
       }},
      {"odd length 3", [](std::vector<char>& b, std::size_t at) { b[at + 6] = 3; }},
      {"unknown VR",
       [](std::vector<char>& b, std::size_t at) {
         b[at + 4] = 'Q';
         b[at + 5] = 'Q';
       }},
  };
  for (const Case& c : cases) {
    test::TempDir dir("badvr");
    test::writeRampSeries(dir / "ct", {8, 8, 1});
    const fs::path f = dicom::filesIn(dir / "ct").front();
    std::vector<char> b = readBytes(f);
    const std::size_t at = find(b, rows);
    ASSERT_NE(at, std::string::npos);
    c.patch(b, at);
    writeBytes(f, b);
    const std::string message = tryLoad(dir / "ct");
    // The file either still decodes to its 8 x 8 grid, or the error names it.
    if (!message.empty()) {
      EXPECT_NE(message.find(f.filename().string()), std::string::npos)
          << c.what << ": " << message;
    } else {
      EXPECT_EQ(dicom::loadPath(dir / "ct").geometry.size().x, 8) << c.what;
    }
  }
}

TEST(BadDicomInput, BitFlipsInTheHeaderNeverCrashOrHideTheFile) {
  test::TempDir dir("flip");
  test::writeRampSeries(dir / "good", {8, 8, 1});
  const fs::path good = dicom::filesIn(dir / "good").front();
  const std::vector<char> original = readBytes(good);
  // The header: from the preamble's end up to the pixel data element (7FE0,0010).
  const std::size_t pixelData = find(original, {0xE0, 0x7F, 0x10, 0x00});
  ASSERT_NE(pixelData, std::string::npos);
  int loaded = 0;
  int refused = 0;
  for (std::size_t n = 0; n < 96; ++n) {
    const std::size_t at = 128 + (n * 7919) % (pixelData - 128);
    std::vector<char> b = original;
    b[at] = static_cast<char>(b[at] ^ (1 << (n % 8)));
    const fs::path folder = dir / ("f" + std::to_string(n));
    fs::create_directories(folder);
    writeBytes(folder / "IM000001.dcm", b);
    const std::string message = tryLoad(folder);
    if (message.empty()) {
      ++loaded;
    } else {
      ++refused;
      EXPECT_NE(message.find("IM000001"), std::string::npos) << "byte " << at << ": " << message;
    }
  }
  EXPECT_EQ(loaded + refused, 96);
  EXPECT_GT(refused, 0);  // some flips must break something (the magic, a length, a VR)
}

TEST(BadDicomInput, OneCorruptFileAmongTwoHundredGoodOnes) {
  test::TempDir dir("corrupt200");
  const auto s = test::writeRampSeries(dir / "ct", {16, 12, 200});
  const auto files = dicom::filesIn(dir / "ct");
  ASSERT_EQ(files.size(), 200u);
  const fs::path victim = files[117];
  fs::resize_file(victim, fs::file_size(victim) - 150);
  const auto loaded = dicom::loadPath(dir / "ct");
  EXPECT_EQ(loaded.geometry.size().z, 200);
  int naming = 0;
  for (const auto& w : loaded.warnings) {
    naming += w.find(victim.filename().string()) != std::string::npos ? 1 : 0;
  }
  EXPECT_GE(naming, 1);
  EXPECT_EQ(loaded.int16_phases.at(0).at(5, 5, 10), s.volume.at(5, 5, 10));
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
