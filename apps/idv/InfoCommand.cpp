#include <iostream>

#include "Commands.h"
#include "TerminalProgress.h"
#include "idv/dicom/ScanReport.h"

namespace idv::cli {

namespace {

struct InfoArgs {
  std::string path;
  bool json = false;
  bool keep_phi = false;
};

void runInfo(const InfoArgs& a) {
  // JSON is for programs: no progress lines mixed into it.
  TerminalProgress progress;
  const dicom::ScanResult scan = dicom::scan(a.path, {}, a.json ? nullptr : &progress);
  if (a.json) {
    std::cout << dicom::scanToJson(scan, a.keep_phi).dump(2) << "\n";
  } else {
    std::cout << dicom::scanToText(scan, a.keep_phi);
  }
}

}  // namespace

void addInfoCommand(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "List the patients, studies and series of a DICOM folder or DICOMDIR");
  cmd->add_option("path", args->path, "DICOM folder, DICOMDIR or file")->required();
  cmd->add_flag(
      "--json", args->json,
      "Print JSON (series_uid, modality, size, spacing, origin, direction, warnings, phases)");
  cmd->add_flag("--keep-phi", args->keep_phi, "Show patient names and IDs (hidden by default)");
  cmd->callback([args] { runInfo(*args); });
}

}  // namespace idv::cli
