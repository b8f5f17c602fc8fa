#include "idv/report/ReportExport.h"

#include <fstream>
#include <limits>

#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"
#include "idv/detection/LungMask.h"
#include "idv/detection/NoduleMeasurements.h"
#include "idv/dicom/MeasurementReport.h"
#include "idv/dicom/SegWriter.h"
#include "idv/report/HtmlReport.h"
#include "idv/report/KeyImages.h"

namespace idv::report {

namespace fs = std::filesystem;

namespace {

void checkIsCt(const dicom::LoadedSeries& ct) {
  if (ct.modality != "CT") {
    throw InputError("a lung nodule report needs a CT series (this is " +
                     (ct.modality.empty() ? std::string("not one") : ct.modality) + ")");
  }
}

}  // namespace

ExportedReport exportReport(const dicom::LoadedSeries& ct, const std::vector<Finding>& findings,
                            const reading::Reading& reading, const fs::path& folder,
                            const ReportOptions& options, ProgressDelegate* progress) {
  checkIsCt(ct);
  if (ct.int16_phases.size() != 1) {
    throw InputError("a lung nodule report needs a CT series of one phase (this has " +
                     std::to_string(ct.int16_phases.size()) + ")");
  }
  return exportReport(ct, ct.int16_phases.front(), findings, reading, folder, options, progress);
}

ExportedReport exportReport(const dicom::LoadedSeries& ct, const CtVolume& volume,
                            const std::vector<Finding>& findings, const reading::Reading& reading,
                            const fs::path& folder, const ReportOptions& options,
                            ProgressDelegate* progress) {
  checkIsCt(ct);
  if (ct.source_files.empty() || ct.sop_instance_uids.size() != ct.source_files.size()) {
    throw InputError("the series has no DICOM source files to reference");
  }
  const Size3& grid = volume.geometry().size();
  const Size3& series = ct.geometry.size();
  if (grid.x != series.x || grid.y != series.y || grid.z != series.z) {
    throw InputError("the volume is not on its series' grid");
  }
  reading.checkAgainst(ct.series_uid, findings);
  ProgressScope scope(progress, "Writing the report");
  ExportedReport out;
  out.folder = folder;
  out.reported = reading::reportedFindings(findings, reading);
  out.uncertain = reading::uncertainFindings(findings, reading);
  std::vector<Finding> nodules;
  for (const auto& r : out.reported) {
    nodules.push_back(r.finding);
  }
  out.lung_rads = reading::suggestLungRads(nodules);

  // The reported nodules' segmentations: label n + 1 for reported nodule n.
  LabelVolume regions(volume.geometry());
  if (!nodules.empty()) {
    std::shared_ptr<const LabelVolume> mask = options.lungs;
    if (!mask || !mask->geometry().sameGrid(volume.geometry())) {
      mask = std::make_shared<const LabelVolume>(detection::segmentLungs(volume).labels);
    }
    const LabelVolume& lungs = *mask;
    scope.update(0.3);
    auto& voxels = regions.voxels();
    for (std::size_t n = 0; n < nodules.size(); ++n) {
      const auto label = static_cast<std::uint16_t>(n + 1);
      regions.setLabel({label, nodules[n].id, {230, 40, 40}});
      // Grown from the centre as detection grew it, no further than the nodule's own size.
      const double bound = nodules[n].long_axis.length_mm > 0.0
                               ? 0.75 * nodules[n].long_axis.length_mm + 2.0
                               : std::numeric_limits<double>::infinity();
      const detection::CandidateFeatures region =
          detection::segmentNoduleAt(volume, lungs, nodules[n].center_lps, bound);
      // Measured as detection measures: a part-solid nodule's ground-glass rim included.
      const detection::NoduleMeasurements measured =
          detection::measureNodule(volume, lungs, region);
      std::size_t count = 0;
      for (const std::int64_t v : measured.voxels) {
        std::uint16_t& l = voxels.data()[v];
        if (l == 0) {
          l = label;
          ++count;
        }
      }
      if (count == 0) {
        // Outside the lung mask (a reader's click on the wall): the voxel under the centre,
        // so the SEG still marks where the nodule is.
        Index3 c;
        if (volume.geometry().nearestVoxel(volume.geometry().lpsToIndex(nodules[n].center_lps),
                                           c)) {
          voxels.at(c) = label;
          count = 1;
        }
      }
      out.segmented_volume_mm3.push_back(static_cast<double>(count) *
                                         volume.geometry().voxelVolumeMm3());
    }
  }
  scope.update(0.5);

  std::error_code ec;
  if (folder.has_parent_path()) {
    fs::create_directories(folder.parent_path(), ec);
    if (ec) {
      throw InputError(folder.parent_path().string() +
                       ": cannot create the folder: " + ec.message());
    }
  }
  StagedPath staged(folder);
  fs::create_directories(staged.temp(), ec);
  if (ec) {
    throw InputError(folder.string() + ": cannot write the report here: " + ec.message());
  }
  const fs::path dir = staged.temp();

  dicom::SrReferences refs;
  if (options.pre_read) {
    refs.series_description = "idv lung nodule pre-read, not reviewed";
  }
  refs.ct_file = ct.source_files.front();
  refs.ct = ct.reference();
  std::vector<dicom::SrNodule> sr;
  if (!nodules.empty()) {
    const dicom::WrittenSegmentation seg = dicom::writeSegmentation(
        regions, refs.ct, dicom::derivedSegMetadata(ct.patient_name, ct.patient_id),
        dir / "seg.dcm", dicom::noduleSegmentCoding());
    refs.seg_sop_instance_uid = seg.sop_instance_uid;
    refs.seg_series_uid = seg.series_uid;
    for (std::size_t n = 0; n < nodules.size(); ++n) {
      const Finding& f = nodules[n];
      dicom::SrNodule s;
      s.tracking_id = f.id;
      s.type = f.type;
      s.side = f.side != BodySide::Unknown ? f.side : sideOf(f.center_lps);
      s.long_axis_mm = f.long_axis.length_mm;
      s.short_axis_mm = f.short_axis.length_mm;
      s.volume_mm3 = f.volume_mm3 > 0.0 ? f.volume_mm3 : out.segmented_volume_mm3[n];
      s.probability = out.reported[n].added_by_reader ? -1.0 : f.probability;
      for (const auto& [label, segment] : seg.segments) {
        if (label == n + 1) {
          s.segment = segment;
        }
      }
      sr.push_back(s);
    }
  }
  dicom::writeMeasurementReport(dir / "sr.dcm", refs, sr);
  scope.update(0.65);

  HtmlReportContent page;
  page.patient_id = ct.patient_id;
  page.patient_name = ct.patient_name;
  page.series_uid = ct.series_uid;
  page.series_description = ct.description;
  page.reported = out.reported;
  page.uncertain = out.uncertain;
  page.lung_rads = out.lung_rads;
  page.pre_read = options.pre_read;
  for (const Finding& f : nodules) {
    const std::string name = "nodule-" + f.id + "-axial.png";
    writeAxialKeyImage(volume, regions, f, dir / name);
    page.key_images.push_back(name);
  }
  if (options.importance_view) {
    writeImportanceView(volume, regions, nodules, options.resources, dir / "view-3d.png");
    page.view_image = "view-3d.png";
  }
  scope.update(0.95);
  {
    std::ofstream html(dir / "report.html");
    html << htmlReport(page);
    if (!html) {
      throw InputError(folder.string() + ": cannot write report.html");
    }
  }
  staged.commit();
  out.sr = folder / "sr.dcm";
  out.seg = nodules.empty() ? fs::path() : folder / "seg.dcm";
  out.html = folder / "report.html";
  return out;
}

}  // namespace idv::report
