// The report of one reading, written to a folder as a whole or not at all: sr.dcm (DICOM SR
// TID 1500, the accepted and added nodules only), seg.dcm (DICOM SEG of those nodules,
// referencing the CT; absent when none is reported), report.html with key images, and the
// suggested Lung-RADS category. Each reported nodule is segmented from its centre the way a
// reader's click is (detection/NoduleMeasurements.h); the SR carries the finding's measurements
// (the reader's axes where edited) and references the nodule's segment.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/core/LabelVolume.h"
#include "idv/core/Progress.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/reading/LungRads.h"
#include "idv/reading/Reading.h"

namespace idv::report {

struct ReportOptions {
  std::filesystem::path resources;  ///< transfer-function presets for the 3D key image
  bool importance_view = true;      ///< render the importance-driven 3D view
  /// The CT's lung mask (detection/LungMask.h labels, on its grid) when the caller has it (the
  /// workstation, after detection); null: segmented here.
  std::shared_ptr<const LabelVolume> lungs;
  /// An automatic pre-read (`idv batch`): the accepted findings are the detection's, not a
  /// reader's. The SR's series says so ("... pre-read, not reviewed") and the HTML opens with it.
  bool pre_read = false;
};

struct ExportedReport {
  std::filesystem::path folder;
  std::filesystem::path sr;
  std::filesystem::path seg;  ///< empty when no nodule is reported
  std::filesystem::path html;
  std::vector<reading::ReportedFinding> reported;
  std::vector<reading::ReportedFinding> uncertain;
  std::vector<double> segmented_volume_mm3;  ///< per reported nodule, of its SEG segment
  reading::LungRadsSuggestion lung_rads;
};

/// Throws InputError when the reading is of another series or names unknown findings, when the
/// series is not a CT with its source files, or when the folder cannot be written or already
/// holds files (nothing is overwritten); a failed export leaves no folder behind.
ExportedReport exportReport(const dicom::LoadedSeries& ct, const std::vector<Finding>& findings,
                            const reading::Reading& reading, const std::filesystem::path& folder,
                            const ReportOptions& options, ProgressDelegate* progress = nullptr);
/// The same for a series whose voxels live apart (the workstation's dataset): `ct` gives the
/// identity and source files, `volume` (HU, on the series' grid) the voxels.
ExportedReport exportReport(const dicom::LoadedSeries& ct, const CtVolume& volume,
                            const std::vector<Finding>& findings, const reading::Reading& reading,
                            const std::filesystem::path& folder, const ReportOptions& options,
                            ProgressDelegate* progress = nullptr);

}  // namespace idv::report
