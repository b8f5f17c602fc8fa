// `idv batch MANIFEST --out DIR`: screening at scale -- detection and a pre-read report for every
// study of a list (DICOM folders, or PACS studies retrieved first), one JSON line of results per
// study in DIR/results.jsonl. Resumable: a study whose DIR/<key>/result.json says "ok" is not
// run again; a study is written in DIR/.<key>.partial and moved in whole when it ends. With
// --study N only the Nth study runs (a Snakemake job or a Slurm array task; deploy/).
#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "BatchManifest.h"
#include "Commands.h"
#include "CtInput.h"
#include "SceneResolver.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/core/FindingsJson.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/dicom/net/PacsRetrieve.h"
#include "idv/reading/Reading.h"
#include "idv/report/ReportExport.h"

namespace idv::cli {

namespace {

namespace fs = std::filesystem;
namespace net = dicom::net;

struct BatchArgs {
  std::string manifest;
  std::string out;
  int study = 0;  ///< 1-based; 0: all
  double accept = 0.5;
  bool no_view = false;
  std::string pacs;
  std::string aet = "IDV";
};

nlohmann::json readResult(const fs::path& f) {
  std::ifstream in(f);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception&) {
    return {};
  }
  return j;
}

void writeJson(const fs::path& f, const nlohmann::json& j) {
  const fs::path tmp = f.string() + ".tmp";
  std::ofstream(tmp) << j.dump(2) << "\n";
  fs::rename(tmp, f);
}

/// Detection and the pre-read report of one study, into `dir` (a fresh folder).
nlohmann::json screen(const BatchStudy& s, const BatchArgs& a, const fs::path& dir,
                      ProgressDelegate& progress) {
  std::string path = s.folder;
  if (!s.pacs_uid.empty()) {
    if (a.pacs.empty()) {
      throw InputError("study " + s.pacs_uid + " is on the PACS: give --pacs AET@HOST:PORT");
    }
    net::retrieve(net::PacsNode::parse(a.pacs, a.aet), {s.pacs_uid, ""}, dir / "ct", {}, &progress);
    path = (dir / "ct").string();
  }
  const dicom::LoadedSeries ct = dicom::loadPath(path, "", {}, &progress);
  requireCtInHu(ct, path);
  detection::DetectionOptions o;
  o.model = detection::NoduleModel::readFile(noduleModelFile());
  detection::DetectionResult r = detection::detectNodules(ct.int16_phases.front(), o, &progress);
  writeFindingsFile(dir / "findings.json", ct.series_uid, r.findings, r.warnings);
  reading::Reading pre(ct.series_uid);
  double maxP = 0.0;
  double largest = 0.0;
  for (const Finding& f : r.findings) {
    maxP = std::max(maxP, f.probability);
    if (f.probability >= a.accept) {
      pre.decide(f.id, reading::Decision::Accepted);
      largest = std::max(largest, f.long_axis.length_mm);
    }
  }
  report::ReportOptions ro;
  ro.resources = resourceDir();
  ro.importance_view = !a.no_view;
  ro.lungs = std::make_shared<const LabelVolume>(std::move(r.lungs.labels));
  ro.pre_read = true;
  const report::ExportedReport rep =
      report::exportReport(ct, r.findings, pre, dir / "report", ro, &progress);
  return {{"series_uid", ct.series_uid},
          {"findings", r.findings.size()},
          {"reported", rep.reported.size()},
          {"max_probability", maxP},
          {"largest_reported_mm", largest},
          {"lung_rads_if_confirmed", std::string(toString(rep.lung_rads.category))},
          {"sr", (fs::path(s.key) / "report" / rep.sr.filename()).string()},
          {"warnings", r.warnings}};
}

void runBatch(const BatchArgs& a) {
  const std::vector<BatchStudy> studies = readBatchManifest(a.manifest);
  if (a.study < 0 || a.study > static_cast<int>(studies.size())) {
    throw InputError("--study " + std::to_string(a.study) + ": " + a.manifest + " lists " +
                     std::to_string(studies.size()) + " studies");
  }
  const fs::path out = a.out;
  fs::create_directories(out);
  int ran = 0;
  int skipped = 0;
  int failed = 0;
  TerminalProgress progress;
  for (std::size_t n = 0; n < studies.size(); ++n) {
    const BatchStudy& s = studies[n];
    if (a.study != 0 && static_cast<int>(n) + 1 != a.study) {
      continue;
    }
    const fs::path done = out / s.key / "result.json";
    if (fs::exists(done) && readResult(done).value("status", "") == "ok") {
      ++skipped;
      continue;
    }
    const fs::path partial = out / ("." + s.key + ".partial");
    fs::remove_all(partial);
    fs::create_directories(partial);
    nlohmann::json result = {{"study", s.text}, {"key", s.key}, {"line", s.line}};
    const auto t0 = std::chrono::steady_clock::now();
    try {
      result.update(screen(s, a, partial, progress));
      result["status"] = "ok";
    } catch (const std::exception& e) {
      result["status"] = "failed";
      result["error"] = e.what();
      ++failed;
      fs::remove_all(partial);
      fs::create_directories(partial);
    }
    result["seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    writeJson(partial / "result.json", result);
    fs::remove_all(out / s.key);
    fs::rename(partial, out / s.key);
    ++ran;
    std::cout << result.dump() << "\n" << std::flush;
  }
  if (a.study == 0) {  // the whole list: one line per study, in its order
    std::ofstream lines(out / "results.jsonl.tmp");
    for (const BatchStudy& s : studies) {
      const nlohmann::json r = readResult(out / s.key / "result.json");
      lines << (r.is_null()
                    ? nlohmann::json{{"study", s.text}, {"key", s.key}, {"status", "missing"}}
                    : r)
                   .dump()
            << "\n";
    }
    lines.close();
    fs::rename(out / "results.jsonl.tmp", out / "results.jsonl");
  }
  std::cerr << "idv batch: " << ran << " run, " << skipped << " done before, " << failed
            << " failed\n";
  if (failed > 0) {
    throw InputError(std::to_string(failed) + " of " + std::to_string(ran) +
                     " studies failed (see their result.json)");
  }
}

}  // namespace

void addBatchCommand(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Screen a list of chest CTs: detection and a pre-read report per study, resumable");
  cmd->add_option("manifest", args->manifest,
                  "one study per line: a DICOM folder, or pacs:<StudyInstanceUID>")
      ->required();
  cmd->add_option("--out", args->out, "output folder (results.jsonl, a folder per study)")
      ->required();
  cmd->add_option("--study", args->study, "run only the Nth study (1-based: an array task)");
  cmd->add_option("--accept", args->accept,
                  "probability from which a finding is reported in the pre-read (default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--no-view", args->no_view, "skip the importance-driven 3D key image");
  cmd->add_option("--pacs", args->pacs, "the PACS of pacs: lines, AET@HOST:PORT (C-GET)");
  cmd->add_option("--aet", args->aet, "our AE title (default IDV)");
  cmd->callback([args] { runBatch(*args); });
}

}  // namespace idv::cli
