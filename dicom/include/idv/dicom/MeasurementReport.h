// DICOM SR Imaging Measurement Report (TID 1500) for lung nodules, built with DCMTK's dcmsr
// TID 1500 classes: one measurement group (TID 1411) per nodule with its tracking identifier and
// UID, finding (Nodule), finding site (lung, laterality), long axis and short axis (mm, UCUM),
// volume (mm3), the detection probability (no units) and the nodule type (a qualitative
// evaluation), referencing the CT series and the nodule's segment of a DICOM SEG. Patient name,
// ID and sex and the study's UID, date, time, ID and accession number come from a CT file of the
// series; nothing else identifying (birth date, physicians, institution) enters the report.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/dicom/SeriesMetadata.h"

namespace idv::dicom {

struct SrNodule {
  std::string tracking_id;   ///< e.g. "F01"
  std::string tracking_uid;  ///< generated when empty
  FindingType type = FindingType::Unknown;
  BodySide side = BodySide::Unknown;
  double long_axis_mm = 0.0;
  double short_axis_mm = 0.0;
  double volume_mm3 = 0.0;
  double probability = -1.0;  ///< < 0: not written (a nodule the reader added)
  std::uint16_t segment = 0;  ///< its segment number in the SEG; 0: none
};

struct SrReferences {
  std::filesystem::path ct_file;     ///< one image of the CT series: patient and study
  WrittenSeries ct;                  ///< the CT series' UIDs (evidence, source series)
  std::string seg_sop_instance_uid;  ///< empty: no SEG referenced
  std::string seg_series_uid;
  std::string observer = "idv nodule detection";
  std::string series_description = "idv lung nodule measurements";
};

struct WrittenReport {
  std::string sop_instance_uid;
  std::string series_uid;
};

/// Written atomically. An empty nodule list gives a report with no measurement group (the
/// scan was read and no nodule reported). Throws InputError naming the file and the problem.
WrittenReport writeMeasurementReport(const std::filesystem::path& file, const SrReferences& refs,
                                     const std::vector<SrNodule>& nodules);

struct ReadReport {
  std::string patient_id;
  std::string study_uid;
  std::string sop_instance_uid;
  std::string source_series_uid;     ///< of the first measurement group
  std::string seg_sop_instance_uid;  ///< of the first measurement group
  std::vector<SrNodule> nodules;
  bool no_nodule_statement = false;  ///< "No lung nodule reported" (an empty report)
};

/// Reads a report this writer wrote (and TID 1500 reports of the same shape). Throws
/// InputError naming the file when it is not an SR or not a TID 1500 measurement report.
ReadReport readMeasurementReport(const std::filesystem::path& file);

}  // namespace idv::dicom
