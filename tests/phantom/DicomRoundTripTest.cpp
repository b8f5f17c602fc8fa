// Phantoms written as DICOM: every file passes dciodvfy and dcmdump, reading back with DCMTK
// yields identical voxels and geometry, and the SEG frames sit on the right source slices.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <gtest/gtest.h>

#include "TestSupport.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/dicom/SeriesWriter.h"
#include "idv/phantoms/PhantomWriter.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

phantoms::ThoraxSpec smallThorax() {
  phantoms::ThoraxSpec s;
  s.size = {128, 128, 40};
  s.spacing_mm = {2.8, 2.8, 8.0};
  s.seed = 5;
  return s;
}

/// Voxels of phase 0 of a loaded series as doubles, whatever the stored type.
std::vector<double> voxelsOf(const dicom::LoadedSeries& l) {
  std::vector<double> out;
  if (l.isFloat()) {
    for (float v : l.float_phases.at(0).voxels())
      out.push_back(static_cast<double>(v));
  } else {
    for (std::int16_t v : l.int16_phases.at(0).voxels())
      out.push_back(v);
  }
  return out;
}

/// dciodvfy's lines that report errors (warnings are allowed but printed).
std::vector<std::string> validatorErrors(const fs::path& file) {
  std::string out;
  test::run("dciodvfy '" + file.string() + "'", &out);
  std::vector<std::string> errors;
  std::size_t pos = 0;
  while (pos < out.size()) {
    const std::size_t end = out.find('\n', pos);
    const std::string line =
        out.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (line.rfind("Error", 0) == 0) {
      errors.push_back(line);
    }
    pos = end == std::string::npos ? out.size() : end + 1;
  }
  return errors;
}

void expectValidDicom(const std::vector<fs::path>& files) {
  if (!test::haveProgram("dciodvfy") || !test::haveProgram("dcmdump")) {
    GTEST_SKIP() << "dciodvfy/dcmdump not installed (scripts/install-deps.sh installs them)";
  }
  for (const fs::path& f : files) {
    const auto errors = validatorErrors(f);
    EXPECT_TRUE(errors.empty()) << f << ": " << (errors.empty() ? "" : errors.front());
    EXPECT_EQ(test::run("dcmdump -q '" + f.string() + "' > /dev/null"), 0) << f;
  }
}

class ThoraxDicom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("thorax-dicom");
    phantom_ = new phantoms::ThoraxPhantom(phantoms::makeThorax(smallThorax()));
    written_ = new phantoms::WrittenPhantom(phantoms::writeThorax(*phantom_, dir_->path() / "ph"));
  }
  static void TearDownTestSuite() {
    delete written_;
    delete phantom_;
    delete dir_;
  }
  static test::TempDir* dir_;
  static phantoms::ThoraxPhantom* phantom_;
  static phantoms::WrittenPhantom* written_;
};
test::TempDir* ThoraxDicom::dir_ = nullptr;
phantoms::ThoraxPhantom* ThoraxDicom::phantom_ = nullptr;
phantoms::WrittenPhantom* ThoraxDicom::written_ = nullptr;

TEST_F(ThoraxDicom, WritesOneCtFilePerSliceSegAndTruth) {
  const fs::path root = dir_->path() / "ph";
  EXPECT_EQ(dicom::filesIn(root / "CT").size(), 40u);
  EXPECT_TRUE(fs::exists(root / "SEG" / "nodules.dcm"));
  EXPECT_TRUE(fs::exists(root / "truth.json"));
  // Nothing of the staging is left behind.
  for (const auto& e : fs::directory_iterator(dir_->path())) {
    EXPECT_EQ(e.path().filename(), "ph");
  }
}

TEST_F(ThoraxDicom, EveryFilePassesTheValidators) {
  auto files = dicom::filesIn(dir_->path() / "ph" / "CT");
  files.push_back(dir_->path() / "ph" / "SEG" / "nodules.dcm");
  expectValidDicom(files);
}

TEST_F(ThoraxDicom, ReadingBackGivesIdenticalVoxelsAndGeometry) {
  auto files = dicom::filesIn(dir_->path() / "ph" / "CT");
  std::shuffle(files.begin(), files.end(), std::mt19937(1));  // order comes from positions
  const auto loaded = dicom::loadFiles(files);
  EXPECT_TRUE(loaded.warnings.empty());
  EXPECT_EQ(loaded.modality, "CT");
  EXPECT_EQ(loaded.series_uid, written_->series.front().series_uid);
  EXPECT_TRUE(loaded.geometry.sameGrid(phantom_->hu.geometry(), 1e-4))
      << loaded.geometry.describe() << " vs " << phantom_->hu.geometry().describe();
  const auto values = voxelsOf(loaded);
  EXPECT_TRUE(std::equal(values.begin(), values.end(), phantom_->hu.voxels().begin()));
}

TEST_F(ThoraxDicom, SegFramesSitOnTheirSourceSlicesAndMatchTheMask) {
  DcmFileFormat ff;
  ASSERT_TRUE(ff.loadFile((dir_->path() / "ph" / "SEG" / "nodules.dcm").c_str()).good());
  DcmDataset* ds = ff.getDataset();
  OFString modality;
  ds->findAndGetOFString(DCM_Modality, modality);
  EXPECT_EQ(modality, "SEG");
  DcmSequenceOfItems* segments = nullptr;
  ASSERT_TRUE(ds->findAndGetSequence(DCM_SegmentSequence, segments).good());
  EXPECT_EQ(segments->card(), phantom_->truth.lesions.size());
  // Segment number -> nodule label, through the segment labels the truth names.
  std::map<Uint16, std::uint16_t> labelOf;
  for (unsigned long s = 0; s < segments->card(); ++s) {
    Uint16 number = 0;
    OFString name;
    segments->getItem(s)->findAndGetUint16(DCM_SegmentNumber, number);
    segments->getItem(s)->findAndGetOFString(DCM_SegmentLabel, name);
    for (const auto& l : phantom_->truth.lesions) {
      if (l.name == name.c_str()) {
        labelOf[number] = l.label;
      }
    }
  }
  ASSERT_EQ(labelOf.size(), phantom_->truth.lesions.size());
  OFString refSeries;
  ASSERT_TRUE(ds->findAndGetOFStringArray(DCM_SeriesInstanceUID, refSeries, OFTrue).good());

  DcmSequenceOfItems* frames = nullptr;
  ASSERT_TRUE(ds->findAndGetSequence(DCM_PerFrameFunctionalGroupsSequence, frames).good());
  const Uint8* bits = nullptr;
  unsigned long bytes = 0;
  ASSERT_TRUE(ds->findAndGetUint8Array(DCM_PixelData, bits, &bytes).good());
  const Geometry& g = phantom_->hu.geometry();
  const std::size_t perFrame = static_cast<std::size_t>(g.size().x * g.size().y);
  ASSERT_EQ(bytes * 8, perFrame * frames->card());
  const auto& sops = written_->series.front().sop_instance_uids;
  std::size_t checkedVoxels = 0;
  for (unsigned long f = 0; f < frames->card(); ++f) {
    DcmItem* item = frames->getItem(f);
    DcmItem* pos = nullptr;
    ASSERT_TRUE(item->findAndGetSequenceItem(DCM_PlanePositionSequence, pos).good());
    Float64 z = 0.0;
    pos->findAndGetFloat64(DCM_ImagePositionPatient, z, 2);
    const double kf = (z - g.origin()[2]) / g.spacing()[2];
    const auto k = static_cast<std::int64_t>(std::lround(kf));
    ASSERT_NEAR(kf, static_cast<double>(k), 1e-3);
    DcmItem* deriv = nullptr;
    DcmItem* source = nullptr;
    ASSERT_TRUE(item->findAndGetSequenceItem(DCM_DerivationImageSequence, deriv).good());
    ASSERT_TRUE(deriv->findAndGetSequenceItem(DCM_SourceImageSequence, source).good());
    OFString sop;
    source->findAndGetOFString(DCM_ReferencedSOPInstanceUID, sop);
    EXPECT_EQ(std::string(sop.c_str()), sops[static_cast<std::size_t>(k)]);
    DcmItem* segId = nullptr;
    ASSERT_TRUE(item->findAndGetSequenceItem(DCM_SegmentIdentificationSequence, segId).good());
    Uint16 segment = 0;
    segId->findAndGetUint16(DCM_ReferencedSegmentNumber, segment);
    ASSERT_TRUE(labelOf.count(segment)) << segment;
    const std::uint16_t label = labelOf[segment];
    const auto slice = phantom_->nodules.voxels().slice(k);
    for (std::size_t p = 0; p < perFrame; ++p) {
      const std::size_t bit = f * perFrame + p;
      const bool set = ((bits[bit / 8] >> (bit % 8)) & 1u) != 0;
      ASSERT_EQ(set, slice[p] == label) << "frame " << f << " pixel " << p;
      checkedVoxels += set ? 1 : 0;
    }
  }
  std::int64_t labelled = 0;
  for (auto v : phantom_->nodules.voxels().voxels()) {
    labelled += v != 0 ? 1 : 0;
  }
  EXPECT_EQ(static_cast<std::int64_t>(checkedVoxels), labelled);
}

TEST(BreastDicom, PhasesAreSeriesWithTemporalPositionsAndReadBackIdentically) {
  test::TempDir dir("breast-dicom");
  phantoms::BreastDceSpec spec;
  spec.size = {64, 64, 16};
  spec.spacing_mm = {5.6, 5.6, 10.0};
  spec.phases = 3;
  const auto p = phantoms::makeBreastDce(spec);
  const auto w = phantoms::writeBreastDce(p, dir / "br");
  ASSERT_EQ(w.series.size(), 3u);
  std::vector<fs::path> all;
  for (int n = 0; n < 3; ++n) {
    const auto files = dicom::filesIn(dir / "br" / "MR" / ("phase-" + std::to_string(n + 1)));
    ASSERT_EQ(files.size(), 16u);
    const auto loaded = dicom::loadFiles(files);
    EXPECT_EQ(loaded.modality, "MR");
    EXPECT_TRUE(loaded.geometry.sameGrid(p.dce.geometry(), 1e-4));
    const auto values = voxelsOf(loaded);
    EXPECT_TRUE(std::equal(values.begin(), values.end(),
                           p.dce.phase(static_cast<std::size_t>(n)).volume.voxels().begin()));
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile(files.front().c_str()).good());
    OFString tpi;
    OFString ntp;
    OFString position;
    ff.getDataset()->findAndGetOFString(DCM_TemporalPositionIdentifier, tpi);
    ff.getDataset()->findAndGetOFString(DCM_NumberOfTemporalPositions, ntp);
    ff.getDataset()->findAndGetOFString(DCM_PatientPosition, position);
    EXPECT_EQ(std::string(tpi.c_str()), std::to_string(n + 1));
    EXPECT_EQ(std::string(ntp.c_str()), "3");
    EXPECT_EQ(std::string(position.c_str()), "HFP");
    all.insert(all.end(), files.begin(), files.end());
  }
  all.push_back(dir / "br" / "SEG" / "tumours.dcm");
  expectValidDicom(all);
}

TEST(SeriesWriter, ObliqueAnisotropicGeometrySurvivesTheRoundTrip) {
  test::TempDir dir("oblique");
  const double a = 0.3;
  const Mat3 d{std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)};
  CtVolume v(Geometry({24, 20, 6}, {0.6, 0.9, 3.0}, {-7.25, 11.5, -300.125}, d));
  for (std::size_t i = 0; i < v.voxelCount(); ++i) {
    v.data()[i] = static_cast<std::int16_t>(static_cast<int>(i % 4096) - 1024);
  }
  dicom::SeriesMetadata meta;
  const auto written = dicom::writeCtSeries(v, meta, dir / "ct");
  const auto loaded = dicom::loadFiles(dicom::filesIn(dir / "ct"));
  EXPECT_TRUE(loaded.geometry.sameGrid(v.geometry(), 1e-4)) << loaded.geometry.describe();
  const auto values = voxelsOf(loaded);
  EXPECT_TRUE(std::equal(values.begin(), values.end(), v.voxels().begin()));
  expectValidDicom(dicom::filesIn(dir / "ct"));
}

TEST(SeriesWriter, HuBeyondTheStorableRangeIsClampedAndAMissingSliceIsReported) {
  test::TempDir dir("clamp");
  CtVolume v(Geometry({8, 8, 5}, {1, 1, 2}, {0, 0, 0}), 0);
  v.at(0, 0, 0) = -3024;
  v.at(1, 0, 0) = 32000;
  dicom::writeCtSeries(v, {}, dir / "ct");
  auto files = dicom::filesIn(dir / "ct");
  const auto loaded = dicom::loadFiles(files);
  EXPECT_EQ(loaded.int16_phases.at(0).at(0, 0, 0), -1024);
  EXPECT_EQ(loaded.int16_phases.at(0).at(1, 0, 0), 3071);
  files.erase(files.begin() + 2);  // the slice at z = 4 mm goes missing
  const auto gappy = dicom::loadFiles(files);
  ASSERT_EQ(gappy.warnings.size(), 1u);
  EXPECT_NE(gappy.warnings.front().find("1 missing slice(s) between 2 and 6 mm"), std::string::npos)
      << gappy.warnings.front();
  // The grid keeps its 2 mm spacing and the gap is interpolated from its neighbours.
  EXPECT_EQ(gappy.geometry.size().z, 5);
  EXPECT_DOUBLE_EQ(gappy.geometry.spacing()[2], 2.0);
}

}  // namespace
}  // namespace idv
