#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "CtInput.h"
#include "NumberList.h"
#include "SceneResolver.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/core/FindingsJson.h"
#include "idv/core/ItkImageIo.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/dicom/SegWriter.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv::cli {

namespace fs = std::filesystem;

namespace {

struct DetectArgs {
  std::string path;
  std::string series;
  std::string out;
  std::string prob;
  std::string seg;
  std::string lungs;
  std::string model;
  std::string scales;
  double search_slice_mm = detection::DetectionOptions{}.working_slice_mm;
  bool native_scales = false;
  bool timings = false;
};

void runDetect(const DetectArgs& a) {
  if (!a.prob.empty() && !isVolumeFile(a.prob)) {
    throw InputError(a.prob +
                     ": unknown format for --prob (use .nrrd, .nii, .nii.gz, .mha or .mhd)");
  }
  if (!a.lungs.empty() && !isVolumeFile(a.lungs)) {
    throw InputError(a.lungs +
                     ": unknown format for --lungs (use .nrrd, .nii, .nii.gz, .mha or .mhd)");
  }
  detection::DetectionOptions o;
  o.model =
      detection::NoduleModel::readFile(a.model.empty() ? noduleModelFile() : fs::path(a.model));
  if (!a.scales.empty()) {
    o.scales.sigmas_mm = parseNumberList(a.scales, "--scales (sigmas in mm, e.g. 1,1.5,2.5,4)");
  }
  if (a.native_scales) {
    o.scales.min_level_sigma_vox = 0.0;
  }
  if (!std::isfinite(a.search_slice_mm) || a.search_slice_mm < 0.0) {
    throw InputError("--search-slices must be 0 (the native slices) or a thickness in mm");
  }
  o.working_slice_mm = a.search_slice_mm;
  o.probability_volume = !a.prob.empty();

  TerminalProgress progress;
  CtVolume ct;
  std::optional<dicom::LoadedSeries> series;
  if (isVolumeFile(a.path)) {
    if (!a.seg.empty()) {
      throw InputError("--seg needs a DICOM series to reference; " + a.path + " is a volume file");
    }
    const FloatVolume v = readVolumeFile(a.path);
    ct = CtVolume(v.geometry());
    for (std::size_t n = 0; n < v.voxelCount(); ++n) {
      const float x = v.data()[n];
      ct.data()[n] = static_cast<std::int16_t>(
          std::isfinite(x) ? std::clamp(std::lround(x), -1024L, 3071L) : -1024L);
    }
  } else {
    series = dicom::loadPath(a.path, a.series, {}, &progress);
    for (const auto& w : series->warnings) {
      std::cerr << "warning: " << w << "\n";
    }
    requireCtInHu(*series, a.path);
    ct = std::move(series->int16_phases.front());
  }

  const detection::DetectionResult r = detection::detectNodules(ct, o, &progress);
  for (const auto& w : r.warnings) {
    std::cerr << "warning: " << w << "\n";
  }
  writeFindingsFile(a.out, series ? series->series_uid : std::string(), r.findings, r.warnings);
  std::cout << "wrote " << a.out << ": " << r.findings.size() << " findings ("
            << r.candidates.size() << " candidates)\n";
  if (!a.prob.empty()) {
    writeVolumeFile(r.probability, a.prob);
    std::cout << "wrote " << a.prob << ": nodule probability in [0, 1]\n";
  }
  if (!a.lungs.empty()) {
    writeVolumeFile(r.lungs.labels.voxels(), a.lungs);
    std::cout << "wrote " << a.lungs << ": lung mask (1 right, 2 left)\n";
  }
  if (!a.seg.empty()) {
    if (r.findings.empty()) {
      std::cout << "no findings: " << a.seg << " not written (a SEG needs at least one segment)\n";
    } else {
      // The SEG belongs to the source's patient and study.
      dicom::writeSegmentation(r.regions, series->reference(),
                               dicom::derivedSegMetadata(series->patient_name, series->patient_id),
                               a.seg, dicom::noduleSegmentCoding());
      std::cout << "wrote " << a.seg << ": DICOM SEG, one segment per finding, referencing series "
                << series->series_uid << "\n";
    }
  }
  for (const auto& f : r.findings) {
    std::printf(
        "  %s  p=%.2f  %5.1f x %4.1f mm (mean %4.1f)  %6.0f mm3  %-12s %-14s %-5s  "
        "(%.1f, %.1f, %.1f) mm LPS\n",
        f.id.c_str(), f.probability, f.long_axis.length_mm, f.short_axis.length_mm,
        0.5 * (f.long_axis.length_mm + f.short_axis.length_mm), f.volume_mm3,
        std::string(toString(f.type)).c_str(), std::string(toString(f.attachment)).c_str(),
        std::string(toString(f.side)).c_str(), f.center_lps[0], f.center_lps[1], f.center_lps[2]);
  }
  double total = 0.0;
  for (const auto& s : r.stages) {
    total += s.ms;
  }
  std::printf(
      "detection: %.1f s (lung mask %.1f s), %zu scales, searched on %lld slices of %.2f mm\n",
      total / 1000.0, r.stages.front().ms / 1000.0, r.sigmas_mm.size(),
      static_cast<long long>(r.search_grid.size().z), r.search_grid.spacing()[2]);
  if (a.timings) {
    for (const auto& s : r.stages) {
      std::printf("  %-24s %8.0f ms\n", s.name.c_str(), s.ms);
    }
  }
}

}  // namespace

void addDetectCommand(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd =
      app.add_subcommand("detect", "Detect lung nodules in a chest CT and report the findings");
  cmd->add_option("path", args->path, "DICOM folder, DICOMDIR, or a CT volume file in HU")
      ->required();
  cmd->add_option("--series", args->series,
                  "SeriesInstanceUID (default: the largest image series)");
  cmd->add_option("--out", args->out, "findings JSON to write")->required();
  cmd->add_option("--prob", args->prob,
                  "also write the nodule probability volume (.nrrd, .nii, ...)");
  cmd->add_option("--seg", args->seg,
                  "also write the findings as a DICOM SEG referencing the series");
  cmd->add_option("--lungs", args->lungs, "also write the lung mask (.nrrd, .nii, ...)");
  cmd->add_option("--scales", args->scales, "Hessian scales, sigma in mm, e.g. 1,1.5,2.5,4,6,8.7");
  cmd->add_option("--model", args->model,
                  "nodule model JSON (default: resources/detection/nodule-model.json)");
  cmd->add_option("--search-slices", args->search_slice_mm,
                  "slice thickness (mm) of the candidate search; thinner slices are combined to "
                  "it (default 1.25; 0: the native slices)");
  cmd->add_flag("--native-scales", args->native_scales,
                "every scale on the native grid (about 1.6x slower; the shipped model was fitted "
                "with the large scales subsampled)");
  cmd->add_flag("--timings", args->timings, "print the time of each detection stage");
  cmd->callback([args] { runDetect(*args); });
}

}  // namespace idv::cli
