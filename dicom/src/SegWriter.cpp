#include "idv/dicom/SegWriter.h"

#include <algorithm>
#include <memory>
#include <vector>

#include <dcmtk/dcmfg/fgderimg.h>
#include <dcmtk/dcmfg/fgfracon.h>
#include <dcmtk/dcmfg/fgpixmsr.h>
#include <dcmtk/dcmfg/fgplanor.h>
#include <dcmtk/dcmfg/fgplanpo.h>
#include <dcmtk/dcmiod/cielabutil.h>
#include <dcmtk/dcmiod/iodreferences.h>
#include <dcmtk/dcmseg/segdoc.h>
#include <dcmtk/dcmseg/segment.h>

#include "DcmtkSupport.h"
#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"

namespace idv::dicom {

namespace fs = std::filesystem;
using detail::check;
using detail::formatDS;

namespace {

void setIdentity(DcmSegmentation& seg, const WrittenSeries& src, const SeriesMetadata& m) {
  check(seg.getPatient().setPatientName(m.patient_name.c_str()), "SEG PatientName");
  check(seg.getPatient().setPatientID(m.patient_id.c_str()), "SEG PatientID");
  check(seg.getPatient().setPatientSex(m.patient_sex.c_str()), "SEG PatientSex");
  check(seg.getStudy().setStudyInstanceUID(src.study_uid.c_str()), "SEG StudyInstanceUID");
  check(seg.getStudy().setStudyDate(m.study_date.c_str()), "SEG StudyDate");
  check(seg.getStudy().setStudyTime(m.study_time.c_str()), "SEG StudyTime");
  check(seg.getStudy().setStudyID(m.study_id.c_str()), "SEG StudyID");
  check(seg.getFrameOfReference().setFrameOfReferenceUID(src.frame_of_reference_uid.c_str()),
        "SEG FrameOfReferenceUID");
  check(seg.getSeries().setSeriesNumber(std::to_string(m.series_number + 1000).c_str()),
        "SEG SeriesNumber");
  check(seg.getSeries().setSeriesDescription("Segmentation"), "SEG SeriesDescription");
}

void addSharedGroups(DcmSegmentation& seg, const Geometry& g) {
  FGPixelMeasures measures;
  check(measures.setPixelSpacing(
            (formatDS(g.spacing()[1]) + "\\" + formatDS(g.spacing()[0])).c_str()),
        "SEG PixelSpacing");
  check(measures.setSliceThickness(formatDS(g.spacing()[2]).c_str()), "SEG SliceThickness");
  check(measures.setSpacingBetweenSlices(formatDS(g.spacing()[2]).c_str()),
        "SEG SpacingBetweenSlices");
  check(seg.addForAllFrames(measures), "SEG PixelMeasures");
  const Vec3 r = column(g.direction(), 0);
  const Vec3 c = column(g.direction(), 1);
  FGPlaneOrientationPatient orientation;
  check(orientation.setImageOrientationPatient(formatDS(r[0]).c_str(), formatDS(r[1]).c_str(),
                                               formatDS(r[2]).c_str(), formatDS(c[0]).c_str(),
                                               formatDS(c[1]).c_str(), formatDS(c[2]).c_str()),
        "SEG ImageOrientationPatient");
  check(seg.addForAllFrames(orientation), "SEG PlaneOrientation");
}

void addDimensions(DcmSegmentation& seg) {
  const std::string dimUid = newUid();
  IODMultiframeDimensionModule& dims = seg.getDimensions();
  check(dims.addDimensionIndex(DCM_ReferencedSegmentNumber, dimUid.c_str(),
                               DCM_SegmentIdentificationSequence, "ReferencedSegmentNumber"),
        "SEG dimension ReferencedSegmentNumber");
  check(dims.addDimensionIndex(DCM_ImagePositionPatient, dimUid.c_str(), DCM_PlanePositionSequence,
                               "ImagePositionPatient"),
        "SEG dimension ImagePositionPatient");
}

std::unique_ptr<DcmSegment> makeSegment(const LabelInfo& info, const SegmentCoding& coding) {
  DcmSegment* raw = nullptr;
  CodeSequenceMacro category(coding.category_code.c_str(), "SCT", coding.category_meaning.c_str());
  CodeSequenceMacro type(coding.type_code.c_str(), "SCT", coding.type_meaning.c_str());
  const std::string name = info.name.empty() ? "Segment " + std::to_string(info.id) : info.name;
  check(DcmSegment::create(raw, name.c_str(), category, type, DcmSegTypes::SAT_AUTOMATIC,
                           coding.algorithm_name.c_str()),
        "SEG segment " + name);
  std::unique_ptr<DcmSegment> segment(raw);
  AlgorithmIdentificationMacro& algo = segment->getSegmentationAlgorithmIdentification();
  check(algo.getAlgorithmFamilyCode().set(coding.algorithm_family_code.c_str(), "DCM",
                                          coding.algorithm_family_meaning.c_str()),
        "SEG algorithm family");
  check(algo.setAlgorithmName(coding.algorithm_name.c_str()), "SEG algorithm name");
  check(algo.setAlgorithmVersion("0.1"), "SEG algorithm version");
  double L = 0.0;
  double a = 0.0;
  double b = 0.0;
  IODCIELabUtil::rgb2DicomLab(L, a, b, info.rgb[0] / 255.0, info.rgb[1] / 255.0,
                              info.rgb[2] / 255.0);
  check(segment->setRecommendedDisplayCIELabValue(static_cast<Uint16>(L), static_cast<Uint16>(a),
                                                  static_cast<Uint16>(b)),
        "SEG colour");
  return segment;
}

}  // namespace

SegmentCoding noduleSegmentCoding() {
  SegmentCoding coding;
  coding.type_code = "27925004";  // SCT Nodule
  coding.type_meaning = "Nodule";
  coding.algorithm_name = "idv nodule detection";
  return coding;
}

SeriesMetadata derivedSegMetadata(const std::string& patient_name, const std::string& patient_id) {
  SeriesMetadata meta;
  meta.patient_name = patient_name;
  meta.patient_id = patient_id;
  meta.patient_sex.clear();
  meta.study_date.clear();
  meta.study_time.clear();
  meta.study_id.clear();
  meta.series_number = 0;
  return meta;
}

WrittenSegmentation writeSegmentation(const LabelVolume& labels, const WrittenSeries& src,
                                      const SeriesMetadata& meta, const fs::path& file,
                                      const SegmentCoding& coding) {
  detail::requireDictionary();
  const Geometry& g = labels.geometry();
  if (src.sop_instance_uids.size() != static_cast<std::size_t>(g.size().z)) {
    throw InputError(file.string() + ": the label volume has " + std::to_string(g.size().z) +
                     " slices but the source series " +
                     std::to_string(src.sop_instance_uids.size()));
  }
  IODGeneralEquipmentModule::EquipmentInfo equipment("idv", "idv", "1", "0.1");
  ContentIdentificationMacro content("1", "SEGMENTATION", "idv segmentation", "IDV^SOFTWARE");
  DcmSegmentation* raw = nullptr;
  check(DcmSegmentation::createBinarySegmentation(raw, static_cast<Uint16>(g.size().y),
                                                  static_cast<Uint16>(g.size().x), equipment,
                                                  content),
        file.string() + ": cannot create segmentation");
  std::unique_ptr<DcmSegmentation> seg(raw);
  setIdentity(*seg, src, meta);
  WrittenSegmentation written;
  written.sop_instance_uid = newUid();
  written.series_uid = newUid();
  check(seg->getSOPCommon().setSOPInstanceUID(written.sop_instance_uid.c_str()),
        "SEG SOPInstanceUID");
  check(seg->getSeries().setSeriesInstanceUID(written.series_uid.c_str()), "SEG SeriesInstanceUID");
  addSharedGroups(*seg, g);
  addDimensions(*seg);

  const auto perSlice = static_cast<std::size_t>(g.size().x * g.size().y);
  std::vector<Uint8> mask(perSlice);
  std::size_t frames = 0;
  for (const LabelInfo& info : labels.labels()) {
    if (labels.countVoxels(info.id) == 0) {
      continue;
    }
    Uint16 segmentNumber = 0;
    auto segment = makeSegment(info, coding);
    check(seg->addSegment(segment.get(), segmentNumber), "SEG add segment");
    static_cast<void>(segment.release());  // owned by the segmentation now
    written.segments.emplace_back(info.id, segmentNumber);
    for (std::int64_t k = 0; k < g.size().z; ++k) {
      const auto slice = labels.voxels().slice(k);
      bool any = false;
      for (std::size_t n = 0; n < perSlice; ++n) {
        mask[n] = slice[n] == info.id ? 1 : 0;
        any = any || mask[n] != 0;
      }
      if (!any) {
        continue;
      }
      const Vec3 pos = g.indexToLps(Index3{0, 0, k});
      std::unique_ptr<FGPlanePosPatient> position(FGPlanePosPatient::createMinimal(
          formatDS(pos[0]).c_str(), formatDS(pos[1]).c_str(), formatDS(pos[2]).c_str()));
      FGFrameContent frameContent;
      check(frameContent.setDimensionIndexValues(segmentNumber, 0), "SEG dimension index");
      check(frameContent.setDimensionIndexValues(static_cast<Uint32>(k + 1), 1),
            "SEG dimension index");
      ImageSOPInstanceReferenceMacro* ref = nullptr;
      check(ImageSOPInstanceReferenceMacro::create(
                src.sop_class_uid.c_str(),
                src.sop_instance_uids[static_cast<std::size_t>(k)].c_str(), ref),
            "SEG source reference");
      std::unique_ptr<ImageSOPInstanceReferenceMacro> refOwner(ref);
      OFVector<ImageSOPInstanceReferenceMacro> sources;
      sources.push_back(*ref);
      std::unique_ptr<FGDerivationImage> derivation(
          DcmSegmentation::createDerivationImageFG(sources, "idv label volume"));
      if (!derivation) {
        throw InputError(file.string() + ": cannot create derivation image group");
      }
      OFVector<FGBase*> groups;
      groups.push_back(position.get());
      groups.push_back(&frameContent);
      groups.push_back(derivation.get());
      check(seg->addFrame(mask.data(), segmentNumber, groups), "SEG add frame");
      ++frames;
    }
  }
  if (frames == 0) {
    throw InputError(file.string() + ": the label volume is empty; no segmentation written");
  }

  IODReferences references;
  for (const std::string& sop : src.sop_instance_uids) {
    references.add(new IODImageReference(meta.patient_id.c_str(), src.study_uid.c_str(),
                                         src.series_uid.c_str(), sop.c_str(),
                                         src.sop_class_uid.c_str()));
  }
  seg->getCommonInstanceReference().addReferences(references);

  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
  }
  StagedPath staged(file);
  check(seg->saveFile(staged.temp().c_str(), EXS_LittleEndianExplicit),
        file.string() + ": cannot write segmentation");
  staged.commit();
  return written;
}

}  // namespace idv::dicom
