#include "idv/dicom/MaskReader.h"

#include "DcmtkGuard.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <dcmtk/dcmiod/cielabutil.h>

#include "Codecs.h"
#include "DcmtkSupport.h"
#include "idv/core/Errors.h"

namespace idv::dicom {

namespace fs = std::filesystem;

namespace {

std::string str(DcmItem& item, const DcmTagKey& tag) {
  OFString v;
  item.findAndGetOFString(tag, v);
  return v.c_str();
}

DcmItem* child(DcmItem* item, const DcmTagKey& seq) {
  DcmItem* out = nullptr;
  if (item == nullptr || item->findAndGetSequenceItem(seq, out).bad()) {
    return nullptr;
  }
  return out;
}

bool vec3(DcmItem* item, const DcmTagKey& tag, Vec3& out, unsigned long offset = 0) {
  if (item == nullptr) {
    return false;
  }
  for (unsigned long i = 0; i < 3; ++i) {
    Float64 v = 0.0;
    if (item->findAndGetFloat64(tag, v, i + offset).bad()) {
      return false;
    }
    out[i] = v;
  }
  return true;
}

/// Series UIDs in ReferencedSeriesSequence (SEG) or the RT referenced frame of reference tree.
void collectReferencedSeries(DcmItem& item, std::vector<std::string>& out) {
  DcmStack stack;
  while (item.search(DCM_SeriesInstanceUID, stack, ESM_afterStackTop, OFTrue).good()) {
    auto* e = dynamic_cast<DcmElement*>(stack.top());
    OFString v;
    if (e != nullptr && e->getOFString(v, 0).good() && stack.card() > 2) {
      out.emplace_back(v.c_str());
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void checkReference(const fs::path& file, const std::vector<std::string>& refs,
                    const std::string& expected) {
  if (!expected.empty() && std::find(refs.begin(), refs.end(), expected) == refs.end()) {
    throw InputError(file.string() + ": references series " +
                     (refs.empty() ? std::string("(none)") : refs.front()) +
                     ", not the loaded series " + expected);
  }
}

std::array<std::uint8_t, 3> labToRgb(DcmItem& item) {
  Uint16 lab[3] = {0, 0, 0};
  for (unsigned long i = 0; i < 3; ++i) {
    if (item.findAndGetUint16(DCM_RecommendedDisplayCIELabValue, lab[i], i).bad()) {
      return {255, 0, 0};
    }
  }
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  IODCIELabUtil::dicomLab2RGB(r, g, b, lab[0], lab[1], lab[2]);
  auto c = [](double v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
  };
  return {c(r), c(g), c(b)};
}

/// Reads `file` into `ff` and checks it is `what` (its SOP class) referencing the expected
/// series: the mask's modality, references and empty labels on `grid`. Throws InputError naming
/// the file and the problem.
LoadedMask openMask(DcmFileFormat& ff, const fs::path& file, const char* sop_class,
                    const char* what, const char* modality, const Geometry& grid,
                    const std::string& expected) {
  detail::requireDictionary();
  const OFCondition c = ff.loadFile(file.c_str());
  if (c.bad()) {
    throw InputError(file.string() + ": cannot read: " + c.text());
  }
  DcmDataset& ds = *ff.getDataset();
  if (str(ds, DCM_SOPClassUID) != sop_class) {
    throw InputError(file.string() + ": not " + what + " (SOP class " + str(ds, DCM_SOPClassUID) +
                     ")");
  }
  LoadedMask out;
  out.modality = modality;
  collectReferencedSeries(ds, out.referenced_series_uids);
  checkReference(file, out.referenced_series_uids, expected);
  out.labels = LabelVolume(grid);
  return out;
}

}  // namespace

static LoadedMask readSegmentationUnguarded(const fs::path& file, const Geometry& grid,
                                            const std::string& expected) {
  detail::registerCodecs();
  DcmFileFormat ff;
  LoadedMask out =
      openMask(ff, file, UID_SegmentationStorage, "a DICOM Segmentation", "SEG", grid, expected);
  DcmDataset& ds = *ff.getDataset();

  DcmSequenceOfItems* segments = nullptr;
  if (ds.findAndGetSequence(DCM_SegmentSequence, segments).bad() || segments->card() == 0) {
    throw InputError(file.string() + ": SEG has no SegmentSequence");
  }
  for (unsigned long s = 0; s < segments->card(); ++s) {
    DcmItem* item = segments->getItem(s);
    Uint16 number = 0;
    item->findAndGetUint16(DCM_SegmentNumber, number);
    out.labels.setLabel({number, str(*item, DCM_SegmentLabel), labToRgb(*item)});
  }

  Uint16 rows = 0;
  Uint16 cols = 0;
  Uint16 bits = 0;
  ds.findAndGetUint16(DCM_Rows, rows);
  ds.findAndGetUint16(DCM_Columns, cols);
  ds.findAndGetUint16(DCM_BitsAllocated, bits);
  Sint32 framesS = 0;
  ds.findAndGetSint32(DCM_NumberOfFrames, framesS);
  if (rows == 0 || cols == 0 || framesS <= 0) {
    throw InputError(file.string() + ": SEG has no frames");
  }
  const auto frames = static_cast<std::size_t>(framesS);
  const std::string type = str(ds, DCM_SegmentationType);
  Uint16 maxFraction = 255;
  ds.findAndGetUint16(DCM_MaximumFractionalValue, maxFraction);
  if ((type == "BINARY" && bits != 1) || (type == "FRACTIONAL" && bits != 8) ||
      (type != "BINARY" && type != "FRACTIONAL")) {
    throw InputError(file.string() + ": SegmentationType " + type + " with BitsAllocated " +
                     std::to_string(bits) + " is not supported");
  }
  // Native syntaxes are decoded on read; encapsulated ones, and syntaxes DCMTK does not know
  // (e.g. Deflated Image Frame Compression), need a codec.
  const DcmXfer original(ds.getOriginalXfer());
  OFString tsUid;
  ff.getMetaInfo()->findAndGetOFString(DCM_TransferSyntaxUID, tsUid);
  const bool known = tsUid.empty() || DcmXfer(tsUid.c_str()).getXfer() != EXS_Unknown;
  if (!known || original.isEncapsulated()) {
    const OFCondition c = known ? ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr)
                                : EC_CannotChangeRepresentation;
    if (c.bad() || !ds.canWriteXfer(EXS_LittleEndianExplicit)) {
      throw InputError(
          file.string() + ": cannot decode SEG pixel data in transfer syntax " +
          (known ? std::string(original.getXferName()) : std::string("unknown to DCMTK 3.6.7")) +
          " (" + tsUid.c_str() + "): DCMTK 3.6.7 cannot decode it for this object");
    }
  }
  const Uint8* px = nullptr;
  unsigned long bytes = 0;
  ds.findAndGetUint8Array(DCM_PixelData, px, &bytes);
  const std::size_t perFrame = static_cast<std::size_t>(rows) * cols;
  const std::size_t needed = type == "BINARY" ? (perFrame * frames + 7) / 8 : perFrame * frames;
  if (px == nullptr || bytes < needed) {
    throw InputError(file.string() + ": SEG PixelData holds " + std::to_string(bytes) + " bytes, " +
                     std::to_string(needed) + " needed for " + std::to_string(frames) + " frames");
  }

  DcmItem* shared = nullptr;
  ds.findAndGetSequenceItem(DCM_SharedFunctionalGroupsSequence, shared);
  DcmSequenceOfItems* perFrameSeq = nullptr;
  if (ds.findAndGetSequence(DCM_PerFrameFunctionalGroupsSequence, perFrameSeq).bad() ||
      perFrameSeq->card() != frames) {
    throw InputError(file.string() +
                     ": SEG PerFrameFunctionalGroupsSequence does not have one item per frame");
  }
  auto group = [&](DcmItem* frameItem, const DcmTagKey& tag) {
    DcmItem* g = child(frameItem, tag);
    return g != nullptr ? g : child(shared, tag);
  };
  std::size_t overlaps = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    DcmItem* fi = perFrameSeq->getItem(static_cast<unsigned long>(f));
    Vec3 pos{};
    Vec3 row{};
    Vec3 col{};
    if (!vec3(group(fi, DCM_PlanePositionSequence), DCM_ImagePositionPatient, pos)) {
      throw InputError(file.string() + ": SEG frame " + std::to_string(f + 1) +
                       " has no PlanePositionSequence");
    }
    DcmItem* ori = group(fi, DCM_PlaneOrientationSequence);
    if (!vec3(ori, DCM_ImageOrientationPatient, row) ||
        !vec3(ori, DCM_ImageOrientationPatient, col, 3)) {
      throw InputError(file.string() + ": SEG frame " + std::to_string(f + 1) +
                       " has no PlaneOrientationSequence");
    }
    if (norm(row - column(grid.direction(), 0)) > 1e-3 ||
        norm(col - column(grid.direction(), 1)) > 1e-3) {
      throw InputError(file.string() + ": SEG frame " + std::to_string(f + 1) +
                       " is oriented differently from the referenced series");
    }
    if (DcmItem* pm = group(fi, DCM_PixelMeasuresSequence)) {
      Float64 rs = 0.0;
      Float64 cs = 0.0;
      pm->findAndGetFloat64(DCM_PixelSpacing, rs, 0);
      pm->findAndGetFloat64(DCM_PixelSpacing, cs, 1);
      if (std::abs(rs - grid.spacing()[1]) > 1e-3 || std::abs(cs - grid.spacing()[0]) > 1e-3) {
        throw InputError(file.string() + ": SEG pixel spacing " + std::to_string(rs) + "\\" +
                         std::to_string(cs) + " differs from the referenced series");
      }
    }
    Uint16 segment = 0;
    DcmItem* sid = group(fi, DCM_SegmentIdentificationSequence);
    if (sid == nullptr || sid->findAndGetUint16(DCM_ReferencedSegmentNumber, segment).bad()) {
      throw InputError(file.string() + ": SEG frame " + std::to_string(f + 1) +
                       " names no segment");
    }
    const Vec3 ijk = grid.lpsToIndex(pos);
    const auto k = static_cast<std::int64_t>(std::llround(ijk[2]));
    const auto i0 = static_cast<std::int64_t>(std::llround(ijk[0]));
    const auto j0 = static_cast<std::int64_t>(std::llround(ijk[1]));
    if (std::abs(ijk[2] - static_cast<double>(k)) > 0.05 || k < 0 || k >= grid.size().z ||
        std::abs(ijk[0] - static_cast<double>(i0)) > 0.05 ||
        std::abs(ijk[1] - static_cast<double>(j0)) > 0.05) {
      throw InputError(file.string() + ": SEG frame " + std::to_string(f + 1) +
                       " does not lie on a slice of the referenced series");
    }
    for (std::int64_t j = 0; j < rows; ++j) {
      for (std::int64_t i = 0; i < cols; ++i) {
        const std::size_t p = f * perFrame + static_cast<std::size_t>(i + cols * j);
        const bool set =
            type == "BINARY" ? ((px[p / 8] >> (p % 8)) & 1u) != 0 : 2u * px[p] >= maxFraction;
        const Index3 v{i + i0, j + j0, k};
        if (!set || !grid.contains(v)) {
          continue;
        }
        std::uint16_t& dst = out.labels.voxels().at(v);
        overlaps += (dst != 0 && dst != segment) ? 1 : 0;
        dst = segment;
      }
    }
  }
  if (overlaps > 0) {
    out.warnings.push_back(file.string() + ": " + std::to_string(overlaps) +
                           " voxels belong to several segments; the higher segment number is kept");
  }
  return out;
}

static LoadedMask readRtStructUnguarded(const fs::path& file, const Geometry& grid,
                                        const std::string& expected) {
  DcmFileFormat ff;
  LoadedMask out = openMask(ff, file, UID_RTStructureSetStorage, "an RT Structure Set", "RTSTRUCT",
                            grid, expected);
  DcmDataset& ds = *ff.getDataset();

  DcmSequenceOfItems* rois = nullptr;
  DcmSequenceOfItems* contours = nullptr;
  if (ds.findAndGetSequence(DCM_StructureSetROISequence, rois).bad() || rois->card() == 0 ||
      ds.findAndGetSequence(DCM_ROIContourSequence, contours).bad()) {
    throw InputError(file.string() + ": RTSTRUCT has no ROIs");
  }
  std::map<Sint32, std::uint16_t> labelOf;
  for (unsigned long r = 0; r < rois->card(); ++r) {
    Sint32 number = 0;
    rois->getItem(r)->findAndGetSint32(DCM_ROINumber, number);
    const auto label = static_cast<std::uint16_t>(r + 1);
    labelOf[number] = label;
    out.labels.setLabel({label, str(*rois->getItem(r), DCM_ROIName), {255, 0, 0}});
  }
  const std::int64_t nx = grid.size().x;
  const std::int64_t ny = grid.size().y;
  for (unsigned long r = 0; r < contours->card(); ++r) {
    DcmItem* rc = contours->getItem(r);
    Sint32 ref = 0;
    rc->findAndGetSint32(DCM_ReferencedROINumber, ref);
    if (!labelOf.count(ref)) {
      out.warnings.push_back(file.string() + ": contours for unknown ROI " + std::to_string(ref) +
                             " ignored");
      continue;
    }
    const std::uint16_t label = labelOf[ref];
    if (auto info = out.labels.label(label)) {
      Sint32 rgb[3] = {255, 0, 0};
      for (unsigned long i = 0; i < 3; ++i) {
        rc->findAndGetSint32(DCM_ROIDisplayColor, rgb[i], i);
      }
      info->rgb = {static_cast<std::uint8_t>(rgb[0]), static_cast<std::uint8_t>(rgb[1]),
                   static_cast<std::uint8_t>(rgb[2])};
      out.labels.setLabel(*info);
    }
    DcmSequenceOfItems* seq = nullptr;
    if (rc->findAndGetSequence(DCM_ContourSequence, seq).bad()) {
      continue;
    }
    // Per slice, the contours of this ROI combined with the even-odd rule (holes).
    std::map<std::int64_t, std::vector<std::vector<std::pair<double, double>>>> polygons;
    for (unsigned long n = 0; n < seq->card(); ++n) {
      DcmItem* ci = seq->getItem(n);
      if (str(*ci, DCM_ContourGeometricType) != "CLOSED_PLANAR") {
        continue;
      }
      const Float64* pts = nullptr;
      unsigned long count = 0;
      DcmElement* e = nullptr;
      if (ci->findAndGetElement(DCM_ContourData, e).bad() || e->getVM() < 9) {
        continue;
      }
      std::vector<std::pair<double, double>> poly;
      double kSum = 0.0;
      count = e->getVM() / 3;
      for (unsigned long p = 0; p < count; ++p) {
        Vec3 lps{};
        for (unsigned long a = 0; a < 3; ++a) {
          Float64 v = 0.0;
          e->getFloat64(v, 3 * p + a);
          lps[a] = v;
        }
        const Vec3 ijk = grid.lpsToIndex(lps);
        poly.emplace_back(ijk[0], ijk[1]);
        kSum += ijk[2];
      }
      (void)pts;
      const double kMean = kSum / static_cast<double>(count);
      const auto k = static_cast<std::int64_t>(std::llround(kMean));
      if (k < 0 || k >= grid.size().z || std::abs(kMean - static_cast<double>(k)) > 0.25) {
        throw InputError(file.string() + ": a contour of ROI " + std::to_string(ref) +
                         " does not lie on a slice of the referenced series");
      }
      polygons[k].push_back(std::move(poly));
    }
    for (const auto& [k, polys] : polygons) {
      for (std::int64_t j = 0; j < ny; ++j) {
        const double y = static_cast<double>(j);
        std::vector<double> xs;
        for (const auto& poly : polys) {
          for (std::size_t a = 0; a < poly.size(); ++a) {
            const auto& p = poly[a];
            const auto& q = poly[(a + 1) % poly.size()];
            if ((p.second <= y) != (q.second <= y)) {
              xs.push_back(p.first + (y - p.second) * (q.first - p.first) / (q.second - p.second));
            }
          }
        }
        std::sort(xs.begin(), xs.end());
        for (std::size_t s = 0; s + 1 < xs.size(); s += 2) {
          const auto i0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(xs[s])));
          const auto i1 =
              std::min<std::int64_t>(nx - 1, static_cast<std::int64_t>(std::floor(xs[s + 1])));
          for (std::int64_t i = i0; i <= i1; ++i) {
            out.labels.voxels().at(i, j, k) = label;
          }
        }
      }
    }
  }
  return out;
}

LoadedMask readSegmentation(const fs::path& file, const Geometry& grid,
                            const std::string& expected_series_uid) {
  return detail::guardDcmtk(
      file, [&] { return readSegmentationUnguarded(file, grid, expected_series_uid); });
}

LoadedMask readRtStruct(const fs::path& file, const Geometry& grid,
                        const std::string& expected_series_uid) {
  return detail::guardDcmtk(file,
                            [&] { return readRtStructUnguarded(file, grid, expected_series_uid); });
}

std::optional<LoadedMask> findMaskFor(const ScanResult& scan, const Geometry& grid,
                                      const std::vector<std::string>& series_uids,
                                      std::vector<std::string>& warnings) {
  for (const SeriesInfo* s : scan.allSeries()) {
    for (const ImageHeader& h : s->others) {
      const bool seg = h.modality == "SEG";
      if (!seg && h.modality != "RTSTRUCT") {
        continue;
      }
      try {
        LoadedMask m = seg ? readSegmentation(h.file, grid) : readRtStruct(h.file, grid);
        const bool ours = std::any_of(m.referenced_series_uids.begin(),
                                      m.referenced_series_uids.end(), [&](const std::string& uid) {
                                        return std::find(series_uids.begin(), series_uids.end(),
                                                         uid) != series_uids.end();
                                      });
        if (ours) {
          return m;
        }
      } catch (const std::exception& e) {
        warnings.emplace_back(e.what());
      }
    }
  }
  return std::nullopt;
}

}  // namespace idv::dicom
