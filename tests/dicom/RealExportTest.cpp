// Real exports as vendors write them, made from the real scans in ../shared/data (re-written with
// DCMTK): CD layouts whose DICOMDIR nests further directory files, positions written to 0.1 mm on
// an oblique grid, real 1 / 4 / 7 mm spacing mixes, and dose-report series that are not volumes.
// Skipped, with a message, when the folder is absent (a user's machine).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <numeric>

#include <gtest/gtest.h>

#include "DicomFixtures.h"
#include "ItkReference.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/ScanReport.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

fs::path dataRoot() {
  return IDV_SHARED_DATA_DIR;
}

class RealExport : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(dataRoot() / "MANIFEST.md")) {
      GTEST_SKIP() << "real DICOM data not found at " << dataRoot()
                   << ": real-export tests skipped";
    }
  }
};

/// The first `count` slices of a real series, by position along z, copied into `dir` as
/// IM0, IM1, ... (CD-style 8-character names). Returns the copies in that order.
std::vector<fs::path> copySlices(const fs::path& series, std::size_t count, const fs::path& dir) {
  std::vector<std::pair<double, fs::path>> byZ;
  for (const fs::path& f : dicom::filesIn(series)) {
    const auto h = dicom::readImageHeader(f);
    if (h && h->has_pixel_data) {
      byZ.emplace_back(h->frame_headers.front().geometry.position[2], f);
    }
  }
  std::sort(byZ.begin(), byZ.end());
  fs::create_directories(dir);
  std::vector<fs::path> out;
  for (std::size_t i = 0; i < count && i < byZ.size(); ++i) {
    out.push_back(dir / ("IM" + std::to_string(i)));
    fs::copy_file(byZ[i].second, out.back());
  }
  return out;
}

std::vector<std::string> names(const std::vector<fs::path>& files, const std::string& prefix) {
  std::vector<std::string> ids;
  ids.reserve(files.size());
  for (const fs::path& f : files) {
    ids.push_back(prefix + f.filename().string());
  }
  return ids;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string joined(const std::vector<std::string>& w) {
  std::string s;
  for (const auto& x : w) {
    s += x + " | ";
  }
  return s;
}

const fs::path kLidc1 = "lidc-idri-0001";
const fs::path kLidc2 = "lidc-idri-0002";
const fs::path kSecondVendor =
    "lung-pet-ct-dx/Lung-PET-CT-Dx/Lung_Dx-A0002/04-25-2007-NA-ThoraxAThoraxRoutine Adult-34834/"
    "2.000000-ThoraxRoutine  8.0.0  B70f-62919";

TEST_F(RealExport, ANestedDicomdirOfStudyAndSeriesDirectoryFilesListsEverySeries) {
  test::TempDir cd("nested-dicomdir");
  // Two studies, one series each. Study 1's directory files name their files relative to
  // their own folder; study 2's relative to the root, and its study file does not say what
  // the series file is (the reader must look).
  const auto s1 = copySlices(dataRoot() / kLidc1, 10, cd / "ST1/SE1");
  const auto s2 = copySlices(dataRoot() / kSecondVendor, 5, cd / "ST2/SE1");
  test::writeDirectoryFile(cd / "ST1/SE1/DIRFILE", cd / "ST1/SE1", names(s1, ""));
  test::writeDirectoryFile(cd / "ST2/SE1/DIRFILE", cd.path(), names(s2, "ST2/SE1/"));
  test::writeDirectoryOfDirectories(cd / "ST1/DIRFILE", "SERIES", {"SE1\\DIRFILE"});
  test::writeDirectoryOfDirectories(cd / "ST2/DIRFILE", "SERIES", {"ST2\\SE1\\DIRFILE"}, false);
  test::writeDirectoryOfDirectories(cd / "DICOMDIR", "STUDY", {"ST1\\DIRFILE", "ST2\\DIRFILE"});
  // A series the directory files do not name is not read: the DICOMDIR is what is followed.
  copySlices(dataRoot() / kLidc1, 3, cd / "STRAY");

  for (const fs::path& path : {cd.path(), cd / "DICOMDIR"}) {
    const dicom::ScanResult scan = dicom::scan(path);
    EXPECT_TRUE(scan.from_dicomdir);
    EXPECT_TRUE(scan.warnings.empty()) << joined(scan.warnings);
    EXPECT_EQ(scan.files_seen, 15u);
    ASSERT_EQ(scan.patients.size(), 2u);
    ASSERT_EQ(scan.allSeries().size(), 2u);
    std::vector<std::size_t> counts;
    for (const dicom::SeriesInfo* s : scan.allSeries()) {
      counts.push_back(s->images.size());
    }
    std::sort(counts.begin(), counts.end());
    EXPECT_EQ(counts, (std::vector<std::size_t>{5, 10}));
  }
  const auto ct = dicom::loadPath(cd.path());
  EXPECT_EQ(ct.geometry.size(), (Size3{512, 512, 10}));
  EXPECT_NEAR(ct.geometry.spacing()[2], 2.5, 1e-9);
  // `idv info`'s listing names both series with their grids.
  const std::string text = dicom::scanToText(dicom::scan(cd.path()), false);
  EXPECT_NE(text.find("(from DICOMDIR)"), std::string::npos) << text;
  EXPECT_NE(text.find("grid 512x512x10"), std::string::npos) << text;
  EXPECT_NE(text.find("grid 512x512x5"), std::string::npos) << text;
  // And so does the program a user runs.
  std::string out;
  ASSERT_EQ(test::run(std::string(IDV_CLI) + " info '" + cd.path().string() + "' 2>&1", &out), 0)
      << out;
  EXPECT_NE(out.find("15 DICOM files (from DICOMDIR)"), std::string::npos) << out;
  EXPECT_NE(out.find("grid 512x512x10"), std::string::npos) << out;
  EXPECT_NE(out.find("grid 512x512x5"), std::string::npos) << out;
}

TEST_F(RealExport, DirectoryFilesWrittenByDcmmkdirAreFollowedFromARootOfDirectoryFiles) {
  if (!test::haveProgram("dcmmkdir")) {
    GTEST_SKIP() << "dcmmkdir (Debian package dcmtk) not installed: test skipped";
  }
  test::TempDir cd("dcmmkdir");
  copySlices(dataRoot() / kLidc2, 6, cd / "ST1/SE1");
  copySlices(dataRoot() / kLidc1, 4, cd / "ST2/SE1");
  std::string out;
  // One plain DICOMDIR of study 2, and a series directory file of study 1 (File IDs relative
  // to the root, as dcmmkdir writes them from there).
  ASSERT_EQ(test::run("cd '" + cd.path().string() + "' && dcmmkdir -q +I +r +D ST1/SE1/DIRFILE " +
                          "ST1/SE1",
                      &out),
            0)
      << out;
  ASSERT_EQ(test::run("cd '" + (cd / "ST2").string() + "' && dcmmkdir -q +I +r SE1", &out), 0)
      << out;
  const auto plain = dicom::scan(cd / "ST2");
  EXPECT_TRUE(plain.from_dicomdir);
  ASSERT_EQ(plain.allSeries().size(), 1u);
  EXPECT_EQ(plain.allSeries().front()->images.size(), 4u);

  test::writeDirectoryOfDirectories(cd / "DICOMDIR", "STUDY",
                                    {"ST1\\SE1\\DIRFILE", "ST2\\DICOMDIR"});
  const auto nested = dicom::scan(cd.path());
  EXPECT_TRUE(nested.from_dicomdir);
  EXPECT_TRUE(nested.warnings.empty()) << joined(nested.warnings);
  ASSERT_EQ(nested.allSeries().size(), 2u);
  EXPECT_EQ(nested.files_seen, 10u);
}

TEST_F(RealExport, DirectoryFilesThatReferenceEachOtherAreReadOnceWithAWarning) {
  test::TempDir cd("dicomdir-cycle");
  const auto s1 = copySlices(dataRoot() / kLidc1, 4, cd / "ST1/SE1");
  test::writeDirectoryFile(cd / "ST1/SE1/DIRFILE", cd / "ST1/SE1", names(s1, ""));
  // The study file names its series and, wrongly, the root again.
  test::writeDirectoryOfDirectories(cd / "ST1/DIRFILE", "SERIES", {"SE1\\DIRFILE", "DICOMDIR"});
  test::writeDirectoryOfDirectories(cd / "DICOMDIR", "STUDY", {"ST1\\DIRFILE"});
  const auto scan = dicom::scan(cd.path());
  EXPECT_TRUE(scan.from_dicomdir);
  ASSERT_EQ(scan.allSeries().size(), 1u);
  EXPECT_EQ(scan.allSeries().front()->images.size(), 4u);
  ASSERT_EQ(scan.warnings.size(), 1u);
  EXPECT_NE(scan.warnings[0].find("DICOMDIR: directory file already read (the records form a "
                                  "cycle); not followed again"),
            std::string::npos)
      << scan.warnings[0];
}

TEST_F(RealExport, ADicomdirThatNamesNoImageFallsBackToItsFolderWithAWarning) {
  test::TempDir cd("dicomdir-stale");
  const auto s1 = copySlices(dataRoot() / kLidc1, 6, cd / "OLD");
  test::writeDicomdir(cd.path(), names(s1, "OLD/"));
  fs::rename(cd / "OLD", cd / "NEW");  // the files moved; the DICOMDIR still names OLD/
  const auto scan = dicom::scan(cd.path());
  EXPECT_FALSE(scan.from_dicomdir);
  ASSERT_EQ(scan.allSeries().size(), 1u);
  EXPECT_EQ(scan.allSeries().front()->images.size(), 6u);
  const std::string w = joined(scan.warnings);
  EXPECT_NE(w.find("names no image file (0 files listed); its folder was scanned instead"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("record names missing file"), std::string::npos) << w;
  // A DICOMDIR that cannot be parsed at all is no reason to give up on the folder either.
  { std::ofstream(cd / "DICOMDIR", std::ios::trunc) << "not a DICOMDIR"; }
  const auto broken = dicom::scan(cd.path());
  ASSERT_EQ(broken.allSeries().size(), 1u);
  EXPECT_NE(joined(broken.warnings).find("its folder was scanned instead"), std::string::npos)
      << joined(broken.warnings);
}

/// Unit vectors of an oblique orientation: 20 degrees about x, then 10 about z.
std::pair<Vec3, Vec3> obliqueOrientation() {
  const double a = 20.0 * std::numbers::pi / 180.0;
  const double b = 10.0 * std::numbers::pi / 180.0;
  const Vec3 row{std::cos(b), std::sin(b), 0.0};
  const Vec3 col =
      normalized(std::cos(a) * Vec3{-std::sin(b), std::cos(b), 0.0} + std::sin(a) * Vec3{0, 0, 1});
  return {row, col};
}

TEST_F(RealExport, PositionsRoundedToATenthOnAnObliqueRealSeriesLoadUnresampledAtTheFittedSpacing) {
  test::TempDir dir("rounded-oblique");
  const auto files = copySlices(dataRoot() / kLidc2, 60, dir / "ct");
  const auto original = dicom::loadFiles(files);  // before the edit: the real axial series
  const auto [row, col] = obliqueOrientation();
  const Vec3 n = normalized(cross(row, col));
  const Vec3 p0{-170.37, -150.81, -250.06};
  std::vector<Vec3> written;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const Vec3 p = p0 + (1.25 * static_cast<double>(k)) * n;
    const std::string ipp = fixed(p[0], 1) + "\\" + fixed(p[1], 1) + "\\" + fixed(p[2], 1);
    written.push_back(
        {std::stod(fixed(p[0], 1)), std::stod(fixed(p[1], 1)), std::stod(fixed(p[2], 1))});
    std::string iop;
    for (double v : {row[0], row[1], row[2], col[0], col[1], col[2]}) {
      iop += (iop.empty() ? "" : "\\") + fixed(v, 6);
    }
    test::editFile(files[k], [&](DcmDataset& d) {
      d.putAndInsertString(DCM_ImagePositionPatient, ipp.c_str());
      d.putAndInsertString(DCM_ImageOrientationPatient, iop.c_str());
    });
  }
  // The least-squares slope of the written positions along the written normal.
  double mk = 0.0;
  double md = 0.0;
  const auto count = static_cast<double>(written.size());
  for (std::size_t k = 0; k < written.size(); ++k) {
    mk += static_cast<double>(k) / count;
    md += dot(written[k], n) / count;
  }
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::size_t k = 0; k < written.size(); ++k) {
    sxy += (static_cast<double>(k) - mk) * (dot(written[k], n) - md);
    sxx += (static_cast<double>(k) - mk) * (static_cast<double>(k) - mk);
  }
  const double fitted = sxy / sxx;

  const auto ct = dicom::loadFiles(files);
  EXPECT_TRUE(ct.warnings.empty()) << joined(ct.warnings);
  ASSERT_EQ(ct.geometry.size(), (Size3{512, 512, 60}));
  EXPECT_NEAR(ct.geometry.spacing()[2], fitted, 1e-5);  // IOP written to 6 digits
  EXPECT_NEAR(ct.geometry.spacing()[2], 1.25, 5e-4);
  EXPECT_NEAR(dot(ct.geometry.sliceNormal(), n), 1.0, 1e-9);
  // Not resampled: every slice is the real slice, voxel for voxel.
  const auto& a = ct.int16_phases.at(0).voxels();
  const auto& b = original.int16_phases.at(0).voxels();
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  // ITK-GDCM agrees on the spacing (it takes the first and last slice's distance).
  const CtVolume itk = test::readWithItkGdcm(dir / "ct");
  EXPECT_NEAR(itk.geometry().spacing()[2], ct.geometry.spacing()[2], 3e-3);
  std::vector<dicom::FrameInfo> frames;
  frames.reserve(files.size());
  for (const fs::path& f : files) {
    frames.push_back(dicom::readImageHeader(f)->frame_headers.front().geometry);
  }
  std::vector<std::size_t> order(files.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::printf(
      "rounded oblique LIDC-IDRI-0002, 60 slices: idv %.6f mm (fit %.6f), ITK-GDCM %.6f "
      "mm, largest residual %.3f mm\n",
      ct.geometry.spacing()[2], fitted, itk.geometry().spacing()[2],
      dicom::sortStack(frames, order).max_residual_mm);
}

TEST_F(RealExport, ARealOneFourSevenMillimetreMixWarnsAndResamplesKeepingFirstAndLastSlice) {
  test::TempDir dir("mixed-spacing");
  const auto files = copySlices(dataRoot() / kLidc1, 10, dir / "ct");
  const auto original = dicom::loadFiles(files);
  const auto h = dicom::readImageHeader(files.front());
  ASSERT_TRUE(h);
  const Vec3 p0 = h->frame_headers.front().geometry.position;
  double z = p0[2];
  const double steps[] = {1.0, 4.0, 7.0};
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (k > 0) {
      z += steps[(k - 1) % 3];
    }
    const std::string ipp = fixed(p0[0], 1) + "\\" + fixed(p0[1], 1) + "\\" + fixed(z, 1);
    test::editFile(files[k], [&](DcmDataset& d) {
      d.putAndInsertString(DCM_ImagePositionPatient, ipp.c_str());
    });
  }
  const auto ct = dicom::loadFiles(files);
  const std::string w = joined(ct.warnings);
  EXPECT_NE(w.find("irregular slice spacing: 1 mm"), std::string::npos) << w;
  EXPECT_NE(w.find("irregular slice spacing: 7 mm"), std::string::npos) << w;
  const Size3 s = ct.geometry.size();
  EXPECT_NEAR(ct.geometry.origin()[2], p0[2], 0.05 + 1e-9);
  EXPECT_NEAR(ct.geometry.indexToLps(Index3{0, 0, s.z - 1})[2], z, 1e-6);
  // The first and last grid slices are the first and last real slices, unchanged.
  const auto& a = ct.int16_phases.at(0);
  const auto& b = original.int16_phases.at(0);
  for (std::int64_t j = 0; j < 512; j += 37) {
    for (std::int64_t i = 0; i < 512; i += 41) {
      ASSERT_EQ(a.at(i, j, 0), b.at(i, j, 0));
      ASSERT_EQ(a.at(i, j, s.z - 1), b.at(i, j, 9));
    }
  }
}

TEST_F(RealExport, ADoseReportSeriesIsListedApartAndNeverFailsTheScan) {
  test::TempDir dir("dose-report");
  copySlices(dataRoot() / kLidc1, 12, dir / "ct");
  // An "Exam Summary" of five CT images, all at one position, as scanners write dose screens;
  // and one screen save with a place in space.
  const auto dose = copySlices(dataRoot() / kLidc1, 5, dir / "dose");
  for (std::size_t k = 0; k < dose.size(); ++k) {
    test::editFile(dose[k], [&](DcmDataset& d) {
      d.putAndInsertString(DCM_SeriesInstanceUID, "1.2.826.0.1.3680043.9.7307.18.1");
      d.putAndInsertString(DCM_SOPInstanceUID,
                           ("1.2.826.0.1.3680043.9.7307.18.1." + std::to_string(k + 1)).c_str());
      d.putAndInsertString(DCM_SeriesNumber, "999");
      d.putAndInsertString(DCM_SeriesDescription, "Exam Summary");
      d.putAndInsertString(DCM_ImagePositionPatient, "0\\0\\0");
    });
  }
  const auto screen = copySlices(dataRoot() / kLidc1, 1, dir / "screen");
  test::editFile(screen.front(), [](DcmDataset& d) {
    d.putAndInsertString(DCM_SeriesInstanceUID, "1.2.826.0.1.3680043.9.7307.18.2");
    d.putAndInsertString(DCM_SeriesNumber, "998");
    d.putAndInsertString(DCM_ImageType, "DERIVED\\SECONDARY\\SCREEN SAVE");
  });

  const auto scan = dicom::scan(dir.path());
  ASSERT_EQ(scan.allSeries().size(), 3u);
  const dicom::SeriesInfo* summary = scan.findSeries("1.2.826.0.1.3680043.9.7307.18.1");
  const dicom::SeriesInfo* saved = scan.findSeries("1.2.826.0.1.3680043.9.7307.18.2");
  ASSERT_TRUE(summary && saved);
  EXPECT_TRUE(summary->images.empty());
  EXPECT_TRUE(summary->stacks.empty());
  ASSERT_EQ(summary->other_images.size(), 5u);
  EXPECT_NE(summary->other_images[0].reason.find("at one position"), std::string::npos);
  EXPECT_TRUE(summary->warnings.empty());
  ASSERT_EQ(saved->other_images.size(), 1u);
  EXPECT_NE(saved->other_images[0].reason.find("SCREEN SAVE"), std::string::npos);

  // The scan's listing shows them apart, with no error; the CT loads as the volume.
  const auto j = dicom::scanToJson(scan, false);
  for (const auto& se : j["series"]) {
    EXPECT_FALSE(se.contains("error")) << se.dump();
  }
  const std::string text = dicom::scanToText(scan, false);
  EXPECT_NE(text.find("5 other image(s) apart, not a volume"), std::string::npos) << text;
  EXPECT_NE(text.find("other images: 5 images at one position"), std::string::npos) << text;
  const auto ct = dicom::loadPath(dir.path());
  EXPECT_EQ(ct.geometry.size().z, 12);
  EXPECT_TRUE(ct.warnings.empty()) << joined(ct.warnings);
  // Asked for by UID, the summary is refused by name, not as a broken volume.
  try {
    dicom::loadSeries(*summary);
    ADD_FAILURE() << "the summary loaded as a volume";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not slices of a volume"), std::string::npos) << what;
    EXPECT_EQ(what.find("duplicate slice position"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace idv
