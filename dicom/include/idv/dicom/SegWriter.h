// Writes a LabelVolume as a binary DICOM Segmentation (dcmseg) that references its source
// series: one segment per label, one frame per segment and slice that holds it, each frame
// placed by PlanePositionSequence (LPS mm) and linked to its source slice.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/dicom/SeriesMetadata.h"

namespace idv::dicom {

struct SegmentCoding {
  std::string category_code = "49755003";  ///< SCT Morphologically abnormal structure
  std::string category_meaning = "Morphologically Abnormal Structure";
  std::string type_code = "108369006";  ///< SCT Neoplasm
  std::string type_meaning = "Neoplasm";
  std::string algorithm_name = "idv";
  /// DCM code from CID 7162 (segmentation algorithm families).
  std::string algorithm_family_code = "123106";
  std::string algorithm_family_meaning = "Multi-Scale/Resolution Filtering";
};

/// How idv's detected or reported lung nodules are coded: SCT Nodule, by "idv nodule detection".
SegmentCoding noduleSegmentCoding();

/// The metadata of a SEG derived from a loaded series: its patient's name and ID; what the loader
/// does not keep (sex, study date, time and ID) stays empty rather than invented.
SeriesMetadata derivedSegMetadata(const std::string& patient_name, const std::string& patient_id);

/// What a SEG written holds: its UIDs and the segment number of each label written (labels
/// with no voxel get none).
struct WrittenSegmentation {
  std::string sop_instance_uid;
  std::string series_uid;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> segments;  ///< (label, segment number)
};

/// `labels` must share the grid of the source series. Written atomically (temp + rename).
WrittenSegmentation writeSegmentation(const LabelVolume& labels, const WrittenSeries& source,
                                      const SeriesMetadata& sourceMeta,
                                      const std::filesystem::path& file,
                                      const SegmentCoding& coding = {});

}  // namespace idv::dicom
