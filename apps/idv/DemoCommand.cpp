#include <chrono>
#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "Summary.h"
#include "idv/core/Errors.h"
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
  const phantoms::ThoraxPhantom p = phantoms::makeThorax(spec);
  const phantoms::WrittenPhantom w = phantoms::writeThorax(p, dataDir);
  printThoraxSummary(
      std::cout, p, w,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Run the demo: make the default thorax phantom and print its summary");
  cmd->add_option("--out", args->out, "Output folder for the demo's files")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Phantom seed")->capture_default_str();
  cmd->callback([args] { runDemo(*args); });
}

}  // namespace idv::cli
