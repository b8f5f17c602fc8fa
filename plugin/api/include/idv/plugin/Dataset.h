// What the workstation has open, as plain data shared with every plugin: the volume phases on
// one grid (CT: HU; MR: scanner units), their acquisition times, an optional mask (a tumour
// SEG or a phantom's ground truth) and a title for display. Patient name and ID live only in
// `source` (what a report written back to PACS must carry); views, logs and default file names
// take the title, which carries none.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv::plugin {

struct Dataset {
  std::string title;       ///< e.g. "CT thorax phantom 256x256x80" (no PHI)
  std::string modality;    ///< CT | MR
  std::string series_uid;  ///< SeriesInstanceUID of a DICOM series (the reading file's key); empty
                           ///< for data with none (phantoms made in memory)
  std::vector<std::shared_ptr<const CtVolume>> phases;  ///< >= 1, one grid
  std::vector<double> phase_times_s;                    ///< one per phase (3D: {0})
  std::shared_ptr<const LabelVolume> mask;              ///< optional, same grid
  std::string mask_name;                                ///< e.g. "tumour"
  std::vector<std::string> warnings;                    ///< from loading, for the status bar
  /// The DICOM series it was loaded from -- identity, patient, source files and SOP instance
  /// UIDs, its voxels moved into `phases` -- for exports that reference it (SR, SEG); null for
  /// data made in memory (phantoms).
  std::shared_ptr<const dicom::LoadedSeries> source;

  [[nodiscard]] const Geometry& geometry() const { return phases.front()->geometry(); }
  [[nodiscard]] bool isDce() const { return phases.size() > 1; }
};

}  // namespace idv::plugin
