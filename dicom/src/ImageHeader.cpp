#include "idv/dicom/ImageHeader.h"

#include "DcmtkGuard.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>

#include "DcmtkSupport.h"
#include "idv/core/Errors.h"

namespace idv::dicom {

namespace fs = std::filesystem;

namespace {

std::string str(DcmItem& item, const DcmTagKey& tag, bool all = false) {
  OFString v;
  if (all) {
    item.findAndGetOFStringArray(tag, v);
  } else {
    item.findAndGetOFString(tag, v);
  }
  return v.c_str();
}

bool ds3(DcmItem& item, const DcmTagKey& tag, Vec3& out) {
  for (unsigned long i = 0; i < 3; ++i) {
    Float64 v = 0.0;
    if (item.findAndGetFloat64(tag, v, i).bad()) {
      return false;
    }
    out[i] = v;
  }
  return true;
}

/// ImagePositionPatient of `item` into `f`, with the precision its text was written to.
bool position(DcmItem& item, FrameInfo& f) {
  if (!ds3(item, DCM_ImagePositionPatient, f.position)) {
    return false;
  }
  for (unsigned long i = 0; i < 3; ++i) {
    OFString text;
    item.findAndGetOFString(DCM_ImagePositionPatient, text, i);
    f.position_quantum[i] = decimalQuantum(text.c_str());
  }
  return true;
}

bool orientation(DcmItem& item, Vec3& row, Vec3& col) {
  for (unsigned long i = 0; i < 3; ++i) {
    Float64 a = 0.0;
    Float64 b = 0.0;
    if (item.findAndGetFloat64(DCM_ImageOrientationPatient, a, i).bad() ||
        item.findAndGetFloat64(DCM_ImageOrientationPatient, b, i + 3).bad()) {
      return false;
    }
    row[i] = a;
    col[i] = b;
  }
  return true;
}

bool spacing(DcmItem& item, double& rowSpacing, double& colSpacing) {
  Float64 a = 0.0;
  Float64 b = 0.0;
  if (item.findAndGetFloat64(DCM_PixelSpacing, a, 0).bad() ||
      item.findAndGetFloat64(DCM_PixelSpacing, b, 1).bad()) {
    return false;
  }
  rowSpacing = a;
  colSpacing = b;
  return true;
}

double ds(DcmItem& item, const DcmTagKey& tag, double fallback) {
  Float64 v = 0.0;
  return item.findAndGetFloat64(tag, v).good() ? v : fallback;
}

int is(DcmItem& item, const DcmTagKey& tag, int fallback) {
  Sint32 v = 0;
  return item.findAndGetSint32(tag, v).good() ? static_cast<int>(v) : fallback;
}

/// Functional group sequence item `tag` inside `group` (shared or per-frame), or nullptr.
DcmItem* fgItem(DcmItem* group, const DcmTagKey& tag) {
  if (group == nullptr) {
    return nullptr;
  }
  DcmItem* item = nullptr;
  return group->findAndGetSequenceItem(tag, item).good() ? item : nullptr;
}

/// Applies the functional groups found in `group` to frame `f`.
void applyGroups(DcmItem* group, FrameHeader& f) {
  if (DcmItem* pos = fgItem(group, DCM_PlanePositionSequence)) {
    f.has_geometry = position(*pos, f.geometry) || f.has_geometry;
  }
  if (DcmItem* ori = fgItem(group, DCM_PlaneOrientationSequence)) {
    orientation(*ori, f.geometry.row, f.geometry.col);
  }
  if (DcmItem* pm = fgItem(group, DCM_PixelMeasuresSequence)) {
    spacing(*pm, f.geometry.row_spacing, f.geometry.col_spacing);
  }
  if (DcmItem* pvt = fgItem(group, DCM_PixelValueTransformationSequence)) {
    f.slope = ds(*pvt, DCM_RescaleSlope, f.slope);
    f.intercept = ds(*pvt, DCM_RescaleIntercept, f.intercept);
  }
  for (const DcmTagKey& typeSeq : {DCM_MRImageFrameTypeSequence, DCM_CTImageFrameTypeSequence}) {
    if (DcmItem* ft = fgItem(group, typeSeq)) {
      f.frame_type = str(*ft, DCM_FrameType, true);
    }
  }
  if (DcmItem* fc = fgItem(group, DCM_FrameContentSequence)) {
    Uint32 t = 0;  // UL
    if (fc->findAndGetUint32(DCM_TemporalPositionIndex, t).good()) {
      f.geometry.temporal_position = static_cast<int>(t);
    }
    const std::string dt = str(*fc, DCM_FrameAcquisitionDateTime);
    if (dt.size() >= 14) {
      f.geometry.acquisition_time_s = parseDicomTime(dt.substr(8));
    }
  }
  if (DcmItem* timing = fgItem(group, DCM_CardiacSynchronizationSequence)) {
    const double tt = ds(*timing, DCM_NominalCardiacTriggerDelayTime, -1.0);
    if (tt >= 0.0) {
      f.geometry.trigger_time_ms = tt;
    }
  }
}

bool looksLikeDicomFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char buf[132] = {};
  in.read(buf, sizeof buf);
  if (in.gcount() == static_cast<std::streamsize>(sizeof buf) &&
      std::memcmp(buf + 128, "DICM", 4) == 0) {
    return true;
  }
  // Without preamble: a plausible first group (0002 meta or 0008 identifying) in either order.
  if (in.gcount() >= 8) {
    const auto g = static_cast<unsigned>(static_cast<unsigned char>(buf[0]) |
                                         (static_cast<unsigned char>(buf[1]) << 8));
    const auto gBig = static_cast<unsigned>((static_cast<unsigned char>(buf[0]) << 8) |
                                            static_cast<unsigned char>(buf[1]));
    return g == 0x0002 || g == 0x0008 || gBig == 0x0008;
  }
  return false;
}

}  // namespace

bool ImageHeader::isLocalizer() const {
  return image_type.find("LOCALIZER") != std::string::npos;
}

double decimalQuantum(const std::string& value) {
  const std::size_t e = value.find_first_of("eE");
  const std::string mantissa = value.substr(0, e);
  if (mantissa.find_first_of("0123456789") == std::string::npos) {
    return 0.0;
  }
  int exponent = 0;
  if (e != std::string::npos) {
    try {
      exponent = std::stoi(value.substr(e + 1));
    } catch (...) {
      return 0.0;
    }
  }
  int decimals = 0;
  const std::size_t point = mantissa.find('.');
  if (point != std::string::npos) {
    for (std::size_t i = point + 1; i < mantissa.size() && std::isdigit(mantissa[i]) != 0; ++i) {
      ++decimals;
    }
  }
  return std::pow(10.0, exponent - decimals);
}

double parseDicomTime(const std::string& tmIn) {
  std::string tm;
  for (char c : tmIn) {
    if (c != ':' && c != ' ') {
      tm.push_back(c);
    }
  }
  if (tm.size() < 2) {
    return -1.0;
  }
  try {
    const double h = std::stod(tm.substr(0, 2));
    const double m = tm.size() >= 4 ? std::stod(tm.substr(2, 2)) : 0.0;
    const double s = tm.size() >= 6 ? std::stod(tm.substr(4)) : 0.0;
    if (h > 24 || m > 59 || s >= 61) {
      return -1.0;
    }
    return h * 3600.0 + m * 60.0 + s;
  } catch (...) {
    return -1.0;
  }
}

namespace {
std::optional<ImageHeader> readImageHeaderUnguarded(const fs::path& file);
}  // namespace

std::optional<ImageHeader> readImageHeader(const fs::path& file) {
  return detail::guardDcmtk(file, [&] { return readImageHeaderUnguarded(file); });
}

namespace {
std::optional<ImageHeader> readImageHeaderUnguarded(const fs::path& file) {
  detail::requireDictionary();
  if (!looksLikeDicomFile(file)) {
    return std::nullopt;
  }
  DcmFileFormat ff;
  const OFCondition c = ff.loadFileUntilTag(file.c_str(), EXS_Unknown, EGL_noChange,
                                            DCM_MaxReadLength, ERM_autoDetect, DCM_PixelData);
  if (c.bad()) {
    throw InputError(file.string() + ": not readable as DICOM: " + c.text());
  }
  DcmDataset& d = *ff.getDataset();
  DcmMetaInfo& meta = *ff.getMetaInfo();
  ImageHeader h;
  h.file = file;
  h.sop_class_uid = str(d, DCM_SOPClassUID);
  if (h.sop_class_uid.empty()) {
    h.sop_class_uid = str(meta, DCM_MediaStorageSOPClassUID);
  }
  h.is_dicomdir = h.sop_class_uid == UID_MediaStorageDirectoryStorage;
  h.transfer_syntax_uid = str(meta, DCM_TransferSyntaxUID);
  const DcmXfer xfer(h.transfer_syntax_uid.empty()
                         ? d.getOriginalXfer()
                         : DcmXfer(h.transfer_syntax_uid.c_str()).getXfer());
  h.transfer_syntax_name = xfer.getXferName();
  if (h.transfer_syntax_uid.empty()) {
    h.transfer_syntax_uid = xfer.getXferID();
  }
  h.sop_instance_uid = str(d, DCM_SOPInstanceUID);
  h.patient_name = str(d, DCM_PatientName);
  h.patient_id = str(d, DCM_PatientID);
  h.study_uid = str(d, DCM_StudyInstanceUID);
  h.study_date = str(d, DCM_StudyDate);
  h.study_description = str(d, DCM_StudyDescription);
  h.series_uid = str(d, DCM_SeriesInstanceUID);
  h.series_description = str(d, DCM_SeriesDescription);
  h.series_number = is(d, DCM_SeriesNumber, 0);
  h.modality = str(d, DCM_Modality);
  h.image_type = str(d, DCM_ImageType, true);
  h.frame_of_reference_uid = str(d, DCM_FrameOfReferenceUID);
  h.instance_number = is(d, DCM_InstanceNumber, 0);
  h.float_pixels = d.tagExists(DCM_FloatPixelData) || d.tagExists(DCM_DoubleFloatPixelData);
  if (h.is_dicomdir) {
    return h;
  }
  Uint16 u = 0;
  if (d.findAndGetUint16(DCM_Rows, u).good()) {
    h.rows = u;
  }
  if (d.findAndGetUint16(DCM_Columns, u).good()) {
    h.columns = u;
  }
  if (d.findAndGetUint16(DCM_SamplesPerPixel, u).good()) {
    h.samples_per_pixel = u;
  }
  if (d.findAndGetUint16(DCM_BitsAllocated, u).good()) {
    h.bits_allocated = u;
  }
  if (d.findAndGetUint16(DCM_BitsStored, u).good()) {
    h.bits_stored = u;
  }
  if (d.findAndGetUint16(DCM_HighBit, u).good()) {
    h.high_bit = u;
  }
  if (d.findAndGetUint16(DCM_PixelRepresentation, u).good()) {
    h.pixel_representation = u;
  }
  h.photometric = str(d, DCM_PhotometricInterpretation);
  // The header read stops before PixelData, so an image is what describes pixels; a missing
  // PixelData element is reported when the pixels are decoded.
  h.has_pixel_data = h.float_pixels || (h.rows > 0 && h.columns > 0 &&
                                        (h.bits_allocated > 0 || d.tagExists(DCM_PixelData)));
  const int frames = is(d, DCM_NumberOfFrames, 1);
  if (frames < 1) {
    throw InputError(file.string() + ": NumberOfFrames " + std::to_string(frames) +
                     " is not positive");
  }
  h.frames = static_cast<std::uint32_t>(frames);
  // Implausible sizes are refused here, before anything is allocated per frame.
  const long double pixelBytes = static_cast<long double>(h.rows) * h.columns * h.frames *
                                 std::max<std::uint16_t>(h.samples_per_pixel, 1) *
                                 std::max<std::uint16_t>(h.bits_allocated, 8) / 8.0L;
  if (h.frames > 1000000 || pixelBytes > 64.0L * 1024 * 1024 * 1024) {
    throw InputError(
        file.string() + ": " + std::to_string(h.rows) + " x " + std::to_string(h.columns) + " x " +
        std::to_string(h.frames) + " frames is not a plausible image (" +
        std::to_string(static_cast<unsigned long long>(pixelBytes / (1024.0L * 1024 * 1024))) +
        " GiB of pixels)");
  }
  // PixelPaddingValue is US or SS by PixelRepresentation; some writers store a signed value
  // as US (LIDC: 63536 for -2000). Read the raw 16 bits and interpret them.
  if (d.findAndGetUint16(DCM_PixelPaddingValue, u).good()) {
    h.pixel_padding = h.pixel_representation == 1 ? static_cast<double>(static_cast<Sint16>(u))
                                                  : static_cast<double>(u);
  } else {
    Sint16 s = 0;
    if (d.findAndGetSint16(DCM_PixelPaddingValue, s).good()) {
      h.pixel_padding = static_cast<double>(s);
    }
  }
  h.slice_thickness = ds(d, DCM_SliceThickness, 0.0);
  h.window_center = ds(d, DCM_WindowCenter, 0.0);
  h.window_width = ds(d, DCM_WindowWidth, 0.0);
  h.number_of_temporal_positions = is(d, DCM_NumberOfTemporalPositions, 0);

  // Top-level (classic) geometry and temporal keys, the defaults for every frame.
  FrameHeader top;
  top.geometry.file = file.string();
  top.geometry.rows = static_cast<int>(h.rows);
  top.geometry.columns = static_cast<int>(h.columns);
  top.has_geometry = position(d, top.geometry);
  orientation(d, top.geometry.row, top.geometry.col);
  spacing(d, top.geometry.row_spacing, top.geometry.col_spacing);
  top.slope = ds(d, DCM_RescaleSlope, 1.0);
  top.intercept = ds(d, DCM_RescaleIntercept, 0.0);
  top.geometry.temporal_position = is(d, DCM_TemporalPositionIdentifier, -1);
  top.geometry.trigger_time_ms = ds(d, DCM_TriggerTime, -1.0);
  top.geometry.acquisition_number = is(d, DCM_AcquisitionNumber, -1);
  top.geometry.acquisition_time_s = parseDicomTime(str(d, DCM_AcquisitionTime));
  if (top.geometry.acquisition_time_s < 0.0) {
    const std::string adt = str(d, DCM_AcquisitionDateTime);
    if (adt.size() >= 14) {
      top.geometry.acquisition_time_s = parseDicomTime(adt.substr(8));
    }
  }

  DcmItem* shared = nullptr;
  d.findAndGetSequenceItem(DCM_SharedFunctionalGroupsSequence, shared);
  DcmSequenceOfItems* perFrame = nullptr;
  d.findAndGetSequence(DCM_PerFrameFunctionalGroupsSequence, perFrame);
  if (shared != nullptr || perFrame != nullptr) {
    applyGroups(shared, top);
    if (perFrame != nullptr && perFrame->card() != h.frames) {
      throw InputError(file.string() + ": PerFrameFunctionalGroupsSequence has " +
                       std::to_string(perFrame->card()) + " items for " + std::to_string(h.frames) +
                       " frames");
    }
    for (std::uint32_t f = 0; f < h.frames; ++f) {
      FrameHeader fh = top;
      fh.geometry.frame = f;
      if (perFrame != nullptr) {
        applyGroups(perFrame->getItem(f), fh);
      }
      h.frame_headers.push_back(fh);
    }
  } else {
    for (std::uint32_t f = 0; f < h.frames; ++f) {
      FrameHeader fh = top;
      fh.geometry.frame = f;
      h.frame_headers.push_back(fh);
    }
  }
  return h;
}
}  // namespace

}  // namespace idv::dicom
