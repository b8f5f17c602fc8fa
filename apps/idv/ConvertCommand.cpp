#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/core/ItkImageIo.h"
#include "idv/dicom/MaskReader.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv::cli {

namespace fs = std::filesystem;

namespace {

struct ConvertArgs {
  std::string path;
  std::string series;
  std::string out;
  bool mask = false;
};

/// The SEG or RTSTRUCT of a scan (the first one, or the one referencing `series`).
const dicom::ImageHeader* findMaskObject(const dicom::ScanResult& scan) {
  for (const dicom::SeriesInfo* s : scan.allSeries()) {
    for (const dicom::ImageHeader& h : s->others) {
      if (h.modality == "SEG" || h.modality == "RTSTRUCT") {
        return &h;
      }
    }
  }
  return nullptr;
}

void runConvert(const ConvertArgs& a) {
  if (!isVolumeFile(a.out)) {
    throw InputError(a.out + ": unknown output format (use .nrrd, .nii, .nii.gz, .mha or .mhd)");
  }
  if (a.mask && isVolumeFile(a.path)) {
    writeVolumeFile(readLabelFile(a.path).voxels(), a.out);  // label volume -> other format
    std::cout << "wrote " << a.out << "\n";
    return;
  }
  TerminalProgress progress;
  const dicom::ScanResult scan = dicom::scan(a.path, {}, &progress);
  for (const auto& w : scan.warnings) {
    std::cerr << "warning: " << w << "\n";
  }
  if (!a.mask) {
    const dicom::SeriesInfo* s =
        a.series.empty() ? scan.largestImageSeries() : scan.findSeries(a.series);
    if (s == nullptr) {
      throw InputError(a.path +
                       (a.series.empty() ? ": no image series found" : ": no series " + a.series));
    }
    const dicom::LoadedSeries loaded = dicom::loadSeries(*s, 0, {}, &progress);
    for (const auto& w : loaded.warnings) {
      std::cerr << "warning: " << w << "\n";
    }
    if (loaded.phaseCount() > 1) {
      std::cerr << "note: " << loaded.phaseCount() << " phases; writing phase 1\n";
    }
    if (loaded.isFloat()) {
      writeVolumeFile(loaded.float_phases.front(), a.out);
    } else {
      writeVolumeFile(loaded.int16_phases.front(), a.out);
    }
    std::cout << "wrote " << a.out << ": " << loaded.modality << " " << loaded.geometry.describe()
              << (loaded.modality == "CT" ? " (HU)" : "") << "\n";
    return;
  }
  const dicom::ImageHeader* maskObject = findMaskObject(scan);
  if (maskObject == nullptr) {
    throw InputError(a.path + ": no DICOM SEG or RTSTRUCT found");
  }
  // The grid comes from the referenced series, which must be in the same folder.
  dicom::LoadedMask probe;
  const dicom::SeriesInfo* ref = nullptr;
  for (const dicom::SeriesInfo* s : scan.allSeries()) {
    if (!s->images.empty() && (a.series.empty() || s->series_uid == a.series)) {
      const auto layout = dicom::describeLayout(*s, 0);
      try {
        probe = maskObject->modality == "SEG"
                    ? dicom::readSegmentation(maskObject->file, layout.geometry, s->series_uid)
                    : dicom::readRtStruct(maskObject->file, layout.geometry, s->series_uid);
        ref = s;
        break;
      } catch (const InputError&) {
        continue;  // not the referenced series; try the next
      }
    }
  }
  if (ref == nullptr) {
    throw InputError(maskObject->file.string() + ": the series it references is not in " + a.path);
  }
  writeVolumeFile(probe.labels.voxels(), a.out);
  std::cout << "wrote " << a.out << ": " << probe.labels.labels().size()
            << " labels on the grid of series " << ref->series_uid << "\n";
}

}  // namespace

void addConvertCommand(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "Write a DICOM series (HU for CT) or a mask as NRRD, NIfTI or MetaImage");
  cmd->add_option("path", args->path,
                  "DICOM folder, DICOMDIR or file (with --mask also a label volume file)")
      ->required();
  cmd->add_option("--series", args->series,
                  "SeriesInstanceUID (default: the series with most images)");
  cmd->add_option("--out", args->out, "Output file: .nrrd, .nii, .nii.gz, .mha, .mhd")->required();
  cmd->add_flag("--mask", args->mask,
                "Convert the SEG / RTSTRUCT (or label volume) instead of the image");
  cmd->callback([args] { runConvert(*args); });
}

}  // namespace idv::cli
