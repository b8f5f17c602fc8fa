#include "idv/phantoms/PhantomWriter.h"

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"
#include "idv/dicom/SegWriter.h"
#include "idv/dicom/SeriesWriter.h"

namespace idv::phantoms {

namespace fs = std::filesystem;

namespace {

void requireWritableTarget(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    throw InputError(dir.string() + ": exists and is not empty; choose a new output folder");
  }
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) {
    throw InputError(parent.string() + ": cannot create folder: " + ec.message());
  }
}

void writeTruth(const PhantomTruth& truth, const std::vector<dicom::WrittenSeries>& series,
                const fs::path& file) {
  nlohmann::json j = truth.toJson();
  j["series_uids"] = nlohmann::json::array();
  for (const auto& s : series) {
    j["series_uids"].push_back(s.series_uid);
  }
  std::ofstream os(file);
  os << j.dump(2) << "\n";
  if (!os) {
    throw InputError(file.string() + ": cannot write");
  }
}

/// SEG coding of phantom ground truth (made by a program from the analytic model).
dicom::SegmentCoding truthCoding() {
  dicom::SegmentCoding coding;
  coding.algorithm_name = "idv phantom ground truth";
  coding.algorithm_family_code = "123101";
  coding.algorithm_family_meaning = "Neighborhood Analysis";
  return coding;
}

/// TM string hhmmss.ffffff for `seconds` after 09:00:00.
std::string timeOfDay(double seconds) {
  const double t = 9.0 * 3600.0 + seconds;
  const int h = static_cast<int>(t / 3600.0);
  const int m = static_cast<int>((t - h * 3600.0) / 60.0);
  const double s = t - h * 3600.0 - m * 60.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d%02d%09.6f", h, m, s);
  return buf;
}

}  // namespace

WrittenPhantom writeThorax(const ThoraxPhantom& p, const fs::path& dir) {
  requireWritableTarget(dir);
  StagedPath staged(dir);
  fs::create_directories(staged.temp());
  dicom::SeriesMetadata meta;
  meta.modality = dicom::Modality::CT;
  meta.patient_name = "PHANTOM^THORAX";
  meta.patient_id = "IDV-THORAX-" + std::to_string(p.truth.seed);
  meta.series_description = "idv thorax phantom";
  meta.body_part = "CHEST";
  meta.window_center = -600.0;
  meta.window_width = 1500.0;
  meta.slice_thickness_mm =
      p.truth.effects.slice_thickness ? p.truth.effects.slice_thickness_mm : 0.0;
  dicom::assignMissingUids(meta);

  WrittenPhantom out;
  out.dir = dir;
  dicom::WrittenSeries ct = dicom::writeCtSeries(p.hu, meta, staged.temp() / "CT");
  fs::create_directories(staged.temp() / "SEG");
  if (!p.truth.lesions.empty()) {
    dicom::SegmentCoding coding = truthCoding();
    coding.type_code = "27925004";
    coding.type_meaning = "Nodule";
    dicom::writeSegmentation(p.nodules, ct, meta, staged.temp() / "SEG" / "nodules.dcm", coding);
    out.seg = dir / "SEG" / "nodules.dcm";
  }
  out.series.push_back(ct);
  writeTruth(p.truth, out.series, staged.temp() / "truth.json");
  staged.commit();
  // Report final paths.
  for (auto& f : out.series.front().files) {
    f = (dir / fs::relative(f, staged.temp())).string();
  }
  out.truth = dir / "truth.json";
  return out;
}

WrittenPhantom writeBreastDce(const BreastPhantom& p, const fs::path& dir) {
  requireWritableTarget(dir);
  StagedPath staged(dir);
  fs::create_directories(staged.temp() / "MR");
  dicom::SeriesMetadata base;
  base.modality = dicom::Modality::MR;
  base.patient_name = "PHANTOM^BREAST";
  base.patient_id = "IDV-BREAST-" + std::to_string(p.truth.seed);
  base.patient_sex = "F";
  base.patient_position = "HFP";
  base.body_part = "BREAST";
  base.image_laterality = "B";
  base.window_center = 450.0;
  base.window_width = 900.0;
  base.slice_thickness_mm =
      p.truth.effects.slice_thickness ? p.truth.effects.slice_thickness_mm : 0.0;
  dicom::assignMissingUids(base);

  WrittenPhantom out;
  out.dir = dir;
  const std::size_t phases = p.dce.phaseCount();
  for (std::size_t n = 0; n < phases; ++n) {
    dicom::SeriesMetadata meta = base;
    meta.series_uid.clear();
    dicom::assignMissingUids(meta);
    meta.series_number = static_cast<int>(n + 1);
    meta.series_description = "idv breast DCE phase " + std::to_string(n + 1);
    meta.temporal_position = static_cast<int>(n + 1);
    meta.temporal_positions = static_cast<int>(phases);
    meta.acquisition_number = static_cast<int>(n + 1);
    meta.acquisition_time = timeOfDay(p.dce.phase(n).time_s);
    out.series.push_back(dicom::writeMrSeries(
        p.dce.phase(n).volume, meta, staged.temp() / "MR" / ("phase-" + std::to_string(n + 1))));
  }
  fs::create_directories(staged.temp() / "SEG");
  if (!p.truth.lesions.empty()) {
    const dicom::SegmentCoding coding = truthCoding();
    dicom::SeriesMetadata first = base;
    first.series_uid = out.series.front().series_uid;
    dicom::writeSegmentation(p.tumours, out.series.front(), first,
                             staged.temp() / "SEG" / "tumours.dcm", coding);
    out.seg = dir / "SEG" / "tumours.dcm";
  }
  writeTruth(p.truth, out.series, staged.temp() / "truth.json");
  staged.commit();
  for (auto& s : out.series) {
    for (auto& f : s.files) {
      f = (dir / fs::relative(f, staged.temp())).string();
    }
  }
  out.truth = dir / "truth.json";
  return out;
}

}  // namespace idv::phantoms
