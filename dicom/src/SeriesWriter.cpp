#include "idv/dicom/SeriesWriter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <dcmtk/dcmdata/dcuid.h>

#include "DcmtkSupport.h"
#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"

namespace idv::dicom {

namespace fs = std::filesystem;
using detail::formatDS;
using detail::putString;

namespace {

constexpr int kCtIntercept = -1024;

struct PixelFormat {
  unsigned bits_stored = 16;
  bool is_signed = false;
};

void putCommon(DcmDataset& ds, const SeriesMetadata& m, const Geometry& g, std::int64_t k,
               const std::string& sopClass, const std::string& sopInstance) {
  putString(ds, DCM_SpecificCharacterSet, "ISO_IR 100");
  putString(ds, DCM_SOPClassUID, sopClass);
  putString(ds, DCM_SOPInstanceUID, sopInstance);
  putString(ds, DCM_StudyDate, m.study_date);
  putString(ds, DCM_SeriesDate, m.study_date);
  putString(ds, DCM_AcquisitionDate, m.study_date);
  putString(ds, DCM_ContentDate, m.study_date);
  putString(ds, DCM_StudyTime, m.study_time);
  putString(ds, DCM_SeriesTime, m.acquisition_time);
  putString(ds, DCM_AcquisitionTime, m.acquisition_time);
  putString(ds, DCM_ContentTime, m.acquisition_time);
  putString(ds, DCM_AccessionNumber, "");
  putString(ds, DCM_Modality, m.modality == Modality::CT ? "CT" : "MR");
  putString(ds, DCM_Manufacturer, m.manufacturer);
  putString(ds, DCM_ManufacturerModelName, m.model_name);
  putString(ds, DCM_ReferringPhysicianName, "");
  putString(ds, DCM_StudyDescription, m.study_description);
  putString(ds, DCM_SeriesDescription, m.series_description);
  putString(ds, DCM_PatientName, m.patient_name);
  putString(ds, DCM_PatientID, m.patient_id);
  putString(ds, DCM_PatientBirthDate, "");
  putString(ds, DCM_PatientSex, m.patient_sex);
  putString(ds, DCM_BodyPartExamined, m.body_part);
  if (!m.image_laterality.empty()) {
    putString(ds, DCM_ImageLaterality, m.image_laterality);
  }
  putString(ds, DCM_PatientPosition, m.patient_position);
  putString(ds, DCM_StudyInstanceUID, m.study_uid);
  putString(ds, DCM_SeriesInstanceUID, m.series_uid);
  putString(ds, DCM_StudyID, m.study_id);
  putString(ds, DCM_SeriesNumber, std::to_string(m.series_number));
  putString(ds, DCM_AcquisitionNumber, std::to_string(m.acquisition_number));
  putString(ds, DCM_InstanceNumber, std::to_string(k + 1));
  putString(ds, DCM_FrameOfReferenceUID, m.frame_of_reference_uid);
  putString(ds, DCM_PositionReferenceIndicator, "");

  const Vec3 pos = g.indexToLps(Index3{0, 0, k});
  putString(ds, DCM_ImagePositionPatient,
            formatDS(pos[0]) + "\\" + formatDS(pos[1]) + "\\" + formatDS(pos[2]));
  const Vec3 row = column(g.direction(), 0);
  const Vec3 col = column(g.direction(), 1);
  putString(ds, DCM_ImageOrientationPatient,
            formatDS(row[0]) + "\\" + formatDS(row[1]) + "\\" + formatDS(row[2]) + "\\" +
                formatDS(col[0]) + "\\" + formatDS(col[1]) + "\\" + formatDS(col[2]));
  // PixelSpacing is row spacing (between rows, along j) then column spacing (along i).
  putString(ds, DCM_PixelSpacing, formatDS(g.spacing()[1]) + "\\" + formatDS(g.spacing()[0]));
  const double thickness = m.slice_thickness_mm > 0.0 ? m.slice_thickness_mm : g.spacing()[2];
  putString(ds, DCM_SliceThickness, formatDS(thickness));
  putString(ds, DCM_SpacingBetweenSlices, formatDS(g.spacing()[2]));
  putString(ds, DCM_SliceLocation, formatDS(dot(pos, g.sliceNormal())));

  putString(ds, DCM_WindowCenter, formatDS(m.window_center));
  putString(ds, DCM_WindowWidth, formatDS(m.window_width));
  if (m.temporal_positions > 0) {
    putString(ds, DCM_TemporalPositionIdentifier, std::to_string(m.temporal_position));
    putString(ds, DCM_NumberOfTemporalPositions, std::to_string(m.temporal_positions));
  }
  if (m.trigger_time_ms >= 0.0) {
    putString(ds, DCM_TriggerTime, formatDS(m.trigger_time_ms));
  }
}

void putPixelModule(DcmDataset& ds, const Geometry& g, const PixelFormat& f) {
  detail::check(ds.putAndInsertUint16(DCM_SamplesPerPixel, 1), "SamplesPerPixel");
  putString(ds, DCM_PhotometricInterpretation, "MONOCHROME2");
  detail::check(ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(g.size().y)), "Rows");
  detail::check(ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(g.size().x)), "Columns");
  detail::check(ds.putAndInsertUint16(DCM_BitsAllocated, 16), "BitsAllocated");
  detail::check(ds.putAndInsertUint16(DCM_BitsStored, static_cast<Uint16>(f.bits_stored)),
                "BitsStored");
  detail::check(ds.putAndInsertUint16(DCM_HighBit, static_cast<Uint16>(f.bits_stored - 1)),
                "HighBit");
  detail::check(ds.putAndInsertUint16(DCM_PixelRepresentation, f.is_signed ? 1 : 0),
                "PixelRepresentation");
}

void putCtModule(DcmDataset& ds) {
  putString(ds, DCM_ImageType, "ORIGINAL\\PRIMARY\\AXIAL");
  putString(ds, DCM_RescaleIntercept, std::to_string(kCtIntercept));
  putString(ds, DCM_RescaleSlope, "1");
  putString(ds, DCM_RescaleType, "HU");
  putString(ds, DCM_KVP, "120");
  putString(ds, DCM_ConvolutionKernel, "STANDARD");
}

void putMrModule(DcmDataset& ds, const SeriesMetadata& m) {
  putString(ds, DCM_ImageType, "ORIGINAL\\PRIMARY\\OTHER");
  putString(ds, DCM_ScanningSequence, "GR");
  putString(ds, DCM_SequenceVariant, "SP\\SS");
  putString(ds, DCM_ScanOptions, "");
  putString(ds, DCM_MRAcquisitionType, "3D");
  putString(ds, DCM_RepetitionTime, formatDS(m.repetition_time_ms));
  putString(ds, DCM_EchoTime, formatDS(m.echo_time_ms));
  putString(ds, DCM_EchoTrainLength, "1");
  putString(ds, DCM_FlipAngle, formatDS(m.flip_angle_deg));
  putString(ds, DCM_MagneticFieldStrength, formatDS(m.field_strength_t));
  putString(ds, DCM_ImagedNucleus, "1H");
  putString(ds, DCM_SequenceName, "fl3d_dce");
}

template <typename T, typename Encode>
WrittenSeries writeSeries(const Volume<T>& v, SeriesMetadata meta, const fs::path& dir,
                          const char* sopClass, const PixelFormat& format, Encode encode) {
  detail::requireDictionary();
  const Geometry& g = v.geometry();
  if (g.size().x > 65535 || g.size().y > 65535) {
    throw InputError(dir.string() + ": slice of " + std::to_string(g.size().x) + "x" +
                     std::to_string(g.size().y) + " does not fit DICOM Rows/Columns");
  }
  assignMissingUids(meta);
  WrittenSeries out;
  out.study_uid = meta.study_uid;
  out.series_uid = meta.series_uid;
  out.frame_of_reference_uid = meta.frame_of_reference_uid;
  out.sop_class_uid = sopClass;

  StagedPath staged(dir);
  fs::create_directories(staged.temp());
  const auto n = static_cast<std::size_t>(g.size().x * g.size().y);
  std::vector<Uint16> pixels(n);
  for (std::int64_t k = 0; k < g.size().z; ++k) {
    DcmFileFormat file;
    DcmDataset& ds = *file.getDataset();
    const std::string sop = newUid();
    putCommon(ds, meta, g, k, sopClass, sop);
    putPixelModule(ds, g, format);
    if (meta.modality == Modality::CT) {
      putCtModule(ds);
    } else {
      putMrModule(ds, meta);
    }
    const auto slice = v.slice(k);
    std::transform(slice.begin(), slice.end(), pixels.begin(), encode);
    detail::check(
        ds.putAndInsertUint16Array(DCM_PixelData, pixels.data(), static_cast<unsigned long>(n)),
        "PixelData");
    char name[32];
    std::snprintf(name, sizeof name, "IM%04lld.dcm", static_cast<long long>(k + 1));
    const fs::path tempFile = staged.temp() / name;
    detail::check(file.saveFile(tempFile.c_str(), EXS_LittleEndianExplicit),
                  tempFile.string() + ": cannot write");
    out.sop_instance_uids.push_back(sop);
    out.files.push_back((dir / name).string());
  }
  staged.commit();
  return out;
}

}  // namespace

WrittenSeries writeCtSeries(const CtVolume& hu, SeriesMetadata meta, const fs::path& dir) {
  meta.modality = Modality::CT;
  return writeSeries(hu, std::move(meta), dir, UID_CTImageStorage, PixelFormat{12, false},
                     [](std::int16_t h) {
                       const int clamped = std::clamp<int>(h, kCtIntercept, 3071);
                       return static_cast<Uint16>(clamped - kCtIntercept);
                     });
}

WrittenSeries writeMrSeries(const MrVolume& mr, SeriesMetadata meta, const fs::path& dir) {
  meta.modality = Modality::MR;
  return writeSeries(mr, std::move(meta), dir, UID_MRImageStorage, PixelFormat{16, false},
                     [](std::uint16_t x) { return static_cast<Uint16>(x); });
}

}  // namespace idv::dicom
