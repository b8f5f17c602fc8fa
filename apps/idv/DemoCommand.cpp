#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "SceneResolver.h"
#include "Summary.h"
#include "idv/core/Errors.h"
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

  // The importance-driven view: the nodules (ground truth until detection lands) as focus,
  // the chest cut away conically in front of them, with a halo; and plain DVR beside it.
  importance::Scene scene;
  scene.volumes.emplace_back(std::make_shared<const CtVolume>(std::move(p.hu)));
  scene.labels = std::make_shared<const LabelVolume>(std::move(p.nodules));
  auto preset = [](const char* name) {
    return importance::transferFunctionFromJson(nlohmann::json{{"preset", name}}, resourceDir(),
                                                "demo");
  };
  importance::SceneObject chest;
  chest.name = "chest";
  chest.importance = 0.1;
  chest.tf = preset("ct-lung");
  chest.shaded = true;
  importance::SceneObject nodules;
  nodules.name = "nodules";
  nodules.source.kind = importance::ObjectSource::Kind::Label;
  nodules.source.label = 0;  // every nodule
  nodules.importance = 1.0;
  nodules.tf = preset("nodule-red");
  nodules.shaded = true;
  scene.objects = {chest, nodules};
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
      "Run the demo: make the default thorax phantom, print its nodules and render the "
      "importance-driven view (conical cut-away to the nodules) and plain DVR as PNG");
  cmd->add_option("--out", args->out, "Output folder for the demo's files")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Phantom seed")->capture_default_str();
  cmd->callback([args] { runDemo(*args); });
}

}  // namespace idv::cli
