// What a written DICOM series says about itself beyond the voxels: patient, study, series and
// acquisition attributes. Times are DICOM DA/TM strings; UIDs are generated when left empty.
#pragma once

#include <string>
#include <vector>

namespace idv::dicom {

enum class Modality { CT, MR };

struct SeriesMetadata {
  Modality modality = Modality::CT;
  std::string patient_name = "PHANTOM^IDV";
  std::string patient_id = "IDV-PHANTOM";
  std::string patient_sex = "O";
  std::string patient_position = "HFS";  ///< HFS supine, HFP prone, ...
  std::string study_uid;                 ///< generated when empty
  std::string study_id = "1";
  std::string study_description = "idv synthetic phantom";
  std::string study_date = "20260101";
  std::string study_time = "090000";
  std::string frame_of_reference_uid;  ///< generated when empty
  std::string series_uid;              ///< generated when empty
  int series_number = 1;
  std::string series_description;
  std::string body_part = "CHEST";
  std::string image_laterality;  ///< "B" for both breasts; empty = not written
  std::string manufacturer = "idv";
  std::string model_name = "idv phantom generator";
  std::string acquisition_time = "090000";  ///< TM of the acquisition (per DCE phase)
  int acquisition_number = 1;
  double slice_thickness_mm = 0.0;  ///< 0 = the slice spacing
  double window_center = 40.0;
  double window_width = 400.0;
  // DCE-MRI: temporal position (1-based) and count; 0 = not a temporal series.
  int temporal_position = 0;
  int temporal_positions = 0;
  double trigger_time_ms = -1.0;  ///< < 0 = not written (MR: only for triggered scans)
  // MR sequence attributes.
  double repetition_time_ms = 4.5;
  double echo_time_ms = 1.8;
  double flip_angle_deg = 12.0;
  double field_strength_t = 1.5;
};

/// Fills every empty UID of `m` with a new unique one.
void assignMissingUids(SeriesMetadata& m);

/// A new DICOM UID under DCMTK's root.
std::string newUid();

/// What was written: the UIDs and files of each instance, in slice order (k = 0 first).
struct WrittenSeries {
  std::string study_uid;
  std::string series_uid;
  std::string frame_of_reference_uid;
  std::string sop_class_uid;
  std::vector<std::string> sop_instance_uids;
  std::vector<std::string> files;
};

}  // namespace idv::dicom
