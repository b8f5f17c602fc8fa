// Every file and folder of ../shared/data (see its MANIFEST.md) either loads with the geometry
// the manifest states or fails with the stated kind of error. Skipped, with a message, when the
// folder is absent (a user's machine).
#include <algorithm>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "DicomFixtures.h"
#include "ItkReference.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/MaskReader.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

class SharedData : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(root() / "MANIFEST.md")) {
      GTEST_SKIP() << "real DICOM data not found at " << root() << ": real-data tests skipped";
    }
  }
  static fs::path root() { return IDV_SHARED_DATA_DIR; }
};

std::string loadError(const fs::path& p) {
  try {
    dicom::loadFiles({p});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(SharedData, InconsistentPerFrameGroupsOfAnEnhancedMrAreRefusedNamingTheFile) {
  test::TempDir dir("perframe");
  const fs::path src = root() / "dcm_qa_enh" / "In" / "Siemens" / "XA10" / "6_1.dcm";
  ASSERT_TRUE(fs::exists(src));
  // One per-frame item fewer than NumberOfFrames.
  const fs::path shorter = dir / "short.dcm";
  fs::copy_file(src, shorter);
  test::editFile(shorter, [](DcmDataset& d) {
    DcmSequenceOfItems* seq = nullptr;
    ASSERT_TRUE(d.findAndGetSequence(DCM_PerFrameFunctionalGroupsSequence, seq).good());
    delete seq->remove(seq->card() - 1);
  });
  std::string err = loadError(shorter);
  EXPECT_NE(err.find("short.dcm: PerFrameFunctionalGroupsSequence has 5 items for 6 frames"),
            std::string::npos)
      << err;
  // One frame whose position is not a number: the frames can no longer be placed.
  const fs::path nanPos = dir / "nanpos.dcm";
  fs::copy_file(src, nanPos);
  test::editFile(nanPos, [](DcmDataset& d) {
    DcmItem* frame = nullptr;
    ASSERT_TRUE(d.findAndGetSequenceItem(DCM_PerFrameFunctionalGroupsSequence, frame, 2).good());
    DcmItem* plane = nullptr;
    ASSERT_TRUE(frame->findOrCreateSequenceItem(DCM_PlanePositionSequence, plane, 0).good());
    plane->putAndInsertString(DCM_ImagePositionPatient, "nan\\0\\0");
  });
  err = loadError(nanPos);
  EXPECT_NE(err.find("nanpos.dcm"), std::string::npos) << err;
  EXPECT_FALSE(err.empty()) << "a frame without a usable position was accepted";
}

TEST_F(SharedData, LidcChestCtLoadsWithTheManifestGeometryAndPaddingHandled) {
  const auto ct = dicom::loadPath(root() / "lidc-idri-0001");
  EXPECT_EQ(ct.modality, "CT");
  EXPECT_EQ(ct.geometry.size(), (Size3{512, 512, 133}));
  EXPECT_DOUBLE_EQ(ct.geometry.spacing()[0], 0.703125);
  EXPECT_NEAR(ct.geometry.spacing()[2], 2.5, 1e-6);
  EXPECT_NEAR(ct.geometry.origin()[2], -340.0, 1e-6);  // z from -340 (k = 0) ...
  EXPECT_NEAR(ct.geometry.indexToLps(Index3{0, 0, 132})[2], -10.0, 1e-6);  // ... to -10 mm
  EXPECT_TRUE(ct.warnings.empty()) << ct.warnings.front();
  // PixelPaddingValue is stored as US 63536: read with PixelRepresentation 1 it is -2000.
  const auto header = dicom::readImageHeader(root() / "lidc-idri-0001" / "1-066.dcm");
  ASSERT_TRUE(header && header->pixel_padding);
  EXPECT_EQ(*header->pixel_padding, -2000.0);
  // Outside the reconstruction circle the scanner wrote stored -1024, i.e. -2048 HU (not the
  // padding value): the data keep it; windows and transfer functions treat it as air.
  const auto& v = ct.int16_phases.at(0);
  const auto [lo, hi] = std::minmax_element(v.voxels().begin(), v.voxels().end());
  EXPECT_EQ(*lo, -2048);
  EXPECT_EQ(v.at(0, 0, 66), -2048);
  EXPECT_GT(*hi, 500);
  EXPECT_LT(*hi, 4000);
}

/// Voxels where idv and ITK-GDCM differ: those PixelPaddingValue explains (stored -2000 with
/// intercept -1024: GDCM leaves -3024 HU, idv makes them -1024 HU) and any other.
struct ItkDifference {
  std::size_t padded = 0;
  std::size_t other = 0;
};

ItkDifference compareWithItk(const dicom::LoadedSeries& ours, const CtVolume& itk) {
  ItkDifference d;
  const auto& a = ours.int16_phases.at(0).voxels();
  const auto& b = itk.voxels();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) {
      (a[i] == -1024 && b[i] == -3024) ? ++d.padded : ++d.other;
    }
  }
  return d;
}

TEST_F(SharedData, LidcMatchesItkGdcmReaderExceptPadding) {
  const auto ours = dicom::loadPath(root() / "lidc-idri-0001");
  const CtVolume itk = test::readWithItkGdcm(root() / "lidc-idri-0001");
  ASSERT_TRUE(ours.geometry.sameGrid(itk.geometry(), 1e-4))
      << ours.geometry.describe() << " vs " << itk.geometry().describe();
  const ItkDifference d = compareWithItk(ours, itk);
  EXPECT_EQ(d.other, 0u);
  EXPECT_EQ(d.padded, 0u);  // no pixel of this series carries the padding value
}

TEST_F(SharedData, ThinSliceLidcMatchesItkGdcmReaderExceptPadding) {
  const auto ours = dicom::loadPath(root() / "lidc-idri-0002");
  EXPECT_EQ(ours.geometry.size(), (Size3{512, 512, 261}));
  EXPECT_NEAR(ours.geometry.spacing()[2], 1.25, 1e-6);
  EXPECT_NEAR(ours.geometry.spacing()[0], 0.681641, 1e-6);
  EXPECT_TRUE(ours.warnings.empty()) << ours.warnings.front();
  const CtVolume itk = test::readWithItkGdcm(root() / "lidc-idri-0002");
  ASSERT_TRUE(ours.geometry.sameGrid(itk.geometry(), 1e-4))
      << ours.geometry.describe() << " vs " << itk.geometry().describe();
  const ItkDifference d = compareWithItk(ours, itk);
  EXPECT_EQ(d.other, 0u);
  EXPECT_GT(d.padded, 0u);  // this series does pad outside the reconstruction circle
}

TEST_F(SharedData, LungPetCtDxSecondVendorLoadsThroughFoldersWithSpaces) {
  const auto ct = dicom::loadPath(root() / "lung-pet-ct-dx");
  EXPECT_EQ(ct.geometry.size(), (Size3{512, 512, 30}));
  EXPECT_DOUBLE_EQ(ct.geometry.spacing()[0], 0.646484375);
  EXPECT_NEAR(ct.geometry.spacing()[2], 8.0, 1e-6);
  EXPECT_NEAR(ct.geometry.origin()[2], 80.0, 1e-6);
  EXPECT_NEAR(ct.geometry.indexToLps(Index3{0, 0, 29})[2], 312.0, 1e-6);
  const CtVolume itk = test::readWithItkGdcm(
      root() /
      "lung-pet-ct-dx/Lung-PET-CT-Dx/Lung_Dx-A0002/04-25-2007-NA-ThoraxAThoraxRoutine Adult-34834/"
      "2.000000-ThoraxRoutine  8.0.0  B70f-62919");
  EXPECT_TRUE(ct.geometry.sameGrid(itk.geometry(), 1e-4));
  const auto& v = ct.int16_phases.at(0);
  EXPECT_TRUE(std::equal(v.voxels().begin(), v.voxels().end(), itk.voxels().begin()));
}

TEST_F(SharedData, DynamicMrSplitsIntoThreePhasesByAcquisition) {
  const auto mr = dicom::loadPath(root() / "imagedata-dynamic");
  ASSERT_EQ(mr.phaseCount(), 3u);
  EXPECT_EQ(mr.geometry.size(), (Size3{152, 192, 3}));
  EXPECT_NEAR(mr.geometry.spacing()[0], 2.0833, 1e-3);
  EXPECT_NEAR(mr.phase_times_s[1], 34.65 - 31.66, 0.01);
  EXPECT_NEAR(mr.phase_times_s[2], 37.64 - 31.66, 0.01);
}

TEST_F(SharedData, OneMrImageInEightTransferSyntaxesDecodesIdenticallyAndJpeg2000FailsClearly) {
  const fs::path in = root() / "dcm_qa_ts" / "In";
  const auto reference = dicom::loadFiles({in / "1.dcm"}).floatCopy();
  for (int n = 2; n <= 8; ++n) {
    const auto v = dicom::loadFiles({in / (std::to_string(n) + ".dcm")}).floatCopy();
    EXPECT_TRUE(std::equal(v.voxels().begin(), v.voxels().end(), reference.voxels().begin())) << n;
  }
  const std::string err = loadError(in / "9.dcm");
  EXPECT_NE(err.find("9.dcm: cannot decode pixel data in transfer syntax JPEG 2000"),
            std::string::npos)
      << err;
}

TEST_F(SharedData, EnhancedMultiFrameMrFromTwoVendors) {
  const auto siemens = dicom::loadPath(root() / "dcm_qa_enh" / "In" / "Siemens");
  EXPECT_EQ(siemens.phaseCount(), 4u);  // 4 time points, one file each
  EXPECT_EQ(siemens.geometry.size(), (Size3{64, 64, 6}));
  const auto scan = dicom::scan(root() / "dcm_qa_enh" / "In" / "Philips");
  ASSERT_EQ(scan.allSeries().size(), 1u);
  const auto* philips = scan.allSeries().front();
  ASSERT_EQ(philips->stacks.size(), 2u);  // magnitude and field map are never mixed
  for (std::size_t s = 0; s < 2; ++s) {
    const auto v = dicom::loadSeries(*philips, s);
    EXPECT_EQ(v.geometry.size(), (Size3{64, 64, 32})) << s;
  }
}

TEST_F(SharedData, LiverSegPlacesOnItsThreeCtSlicesInEveryReadableEncoding) {
  const auto ct = dicom::loadPath(root() / "dcmqi/data/segmentations/ct-3slice");
  EXPECT_EQ(ct.geometry.size(), (Size3{512, 512, 3}));
  const fs::path data = root() / "pydicom-data/data";
  const auto reference = dicom::readSegmentation(data / "liver.dcm", ct.geometry, ct.series_uid);
  const auto count = std::count_if(reference.labels.voxels().voxels().begin(),
                                   reference.labels.voxels().voxels().end(),
                                   [](std::uint16_t v) { return v != 0; });
  EXPECT_GT(count, 10000);
  for (const char* name : {"liver_expb.dcm"}) {
    const auto m = dicom::readSegmentation(data / name, ct.geometry);
    EXPECT_TRUE(std::equal(m.labels.voxels().voxels().begin(), m.labels.voxels().voxels().end(),
                           reference.labels.voxels().voxels().begin()))
        << name;
  }
  // JPEG 2000, Deflated Image Frame Compression (1.2.840.10008.1.2.8.1, newer than DCMTK
  // 3.6.7) and 1-bit RLE cannot be decoded by DCMTK 3.6.7: the error names the syntax.
  const std::pair<const char*, const char*> undecodable[] = {
      {"liver_j2k.dcm", "JPEG 2000"},
      {"liver_nonbyte_aligned_j2k.dcm", "JPEG 2000"},
      {"liver_deflate.dcm", "1.2.840.10008.1.2.8.1"},
      {"liver_nonbyte_aligned_deflate.dcm", "1.2.840.10008.1.2.8.1"},
      {"liver_rle.dcm", "RLE Lossless"},  // DCMTK's RLE decoder takes no 1-bit frames
      {"liver_nonbyte_aligned_rle.dcm", "RLE Lossless"},
  };
  for (const auto& [name, syntax] : undecodable) {
    try {
      dicom::readSegmentation(data / name, ct.geometry);
      ADD_FAILURE() << name << " decoded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(syntax), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  // The 510 x 510 variants are placed by their frame positions on the 512 x 512 grid.
  for (const char* name : {"liver_nonbyte_aligned.dcm"}) {
    const auto m = dicom::readSegmentation(data / name, ct.geometry);
    const auto n =
        std::count_if(m.labels.voxels().voxels().begin(), m.labels.voxels().voxels().end(),
                      [](std::uint16_t v) { return v != 0; });
    EXPECT_GT(n, 10000) << name;
  }
}

TEST_F(SharedData, EveryListedFileLoadsOrFailsWithItsStatedKindOfError) {
  // path -> "OK WxHxD" or a fragment of the expected error.
  const std::string kJ2k = "transfer syntax JPEG 2000";
  const std::string kColour = "is a colour image";
  const std::string kNoGeometry = "has no ImagePositionPatient";
  const std::string kNotImage = "no image series found";
  const std::string kScreen =
      "not a slice of a volume: secondary capture that has no ImagePositionPatient";
  std::map<std::string, std::string> expected = {
      {"dcm_qa_enh/In/Philips/IM_0027_fMAP.dcm", "OK 64x64x32"},
      {"dcmqi/data/segmentations/ct-3slice/01.dcm", "OK 512x512x1"},
      {"dcmqi/data/segmentations/ct-3slice/02.dcm", "OK 512x512x1"},
      {"dcmqi/data/segmentations/ct-3slice/03.dcm", "OK 512x512x1"},
      {"dcmqi/data/sr-example/rwvm.dcm", kNotImage},
      {"dcmqi/data/sr-example/seg.dcm", kNotImage},
      {"dcmqi/data/sr-example/sr.dcm", kNotImage},
      {"pydicom-data/data/693_J2KR.dcm", kJ2k},
      {"pydicom-data/data/693_UNCI.dcm", "OK 512x512x1"},
      {"pydicom-data/data/693_UNCR.dcm", "OK 512x512x1"},
      {"pydicom-data/data/JLSL_08_07_0_1F.dcm", kNoGeometry},
      {"pydicom-data/data/JLSL_16_15_1_1F.dcm", kNoGeometry},
      {"pydicom-data/data/JPEG-LL.dcm", kNoGeometry},
      {"pydicom-data/data/JPEG2000_UNC.dcm", kNoGeometry},
      {"pydicom-data/data/JPGLosslessP14SV1_1s_1f_8b.dcm", kNoGeometry},
      {"pydicom-data/data/MR-SIEMENS-DICOM-WithOverlays.dcm", "OK 484x484x1"},
      {"pydicom-data/data/MR2_J2KI.dcm", kJ2k},
      {"pydicom-data/data/MR2_J2KR.dcm", kJ2k},
      {"pydicom-data/data/MR2_UNCI.dcm", "OK 1024x1024x1"},
      {"pydicom-data/data/MR2_UNCR.dcm", "OK 1024x1024x1"},
      {"pydicom-data/data/RG1_J2KI.dcm", kNoGeometry},
      {"pydicom-data/data/RG3_J2KI.dcm", kNoGeometry},
      {"pydicom-data/data/RG3_J2KR.dcm", kNoGeometry},
      {"pydicom-data/data/bad_sequence.dcm", "OK 512x512x1"},
      {"pydicom-data/data/eCT_Supplemental.dcm", "OK 512x512x2"},
      {"pydicom-data/data/explicit_VR-UN.dcm", kNoGeometry},
      {"pydicom-data/data/mlut_18.dcm", kNoGeometry},
      {"pydicom-data/data/vlut_04.dcm", kNoGeometry},
      {"pydicom-data/data/parametric_map_double_float.dcm", "OK 128x128x1"},
      {"pydicom-data/data/parametric_map_float.dcm", "OK 128x128x1"},
  };
  for (const char* f : {"6_1", "6_2", "6_3", "6_4"}) {
    expected[std::string("dcm_qa_enh/In/Siemens/XA10/") + f + ".dcm"] = "OK 64x64x6";
  }
  for (const char* f :
       {"emri_small", "emri_small_RLE", "emri_small_big_endian", "emri_small_jpeg_2k_lossless",
        "emri_small_jpeg_2k_lossless_too_short", "emri_small_jpeg_ls_lossless"}) {
    expected[std::string("pydicom-data/data/") + f + ".dcm"] =
        kNoGeometry;  // stripped of functional groups
  }
  std::ifstream list(root() / "FILES.txt");
  std::string line;
  std::getline(list, line);  // header
  int checked = 0;
  while (std::getline(list, line)) {
    const std::string path = line.substr(0, line.find('|'));
    const std::string photometric = line.substr(line.rfind('|') + 1);
    const std::string sopClass = line.substr(line.find('|', line.find('|') + 1) + 1);
    std::string want;
    if (expected.count(path)) {
      want = expected[path];
    } else if (path.find("liver") != std::string::npos) {
      want = kNotImage;  // SEG alone: no image series (the SEG test places them)
    } else if (sopClass.rfind("=SecondaryCapture", 0) == 0) {
      want = kScreen;  // listed apart as an other image, never decoded as a slice
    } else if (line.find("|[US]|") != std::string::npos) {
      want = kNoGeometry;  // ultrasound frames have no place in patient space: listed apart
    } else if (photometric.find("MONOCHROME") == std::string::npos) {
      want = kColour;  // RGB, YBR, PALETTE COLOR
    } else {
      ADD_FAILURE() << path << " has no expectation";
      continue;
    }
    const fs::path file = root() / path;
    if (want.rfind("OK ", 0) == 0) {
      try {
        const auto v = dicom::loadFiles({file});
        const Size3 s = v.geometry.size();
        EXPECT_EQ(
            "OK " + std::to_string(s.x) + "x" + std::to_string(s.y) + "x" + std::to_string(s.z),
            want)
            << path;
      } catch (const std::exception& e) {
        ADD_FAILURE() << path << ": " << e.what();
      }
    } else {
      const std::string err = loadError(file);
      EXPECT_NE(err.find(want), std::string::npos) << path << " -> " << err;
      const std::string where = want == kNotImage ? file.parent_path().string() : file.string();
      EXPECT_NE(err.find(where), std::string::npos)
          << "error does not name " << where << ": " << err;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 90);
}

}  // namespace
}  // namespace idv
