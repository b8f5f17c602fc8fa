#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "SceneResolver.h"
#include "Summary.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/detection/FindingsJson.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/importance/FindingImportance.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/phantoms/PhantomWriter.h"

namespace idv::cli {

namespace {

struct DemoArgs {
  std::string out = "idv-demo";
  std::uint64_t seed = 1;
};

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
  const phantoms::WrittenPhantom w = phantoms::writeThorax(p, dataDir);
  printThoraxSummary(
      std::cout, p, w,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());

  // Detection: the findings become the focus, importance from their probability; the chest
  // around them in distance bands, less important the further away (thesis Sec. 6.1).
  detection::DetectionOptions options;
  options.model =
      detection::NoduleModel::readFile(resourceDir() / "detection" / "nodule-model.json");
  options.probability_volume = false;
  TerminalProgress progress;
  const detection::DetectionResult found = detection::detectNodules(p.hu, options, &progress);
  const fs::path report = fs::path(a.out) / "findings.json";
  detection::writeFindingsFile(report, w.series.front().series_uid, found.findings);
  double detectMs = 0.0;
  for (const auto& st : found.stages) {
    detectMs += st.ms;
  }
  std::cout << "  detected " << found.findings.size() << " findings in "
            << std::lround(detectMs / 100.0) / 10.0 << " s; report " << report.string() << "\n";
  for (const Finding& f : found.findings) {
    std::string truth = "false positive";
    for (const auto& l : p.truth.lesions) {
      if (norm(l.center_lps - f.center_lps) <= std::max(0.5 * l.diameter_mm, 3.0)) {
        truth =
            l.name + " (" + l.context + ", " + std::to_string(std::lround(l.diameter_mm)) + " mm)";
      }
    }
    std::printf("    %s p=%.2f %5.1f mm %-12s -> %s\n", f.id.c_str(), f.probability, f.diameter_mm,
                std::string(toString(f.type)).c_str(), truth.c_str());
  }

  importance::Scene scene;
  scene.volumes.emplace_back(std::make_shared<const CtVolume>(std::move(p.hu)));
  auto preset = [](const char* name) {
    return importance::transferFunctionFromJson(nlohmann::json{{"preset", name}}, resourceDir(),
                                                "demo");
  };
  importance::FindingImportanceParams params;
  params.focus_tf = preset("nodule-red");
  params.context_tf = preset("ct-lung");
  params.shaded = true;
  params.min_probability = 0.5;
  importance::FindingObjects objects =
      importance::importanceFromFindings(found.findings, scene.geometry(), params, &found.regions);
  scene.labels = objects.labels;
  scene.objects = std::move(objects.objects);
  scene.effects.halo = true;
  scene.effects.halo_width_px = 5;
  scene.sample_distance_mm = 0.7;
  scene.camera = importance::cameraFromJson(nlohmann::json{{"from", "anterior"}, {"elevation", 10}},
                                            scene.geometry(), 512, 512);
  for (const auto& [mode, name] :
       {std::pair{importance::Compositing::MImPConical, "thorax-importance.png"},
        std::pair{importance::Compositing::None, "thorax-dvr.png"}}) {
    scene.compositing = mode;
    scene.effects.halo = mode != importance::Compositing::None;
    importance::Renderer renderer(scene);
    importance::RenderStats stats;
    const importance::RgbaImage image = renderer.render(nullptr, &stats);
    const fs::path out = fs::path(a.out) / name;
    importance::writePng(image, out);
    std::cout << "  rendered " << out.string() << " (" << importance::toString(mode) << "):";
    for (const auto& pass : stats.plan) {
      std::cout << " " << pass.pass << " " << std::lround(pass.ms) << " ms";
    }
    std::cout << "\n";
  }
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run the demo: make the default thorax phantom, detect its nodules, write the findings "
      "report and render the importance-driven view (conical cut-away to the findings) and plain "
      "DVR as PNG");
  cmd->add_option("--out", args->out, "Output folder for the demo's files")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Phantom seed")->capture_default_str();
  cmd->callback([args] { runDemo(*args); });
}

}  // namespace idv::cli
