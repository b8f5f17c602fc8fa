#include <unistd.h>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "SceneResolver.h"
#include "Summary.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/core/FindingsJson.h"
#include "idv/detection/Froc.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/importance/FindingScene.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/phantoms/PhantomWriter.h"
#include "idv/views/SliceCursor.h"
#include "idv/views/SliceImage.h"

namespace idv::cli {

namespace {

struct DemoArgs {
  std::string out = "idv-demo";
  std::uint64_t seed = 1;
  bool headless = false;
};

bool haveDisplay() {
  for (const char* var : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* v = std::getenv(var);
    if (v != nullptr && *v != '\0') {
      return true;
    }
  }
  return false;
}

/// The axial, coronal and sagittal slices through `centre` (Lung window, the findings' regions
/// overlaid) as PNG, as the workstation's slice viewers show them.
void writeSlices(const CtVolume& ct, const LabelVolume& regions, const Vec3& centre,
                 const std::filesystem::path& out) {
  views::SliceCursor cursor(ct.geometry());
  cursor.setPosition(centre);
  const Vec3& s = ct.geometry().spacing();
  const views::WindowLevel lung = views::ctWindowPresets().front();
  for (const auto& [o, name] : {std::pair{views::SliceOrientation::Axial, "axial"},
                                std::pair{views::SliceOrientation::Coronal, "coronal"},
                                std::pair{views::SliceOrientation::Sagittal, "sagittal"}}) {
    const views::SliceFrame f = cursor.frame(o, std::min({s[0], s[1], s[2]}));
    const std::vector<std::uint16_t> labels = views::resliceLabels(regions, f);
    const std::vector<std::uint8_t> rgb =
        views::paintSlice(views::resliceValues(ct, f), lung, &labels, &regions, 0.4);
    importance::RgbaImage img = importance::fromRgb8(rgb, f.width, f.height);
    const std::filesystem::path file = out / ("thorax-" + std::string(name) + ".png");
    importance::writePng(img, file);
    std::cout << "  wrote " << file.string() << " (" << lung.name
              << " window, findings overlaid)\n";
  }
}

void runDemo(const DemoArgs& a) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  const fs::path dataDir = fs::path(a.out) / "thorax";
  std::cout << "idv demo: default thorax phantom with noise and partial-volume blur, as a real "
               "scan has them\n";
  phantoms::ThoraxSpec spec;
  spec.seed = a.seed;
  spec.effects = phantoms::EffectSpec::parse("noise,pve");
  phantoms::ThoraxPhantom p = phantoms::makeThorax(spec);
  const Vec3 volumeCentre = p.hu.geometry().indexToLps(
      Vec3{0.5 * (p.hu.size().x - 1), 0.5 * (p.hu.size().y - 1), 0.5 * (p.hu.size().z - 1)});
  const phantoms::WrittenPhantom w = phantoms::writeThorax(p, dataDir);
  printThoraxSummary(
      std::cout, p, w,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());

  // Detection: the findings become the focus, importance from their probability; the chest
  // around them in distance bands, less important the further away (thesis Sec. 6.1).
  detection::DetectionOptions options;
  options.model = detection::NoduleModel::readFile(noduleModelFile());
  options.probability_volume = false;
  TerminalProgress progress;
  const detection::DetectionResult found = detection::detectNodules(p.hu, options, &progress);
  const fs::path report = fs::path(a.out) / "findings.json";
  writeFindingsFile(report, w.series.front().series_uid, found.findings);
  double detectMs = 0.0;
  for (const auto& st : found.stages) {
    detectMs += st.ms;
  }
  std::cout << "  detected " << found.findings.size() << " findings in "
            << std::lround(detectMs / 100.0) / 10.0 << " s; report " << report.string() << "\n";
  for (const Finding& f : found.findings) {
    std::string truth = "false positive";
    for (const auto& l : p.truth.lesions) {
      // The FROC's hit rule: the same a test counts as found.
      if (detection::hits({f.center_lps, f.probability, f.diameter_mm},
                          {l.name, l.center_lps, l.diameter_mm, l.type, l.context})) {
        truth =
            l.name + " (" + l.context + ", " + std::to_string(std::lround(l.diameter_mm)) + " mm)";
      }
    }
    std::printf("    %s p=%.2f %5.1f mm %-12s -> %s\n", f.id.c_str(), f.probability, f.diameter_mm,
                std::string(toString(f.type)).c_str(), truth.c_str());
  }

  const auto ct = std::make_shared<const CtVolume>(std::move(p.hu));
  importance::FindingSceneOptions sceneOptions;
  sceneOptions.min_probability = 0.5;
  importance::Scene scene =
      importance::findingScene(ct, found.findings, &found.regions, resourceDir(), sceneOptions);
  for (const auto& [mode, name] :
       {std::pair{importance::Compositing::MImPConical, "thorax-importance.png"},
        std::pair{importance::Compositing::None, "thorax-dvr.png"}}) {
    importance::Scene view = scene;  // the volumes are shared, not copied
    if (mode == importance::Compositing::None) {
      view.compositing = mode;
      view.effects.halo = false;
      view.effects.labels = false;
    }
    importance::Renderer renderer(std::move(view));
    importance::RenderStats stats;
    const importance::RgbaImage image = renderer.render(nullptr, &stats);
    const fs::path out = fs::path(a.out) / name;
    importance::writePng(image, out);
    std::cout << "  rendered " << out.string() << " (" << importance::toString(mode) << "):";
    for (const auto& pass : stats.plan) {
      std::cout << " " << importance::passName(pass.pass) << " " << std::lround(pass.ms) << " ms";
    }
    std::cout << "\n";
  }
  const Vec3 centre = found.findings.empty() ? volumeCentre : found.findings.front().center_lps;
  writeSlices(*ct, found.regions, centre, a.out);
  if (a.headless || !haveDisplay()) {
    return;
  }
  // With a display: the workstation on the same data, detection done there again and the first
  // finding focused. exec replaces this process; on failure the files are still written.
  const fs::path workstation = fs::canonical("/proc/self/exe").parent_path() / "idv-workstation";
  const std::string dicom = (dataDir / "CT").string();
  std::cout << "  opening the workstation on " << dicom << " (--headless: files only)\n"
            << std::flush;
  execl(workstation.c_str(), workstation.c_str(), "--open", dicom.c_str(),
        static_cast<char*>(nullptr));
  std::cerr << "idv demo: cannot start " << workstation.string() << ": " << std::strerror(errno)
            << "; the files above are written\n";
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run the demo: make the default thorax phantom, detect its nodules, write the findings "
      "report, render the importance-driven view (conical cut-away to the findings) and plain "
      "DVR and the axial, coronal and sagittal slices through the first finding as PNG; with a "
      "display, then open the workstation on the phantom");
  cmd->add_option("--out", args->out, "Output folder for the demo's files")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Phantom seed")->capture_default_str();
  cmd->add_flag("--headless", args->headless,
                "Only write the files, even with a display (without one this is the default)");
  cmd->callback([args] { runDemo(*args); });
}

}  // namespace idv::cli
