#include "idv/dicom/SliceStackReader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "Codecs.h"
#include "DcmtkSupport.h"
#include "idv/core/Errors.h"

namespace idv::dicom {

namespace fs = std::filesystem;

namespace {

struct SliceHeader {
  fs::path file;
  Uint16 rows = 0;
  Uint16 columns = 0;
  Vec3 position{};
  Vec3 row_dir{};
  Vec3 col_dir{};
  double row_spacing = 0.0;  // between rows (along the column direction)
  double col_spacing = 0.0;  // between columns (along the row direction)
  double slope = 1.0;
  double intercept = 0.0;
  Uint16 bits_allocated = 0;
  Uint16 bits_stored = 0;
  Uint16 pixel_representation = 0;
  double along_normal = 0.0;
};

double getDS(DcmDataset& ds, const DcmTagKey& tag, unsigned long pos, const fs::path& file,
             bool required, double fallback) {
  Float64 v = 0.0;
  if (ds.findAndGetFloat64(tag, v, pos).bad()) {
    if (required) {
      throw InputError(file.string() + ": missing or unreadable " + DcmTag(tag).getTagName());
    }
    return fallback;
  }
  if (!std::isfinite(v)) {
    throw InputError(file.string() + ": " + DcmTag(tag).getTagName() + " is not finite");
  }
  return v;
}

Uint16 getUS(DcmDataset& ds, const DcmTagKey& tag, const fs::path& file) {
  Uint16 v = 0;
  if (ds.findAndGetUint16(tag, v).bad()) {
    throw InputError(file.string() + ": missing " + DcmTag(tag).getTagName());
  }
  return v;
}

SliceHeader readHeader(DcmDataset& ds, const fs::path& file) {
  SliceHeader h;
  h.file = file;
  h.rows = getUS(ds, DCM_Rows, file);
  h.columns = getUS(ds, DCM_Columns, file);
  if (h.rows == 0 || h.columns == 0) {
    throw InputError(file.string() + ": Rows or Columns is zero");
  }
  h.bits_allocated = getUS(ds, DCM_BitsAllocated, file);
  h.bits_stored = getUS(ds, DCM_BitsStored, file);
  h.pixel_representation = getUS(ds, DCM_PixelRepresentation, file);
  if (h.bits_allocated != 16 && h.bits_allocated != 8) {
    throw InputError(file.string() + ": BitsAllocated " + std::to_string(h.bits_allocated) +
                     " is not supported (8 or 16)");
  }
  if (h.bits_stored == 0 || h.bits_stored > h.bits_allocated) {
    throw InputError(file.string() + ": BitsStored " + std::to_string(h.bits_stored) +
                     " does not fit BitsAllocated " + std::to_string(h.bits_allocated));
  }
  for (unsigned long a = 0; a < 3; ++a) {
    h.position[a] = getDS(ds, DCM_ImagePositionPatient, a, file, true, 0.0);
    h.row_dir[a] = getDS(ds, DCM_ImageOrientationPatient, a, file, true, 0.0);
    h.col_dir[a] = getDS(ds, DCM_ImageOrientationPatient, a + 3, file, true, 0.0);
  }
  h.row_spacing = getDS(ds, DCM_PixelSpacing, 0, file, true, 0.0);
  h.col_spacing = getDS(ds, DCM_PixelSpacing, 1, file, true, 0.0);
  if (h.row_spacing <= 0.0 || h.col_spacing <= 0.0) {
    throw InputError(file.string() + ": PixelSpacing must be positive");
  }
  if (std::abs(norm(h.row_dir) - 1.0) > 1e-3 || std::abs(norm(h.col_dir) - 1.0) > 1e-3 ||
      std::abs(dot(h.row_dir, h.col_dir)) > 1e-3) {
    throw InputError(file.string() + ": ImageOrientationPatient is not orthonormal");
  }
  h.slope = getDS(ds, DCM_RescaleSlope, 0, file, false, 1.0);
  h.intercept = getDS(ds, DCM_RescaleIntercept, 0, file, false, 0.0);
  return h;
}

bool sameLayout(const SliceHeader& a, const SliceHeader& b) {
  constexpr double kTol = 1e-4;
  return a.rows == b.rows && a.columns == b.columns &&
         std::abs(a.row_spacing - b.row_spacing) < kTol &&
         std::abs(a.col_spacing - b.col_spacing) < kTol && norm(a.row_dir - b.row_dir) < kTol &&
         norm(a.col_dir - b.col_dir) < kTol;
}

template <typename T>
T toValue(double v) {
  constexpr double lo = static_cast<double>(std::numeric_limits<T>::lowest());
  constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
  if constexpr (std::is_integral_v<T>) {
    return static_cast<T>(std::clamp(std::round(v), lo, hi));
  } else {
    return static_cast<T>(v);
  }
}

template <typename T>
void decodeSlice(DcmDataset& ds, const SliceHeader& h, std::span<T> out) {
  const auto n = static_cast<unsigned long>(h.rows) * h.columns;
  if (ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr).bad()) {
    throw InputError(h.file.string() + ": cannot decode pixel data (transfer syntax " +
                     DcmXfer(ds.getOriginalXfer()).getXferName() + ")");
  }
  const unsigned shift = 32u - h.bits_stored;
  auto stored = [&](Uint32 raw) -> double {
    if (h.pixel_representation == 1) {
      // Sign-extend BitsStored bits.
      return static_cast<double>(static_cast<Sint32>(raw << shift) >> shift);
    }
    return static_cast<double>(
        raw & ((h.bits_stored == 32) ? 0xffffffffu : ((1u << h.bits_stored) - 1u)));
  };
  auto convert = [&](const auto* px, unsigned long count) {
    if (px == nullptr) {
      throw InputError(h.file.string() + ": missing PixelData");
    }
    if (count < n) {
      throw InputError(h.file.string() + ": PixelData holds " + std::to_string(count) +
                       " values, Rows x Columns needs " + std::to_string(n));
    }
    for (unsigned long p = 0; p < n; ++p) {
      out[p] = toValue<T>(stored(px[p]) * h.slope + h.intercept);
    }
  };
  unsigned long count = 0;
  if (h.bits_allocated == 16) {
    const Uint16* px = nullptr;
    ds.findAndGetUint16Array(DCM_PixelData, px, &count);
    convert(px, count);
  } else {
    const Uint8* px = nullptr;
    ds.findAndGetUint8Array(DCM_PixelData, px, &count);
    convert(px, count);
  }
}

}  // namespace

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

template <typename T>
LoadedStack<T> readSliceStack(const std::vector<fs::path>& files) {
  detail::requireDictionary();
  detail::registerCodecs();
  if (files.empty()) {
    throw InputError("no files given to read as a series");
  }
  LoadedStack<T> result;
  std::vector<SliceHeader> headers;
  headers.reserve(files.size());
  for (const auto& f : files) {
    DcmFileFormat ff;
    const OFCondition c = ff.loadFile(f.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect);
    if (c.bad()) {
      throw InputError(f.string() + ": not readable as DICOM: " + c.text());
    }
    headers.push_back(readHeader(*ff.getDataset(), f));
    if (headers.size() == 1) {
      OFString uid;
      OFString modality;
      ff.getDataset()->findAndGetOFString(DCM_SeriesInstanceUID, uid);
      ff.getDataset()->findAndGetOFString(DCM_Modality, modality);
      result.series_uid = uid.c_str();
      result.modality = modality.c_str();
    }
  }
  const SliceHeader& first = headers.front();
  for (const auto& h : headers) {
    if (!sameLayout(first, h)) {
      throw InputError(h.file.string() +
                       ": slice layout (size, spacing or orientation) differs from " +
                       first.file.string());
    }
  }
  const Vec3 normal = normalized(cross(first.row_dir, first.col_dir));
  for (auto& h : headers) {
    h.along_normal = dot(h.position, normal);
  }
  std::stable_sort(headers.begin(), headers.end(), [](const SliceHeader& a, const SliceHeader& b) {
    return a.along_normal < b.along_normal;
  });
  double spacing = first.row_spacing;  // single slice: assume the in-plane spacing
  if (headers.size() > 1) {
    std::vector<double> gaps;
    for (std::size_t s = 1; s < headers.size(); ++s) {
      gaps.push_back(headers[s].along_normal - headers[s - 1].along_normal);
    }
    std::vector<double> sortedGaps = gaps;
    std::nth_element(sortedGaps.begin(),
                     sortedGaps.begin() + static_cast<long>(sortedGaps.size() / 2),
                     sortedGaps.end());
    spacing = sortedGaps[sortedGaps.size() / 2];
    if (spacing <= 1e-6) {
      throw InputError(headers.front().file.string() +
                       ": several slices share one position (duplicate positions)");
    }
    for (std::size_t s = 0; s < gaps.size(); ++s) {
      if (std::abs(gaps[s] - spacing) > std::max(0.01, 0.01 * spacing)) {
        std::ostringstream os;
        os << "irregular slice spacing: " << gaps[s] << " mm between positions "
           << headers[s].along_normal << " and " << headers[s + 1].along_normal << " mm (median "
           << spacing << " mm)";
        result.warnings.push_back(os.str());
      }
    }
  }
  Mat3 direction{first.row_dir[0], first.col_dir[0], normal[0],
                 first.row_dir[1], first.col_dir[1], normal[1],
                 first.row_dir[2], first.col_dir[2], normal[2]};
  const Geometry g(Size3{first.columns, first.rows, static_cast<std::int64_t>(headers.size())},
                   Vec3{first.col_spacing, first.row_spacing, spacing}, headers.front().position,
                   direction);
  result.volume = Volume<T>(g);
  for (std::size_t k = 0; k < headers.size(); ++k) {
    DcmFileFormat ff;
    const OFCondition c = ff.loadFile(headers[k].file.c_str());
    if (c.bad()) {
      throw InputError(headers[k].file.string() + ": not readable as DICOM: " + c.text());
    }
    decodeSlice<T>(*ff.getDataset(), headers[k], result.volume.slice(static_cast<std::int64_t>(k)));
    result.sorted_files.push_back(headers[k].file.string());
  }
  return result;
}

template LoadedStack<std::int16_t> readSliceStack(const std::vector<fs::path>&);
template LoadedStack<std::uint16_t> readSliceStack(const std::vector<fs::path>&);
template LoadedStack<float> readSliceStack(const std::vector<fs::path>&);

}  // namespace idv::dicom
