#include <cstdio>
#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "SceneResolver.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/core/FindingsJson.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/reading/ReadingJson.h"
#include "idv/report/ReportExport.h"

namespace idv::cli {

namespace fs = std::filesystem;

namespace {

struct ReportArgs {
  std::string path;
  std::string series;
  std::string findings;
  std::string decisions;
  std::string out;
  bool no_view = false;
};

void runReport(const ReportArgs& a) {
  const FindingsFile findings = readFindingsReport(a.findings);
  TerminalProgress progress;
  const dicom::LoadedSeries ct = dicom::loadPath(a.path, a.series, {}, &progress);
  if (!findings.series_uid.empty() && findings.series_uid != ct.series_uid) {
    throw InputError(a.findings + ": the findings are of series " + findings.series_uid +
                     ", not of " + ct.series_uid + " (" + a.path + ")");
  }
  const reading::Reading r = a.decisions.empty() ? reading::loadReading(ct.series_uid)
                                                 : reading::readReadingFile(a.decisions);
  const std::string source =
      a.decisions.empty() ? reading::readingFileFor(ct.series_uid).string() : a.decisions;
  try {
    r.checkAgainst(ct.series_uid, findings.findings);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  report::ReportOptions o;
  o.resources = resourceDir();
  o.importance_view = !a.no_view;
  const report::ExportedReport out =
      report::exportReport(ct, findings.findings, r, a.out, o, &progress);
  std::cout << "wrote " << out.folder.string() << ": " << out.reported.size()
            << " reported nodule(s), " << out.uncertain.size() << " uncertain (decisions from "
            << source << ")\n";
  std::cout << "  " << out.sr.string() << "  DICOM SR, Imaging Measurement Report (TID 1500)\n";
  if (!out.seg.empty()) {
    std::cout << "  " << out.seg.string() << "  DICOM SEG of the reported nodules\n";
  }
  std::cout << "  " << out.html.string() << "  report with key images\n";
  for (std::size_t n = 0; n < out.reported.size(); ++n) {
    const Finding& f = out.reported[n].finding;
    std::printf("  %s  %-12s %5.1f x %4.1f mm  %6.0f mm3 (segment %6.0f mm3)  Lung-RADS %s%s\n",
                f.id.c_str(), std::string(toString(f.type)).c_str(), f.long_axis.length_mm,
                f.short_axis.length_mm, f.volume_mm3, out.segmented_volume_mm3[n],
                std::string(toString(out.lung_rads.nodules[n].category)).c_str(),
                out.reported[n].added_by_reader ? "  (added by the reader)" : "");
  }
  std::cout << "suggested Lung-RADS v2022 (baseline): " << toString(out.lung_rads.category)
            << " -- " << out.lung_rads.management << " (a suggestion; see report.html)\n";
}

}  // namespace

void addReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write the reading's report: DICOM SR (TID 1500) and SEG of the accepted and "
      "added nodules, and an HTML report with key images and a Lung-RADS suggestion");
  cmd->add_option("path", args->path, "the CT's DICOM folder or DICOMDIR")->required();
  cmd->add_option("--series", args->series, "SeriesInstanceUID (default: the largest series)");
  cmd->add_option("--findings", args->findings, "findings JSON of `idv detect`")->required();
  cmd->add_option("--decisions", args->decisions,
                  "reading file (default: the series' decisions.json in the user's data folder)");
  cmd->add_option("--out", args->out, "report folder to create (must not hold files)")->required();
  cmd->add_flag("--no-view", args->no_view, "skip the importance-driven 3D key image");
  cmd->callback([args] { runReport(*args); });
}

}  // namespace idv::cli
