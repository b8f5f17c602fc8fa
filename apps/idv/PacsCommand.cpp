// `idv pacs echo|find|get|send`: the DICOM network commands (dicom/net), against a node given as
// --pacs AET@HOST:PORT or named in the user's pacs.json (--node). Ctrl-C during a retrieval
// cancels it between instances, so no half series is left in the dataset folder.
#include <atomic>
#include <csignal>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/dicom/net/PacsQuery.h"
#include "idv/dicom/net/PacsRetrieve.h"
#include "idv/dicom/net/PacsStore.h"

namespace idv::cli {

namespace {

namespace net = dicom::net;

struct PacsArgs {
  std::string pacs;  ///< AET@HOST:PORT
  std::string aet;
  std::string node;
  std::string config;
  int timeout_s = 0;
  // find
  net::QueryKeys keys;
  bool json = false;
  // get
  std::string study;
  std::string series;
  std::string out;
  std::optional<int> port;
  bool move = false;
  // send
  std::vector<std::string> files;
};

std::atomic<bool> interrupted{false};

/// The terminal bar, cancelled by Ctrl-C.
class InterruptibleProgress final : public ProgressDelegate {
 public:
  void start(std::string_view task) override { bar_.start(task); }
  bool update(double f) override { return bar_.update(f) && !interrupted.load(); }
  void complete() override { bar_.complete(); }

 private:
  TerminalProgress bar_;
};

struct Resolved {
  net::PacsNode node;
  std::optional<int> storage_port;
};

Resolved resolve(const PacsArgs& a) {
  std::optional<net::PacsConfig> config;
  const std::filesystem::path file =
      a.config.empty() ? net::PacsConfig::defaultPath() : std::filesystem::path(a.config);
  if (!a.config.empty() || std::filesystem::exists(file)) {
    config = net::PacsConfig::readFile(file);
  }
  Resolved r;
  const std::string ours = !a.aet.empty() ? a.aet : config ? config->calling_aet : "IDV";
  if (!a.pacs.empty()) {
    r.node = net::PacsNode::parse(a.pacs, ours);
  } else if (config && !a.node.empty()) {
    r.node = config->node(a.node);
  } else if (config && config->nodes.size() == 1) {
    r.node = config->nodes.front().second;
  } else {
    throw InputError("no PACS node: give --pacs AET@HOST:PORT, or --node NAME of " + file.string());
  }
  if (!a.aet.empty()) {
    net::checkAeTitle(a.aet, "--aet");
    r.node.calling_aet = a.aet;
  }
  if (a.timeout_s > 0) {
    r.node.timeout_s = a.timeout_s;
  }
  r.storage_port = a.port ? a.port : config ? config->storage_port : std::nullopt;
  return r;
}

void runEcho(const PacsArgs& a) {
  const Resolved r = resolve(a);
  net::echo(r.node);
  std::cout << r.node.label() << ": C-ECHO answered (we are " << r.node.calling_aet << ")\n";
}

void runFind(const PacsArgs& a) {
  const Resolved r = resolve(a);
  InterruptibleProgress progress;
  const auto patients = net::find(r.node, a.keys, a.json ? nullptr : &progress);
  if (a.json) {
    std::cout << net::toJson(patients).dump(2) << "\n";
    return;
  }
  std::size_t studies = 0;
  for (const auto& p : patients) {
    std::cout << "patient " << p.id << "  " << p.name
              << (p.birth_date.empty() ? "" : "  born " + p.birth_date) << "\n";
    for (const auto& s : p.studies) {
      ++studies;
      std::cout << "  study " << s.uid << "  " << s.date << "  " << s.description << "  ("
                << s.instances << " instances)\n";
      for (const auto& se : s.series) {
        std::cout << "    series " << se.uid << "  " << se.modality << " #" << se.number << "  "
                  << se.description << "  (" << se.instances << " instances)\n";
      }
    }
  }
  std::cout << patients.size() << " patients, " << studies << " studies on " << r.node.label()
            << "\n";
}

void runGet(const PacsArgs& a) {
  const Resolved r = resolve(a);
  net::RetrieveOptions o;
  if (a.port || a.move) {
    o.method = net::RetrieveMethod::Move;
    o.storage_port = r.storage_port;
  }
  InterruptibleProgress progress;
  std::signal(SIGINT, [](int) { interrupted = true; });
  const net::RetrieveResult got = net::retrieve(r.node, {a.study, a.series}, a.out, o, &progress);
  std::signal(SIGINT, SIG_DFL);
  std::cout << "retrieved " << got.instances << " instances of " << got.series.size()
            << " series by " << (o.method == net::RetrieveMethod::Move ? "C-MOVE" : "C-GET")
            << " from " << r.node.label() << "\n";
  for (const auto& s : got.series) {
    std::cout << "  " << s.folder.string() << "  (" << s.instances << ")\n";
  }
}

void runSend(const PacsArgs& a) {
  const Resolved r = resolve(a);
  InterruptibleProgress progress;
  const std::vector<std::filesystem::path> files(a.files.begin(), a.files.end());
  const net::StoreResult sent = net::store(r.node, files, &progress);
  std::cout << "sent " << sent.sent << " files to " << r.node.label();
  if (sent.skipped > 0) {
    std::cout << " (skipped " << sent.skipped << " that are not DICOM)";
  }
  std::cout << "\n";
}

}  // namespace

void addPacsCommand(CLI::App& app) {
  auto args = std::make_shared<PacsArgs>();
  CLI::App* pacs = app.add_subcommand(
      "pacs",
      "Query, retrieve from and send to a PACS (DICOM C-ECHO, C-FIND, C-GET/C-MOVE, "
      "C-STORE)");
  pacs->require_subcommand(1);
  pacs->fallthrough();
  pacs->add_option("--pacs", args->pacs, "The PACS node as AET@HOST:PORT");
  pacs->add_option("--aet", args->aet, "Our AE title (default: pacs.json's \"aet\", else IDV)");
  pacs->add_option("--node", args->node, "A node named in pacs.json");
  pacs->add_option("--config", args->config,
                   "The PACS configuration (default: $IDV_PACS_CONFIG, else "
                   "~/.config/idv/pacs.json)");
  pacs->add_option("--timeout", args->timeout_s, "Seconds to wait for each answer (default 10)")
      ->check(CLI::PositiveNumber);

  CLI::App* echo = pacs->add_subcommand("echo", "C-ECHO: is the node there and does it accept us");
  echo->callback([args] { runEcho(*args); });

  CLI::App* find = pacs->add_subcommand("find", "C-FIND: patients, studies and series");
  find->add_option("--patient-id", args->keys.patient_id, "Patient ID");
  find->add_option("--patient-name", args->keys.patient_name, "Patient name (DICOM wildcards)");
  find->add_option("--from", args->keys.date_from, "First study date, YYYYMMDD");
  find->add_option("--to", args->keys.date_to, "Last study date, YYYYMMDD");
  find->add_option("--modality", args->keys.modality, "Modality (CT, MR, ...)");
  find->add_option("--study", args->keys.study_uid, "Study Instance UID");
  find->add_flag("--json", args->json, "Print JSON (patients, studies, series with UIDs)");
  find->callback([args] { runFind(*args); });

  CLI::App* get = pacs->add_subcommand(
      "get", "Retrieve a study or series into DIR/<SeriesUID>/ (C-GET; C-MOVE with --port)");
  auto* study = get->add_option("--study", args->study, "Study Instance UID");
  auto* series = get->add_option("--series", args->series, "Series Instance UID");
  study->excludes(series);
  get->add_option("--out", args->out, "Dataset folder")->required();
  get->add_option("--port", args->port,
                  "C-MOVE to idv's storage SCP listening on this port during the retrieval")
      ->check(CLI::Range(1, 65535));
  get->add_flag("--move", args->move, "C-MOVE to pacs.json's \"storage_port\"");
  get->callback([args] {
    if (args->study.empty() && args->series.empty()) {
      throw InputError("pacs get: give --study UID or --series UID");
    }
    runGet(*args);
  });

  CLI::App* send = pacs->add_subcommand("send", "C-STORE files (or folders of files)");
  send->add_option("files", args->files, "DICOM files or folders")->required();
  send->callback([args] { runSend(*args); });
}

}  // namespace idv::cli
