#include "idv/dicom/MeasurementReport.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmsr/cmr/cid5000.h>
#include <dcmtk/dcmsr/cmr/tid1500.h>
#include <dcmtk/dcmsr/codes/dcm.h>
#include <dcmtk/dcmsr/dsrdoc.h>

#include "DcmtkSupport.h"
#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"

namespace idv::dicom {

namespace fs = std::filesystem;
using detail::check;

namespace {

// Codes. SCT for the finding and its site; the nodule's composition has no code in the standard
// context groups, so it is a private scheme (99IDV), named in the Coding Scheme Identification.
const DSRCodedEntryValue kNodule("27925004", "SCT", "Nodule");
const DSRCodedEntryValue kLung("39607008", "SCT", "Lung");
const DSRCodedEntryValue kVolume("118565006", "SCT", "Volume");
const DSRCodedEntryValue kProbability("122157", "DCM", "Probability");
const DSRCodedEntryValue kComposition("composition", "99IDV", "Nodule composition");
constexpr const char* kPrivateScheme = "99IDV";

DSRCodedEntryValue compositionCode(FindingType t) {
  switch (t) {
    case FindingType::Solid:
      return {"solid", kPrivateScheme, "Solid"};
    case FindingType::PartSolid:
      return {"part-solid", kPrivateScheme, "Part-solid"};
    case FindingType::GroundGlass:
      return {"ground-glass", kPrivateScheme, "Ground-glass"};
    default:
      return {"unknown", kPrivateScheme, "Unknown"};
  }
}

FindingType compositionType(const OFString& code) {
  if (code == "solid") {
    return FindingType::Solid;
  }
  if (code == "part-solid") {
    return FindingType::PartSolid;
  }
  if (code == "ground-glass") {
    return FindingType::GroundGlass;
  }
  return FindingType::Unknown;
}

std::string decimal(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void requireFinite(const SrNodule& n, const fs::path& file) {
  for (const double v : {n.long_axis_mm, n.short_axis_mm, n.volume_mm3}) {
    if (!std::isfinite(v) || v < 0.0) {
      throw InputError(file.string() + ": nodule " + n.tracking_id +
                       ": measurements must be finite and not negative");
    }
  }
}

void addGroup(TID1500_MeasurementReport& report, const SrNodule& n, const SrReferences& refs,
              const fs::path& file) {
  const std::string what = file.string() + ": nodule " + n.tracking_id;
  check(report.addVolumetricROIMeasurements(), what);
  auto& m = report.getVolumetricROIMeasurements();
  check(m.setTrackingIdentifier(n.tracking_id.c_str()), what + ": tracking identifier");
  const std::string uid = n.tracking_uid.empty() ? newUid() : n.tracking_uid;
  check(m.setTrackingUniqueIdentifier(uid.c_str()), what + ": tracking UID");
  if (!refs.seg_sop_instance_uid.empty() && n.segment > 0) {
    DSRImageReferenceValue segment(UID_SegmentationStorage, refs.seg_sop_instance_uid.c_str());
    segment.getSegmentList().addItem(n.segment);
    check(m.setReferencedSegment(segment), what + ": referenced segment");
  }
  check(m.setSourceSeriesForSegmentation(refs.ct.series_uid.c_str()), what + ": source series");
  check(m.setFinding(kNodule), what + ": finding");
  const CID244e_Laterality laterality = n.side == BodySide::Left    ? CID244e_Laterality::Left
                                        : n.side == BodySide::Right ? CID244e_Laterality::Right
                                                                    : CID244e_Laterality();
  check(m.addFindingSite(kLung, laterality), what + ": finding site");
  using Value = CMR_TID1411_in_TID1500::MeasurementValue;
  if (n.long_axis_mm > 0.0) {
    check(m.addMeasurement(CMR_CID7469::LongAxis,
                           Value(decimal(n.long_axis_mm, 1).c_str(), CMR_CID7181::Millimeter)),
          what + ": long axis");
    check(m.addMeasurement(CMR_CID7469::ShortAxis,
                           Value(decimal(n.short_axis_mm, 1).c_str(), CMR_CID7181::Millimeter)),
          what + ": short axis");
  }
  if (n.volume_mm3 > 0.0) {
    check(m.addMeasurement(CID7469_GenericIntensityAndSizeMeasurements(kVolume),
                           Value(decimal(n.volume_mm3, 0).c_str(), CMR_CID7181::CubicMillimeter)),
          what + ": volume");
  }
  if (n.probability >= 0.0) {
    check(m.addMeasurement(CID7469_GenericIntensityAndSizeMeasurements(kProbability),
                           Value(decimal(n.probability, 3).c_str(), CMR_CID7181::NoUnits)),
          what + ": probability");
  }
  check(m.addQualitativeEvaluation(kComposition, compositionCode(n.type)), what + ": type");
}

}  // namespace

WrittenReport writeMeasurementReport(const fs::path& file, const SrReferences& refs,
                                     const std::vector<SrNodule>& nodules) {
  detail::requireDictionary();
  for (const SrNodule& n : nodules) {
    requireFinite(n, file);
  }
  DcmFileFormat ct;
  if (ct.loadFile(refs.ct_file.c_str()).bad()) {
    throw InputError(refs.ct_file.string() + ": cannot read the CT image the report refers to");
  }
  TID1500_MeasurementReport report(CMR_CID7021::ImagingMeasurementReport);
  check(report.setLanguage(CID5000_Languages::English), file.string() + ": language");
  check(report.getObservationContext().addDeviceObserver(newUid().c_str(), refs.observer.c_str(),
                                                         "idv", "idv"),
        file.string() + ": observer");
  check(report.addProcedureReported(CMR_CID100::CTUnspecifiedBodyRegion),
        file.string() + ": procedure");
  check(report.getImageLibrary().createNewImageLibrary(), file.string() + ": image library");
  for (const SrNodule& n : nodules) {
    addGroup(report, n, refs, file);
  }
  if (nodules.empty()) {
    // The scan was read and no nodule is reported: said as a qualitative evaluation of the
    // whole report (TID 1500 row 14), which also makes the report valid without a group.
    check(report.addQualitativeEvaluation(CODE_DCM_Finding, "No lung nodule reported"),
          file.string() + ": no-nodule statement");
  }
  if (!report.isValid()) {
    throw InputError(file.string() + ": the measurement report is incomplete (DCMTK TID 1500)");
  }
  DSRDocument doc;
  check(doc.setTreeFromRootTemplate(report, OFTrue), file.string() + ": document tree");
  check(doc.getCodingSchemeIdentification().addItem(kPrivateScheme),
        file.string() + ": coding scheme");
  check(doc.getCodingSchemeIdentification().setCodingSchemeName(
            "idv nodule composition (solid, part-solid, ground-glass)"),
        file.string() + ": coding scheme");
  check(doc.getCodingSchemeIdentification().setCodingSchemeResponsibleOrganization("idv"),
        file.string() + ": coding scheme");
  WrittenReport out;
  out.series_uid = newUid();
  out.sop_instance_uid = newUid();
  check(doc.setManufacturer("idv"), file.string());
  check(doc.setInstanceNumber("1"), file.string());
  doc.completeDocument();
  for (std::size_t k = 0; k < refs.ct.sop_instance_uids.size(); ++k) {
    check(doc.getCurrentRequestedProcedureEvidence().addItem(
              refs.ct.study_uid.c_str(), refs.ct.series_uid.c_str(), refs.ct.sop_class_uid.c_str(),
              refs.ct.sop_instance_uids[k].c_str()),
          file.string() + ": evidence");
  }
  if (!refs.seg_sop_instance_uid.empty()) {
    check(doc.getCurrentRequestedProcedureEvidence().addItem(
              refs.ct.study_uid.c_str(), refs.seg_series_uid.c_str(), UID_SegmentationStorage,
              refs.seg_sop_instance_uid.c_str()),
          file.string() + ": evidence");
  }
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  // Patient and study from the CT (the document takes them from there), then the SR's own
  // series and instance.
  check(doc.createNewSeriesInStudy(refs.ct.study_uid.c_str()), file.string() + ": study");
  // The new series starts blank: its description and number after it (set before, DCMTK drops
  // them with the old series and the SR went without SeriesDescription).
  check(doc.setSeriesDescription(refs.series_description.c_str()), file.string());
  check(doc.setSeriesNumber("1001"), file.string());
  check(doc.write(*ds), file.string() + ": cannot encode the report");
  // What files the report with its CT, nothing more: as the SEG, no birth date, no physicians,
  // no institution (type 2 attributes the IOD requires stay present and empty).
  for (const DcmTagKey& tag : {DCM_PatientName, DCM_PatientID, DCM_PatientSex, DCM_StudyDate,
                               DCM_StudyTime, DCM_StudyID, DCM_AccessionNumber}) {
    ct.getDataset()->findAndInsertCopyOfElement(tag, ds);
  }
  for (const DcmTagKey& tag : {DCM_PatientBirthDate, DCM_ReferringPhysicianName}) {
    detail::putString(*ds, tag, "");
  }
  detail::putString(*ds, DCM_SeriesInstanceUID, out.series_uid);
  detail::putString(*ds, DCM_SOPInstanceUID, out.sop_instance_uid);
  ff.getMetaInfo()->clear();
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
  }
  StagedPath staged(file);
  check(ff.saveFile(staged.temp().c_str(), EXS_LittleEndianExplicit),
        file.string() + ": cannot write the report");
  staged.commit();
  return out;
}

ReadReport readMeasurementReport(const fs::path& file) {
  detail::requireDictionary();
  DcmFileFormat ff;
  if (ff.loadFile(file.c_str()).bad()) {
    throw InputError(file.string() + ": cannot read the file as DICOM");
  }
  DSRDocument doc;
  if (doc.read(*ff.getDataset()).bad()) {
    throw InputError(file.string() + ": not a DICOM structured report");
  }
  DSRDocumentTree& tree = doc.getTree();
  if (tree.gotoRoot() == 0 ||
      !(tree.getCurrentContentItem().getConceptName() == CODE_DCM_ImagingMeasurementReport)) {
    throw InputError(file.string() + ": not an Imaging Measurement Report (TID 1500)");
  }
  ReadReport out;
  OFString s;
  out.patient_id = doc.getPatientID(s).good() ? s.c_str() : "";
  out.study_uid = doc.getStudyInstanceUID(s).good() ? s.c_str() : "";
  out.sop_instance_uid = doc.getSOPInstanceUID(s).good() ? s.c_str() : "";
  SrNodule* current = nullptr;
  bool noNodule = false;
  do {
    DSRContentItem& item = tree.getCurrentContentItem();
    const DSRCodedEntryValue& name = item.getConceptName();
    if (item.getValueType() == DSRTypes::VT_Container && name == CODE_DCM_MeasurementGroup) {
      out.nodules.emplace_back();
      current = &out.nodules.back();
      continue;
    }
    if (current == nullptr && item.getValueType() != DSRTypes::VT_Text) {
      continue;
    }
    switch (item.getValueType()) {
      case DSRTypes::VT_Text:
        if (current == nullptr) {
          noNodule = noNodule || name == CODE_DCM_Finding;
        } else if (name == CODE_DCM_TrackingIdentifier) {
          current->tracking_id = item.getStringValue().c_str();
        }
        break;
      case DSRTypes::VT_UIDRef:
        if (name == CODE_DCM_TrackingUniqueIdentifier) {
          current->tracking_uid = item.getStringValue().c_str();
        } else if (name == CODE_DCM_SourceSeriesForSegmentation && out.source_series_uid.empty()) {
          out.source_series_uid = item.getStringValue().c_str();
        }
        break;
      case DSRTypes::VT_Image: {
        const DSRImageReferenceValue* ref = item.getImageReferencePtr();
        if (ref != nullptr && ref->getSOPClassUID() == UID_SegmentationStorage) {
          if (out.seg_sop_instance_uid.empty()) {
            out.seg_sop_instance_uid = ref->getSOPInstanceUID().c_str();
          }
          Uint16 segment = 0;
          if (ref->getSegmentList().getItem(1, segment).good()) {
            current->segment = segment;
          }
        }
        break;
      }
      case DSRTypes::VT_Code:
        if (name == kComposition) {
          current->type = compositionType(item.getCodeValue().getCodeValue());
        } else if (item.getConceptName().getCodeValue() == "272741003") {  // Laterality
          const OFString& v = item.getCodeValue().getCodeValue();
          current->side = v == "7771000"    ? BodySide::Left
                          : v == "24028007" ? BodySide::Right
                                            : current->side;
        }
        break;
      case DSRTypes::VT_Num: {
        const DSRNumericMeasurementValue* num = item.getNumericValuePtr();
        if (num == nullptr) {
          break;
        }
        const double v = std::atof(num->getNumericValue().c_str());
        if (name == DSRCodedEntryValue(CMR_CID7469(CMR_CID7469::LongAxis))) {
          current->long_axis_mm = v;
        } else if (name == DSRCodedEntryValue(CMR_CID7469(CMR_CID7469::ShortAxis))) {
          current->short_axis_mm = v;
        } else if (name == kVolume) {
          current->volume_mm3 = v;
        } else if (name == kProbability) {
          current->probability = v;
        }
        break;
      }
      default:
        break;
    }
  } while (tree.iterate() > 0);
  out.no_nodule_statement = noNodule;
  return out;
}

}  // namespace idv::dicom
