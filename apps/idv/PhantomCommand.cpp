#include <chrono>
#include <cmath>
#include <iostream>

#include "Commands.h"
#include "PhantomOptions.h"
#include "Summary.h"
#include "idv/core/Errors.h"
#include "idv/phantoms/PhantomWriter.h"

namespace idv::cli {

namespace {

struct PhantomArgs {
  std::string kind;
  std::string out;
  std::uint64_t seed = 1;
  std::string effects = "none";
  std::string size;
  std::string spacing;
  int phases = 6;
};

/// --size keeps the default field of view; --spacing overrides the spacing.
void applyGridOptions(const PhantomArgs& a, Size3& size, Vec3& spacing) {
  applySizeOption(a.size, size, spacing);
  if (!a.spacing.empty()) {
    spacing = parseSpacing(a.spacing);
  }
}

void runPhantom(const PhantomArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const phantoms::EffectSpec effects = phantoms::EffectSpec::parse(a.effects);
  if (a.kind == "thorax") {
    phantoms::ThoraxSpec spec;
    spec.seed = a.seed;
    spec.effects = effects;
    applyGridOptions(a, spec.size, spec.spacing_mm);
    const phantoms::ThoraxPhantom p = phantoms::makeThorax(spec);
    const phantoms::WrittenPhantom w = phantoms::writeThorax(p, a.out);
    printThoraxSummary(std::cout, p, w, elapsed());
  } else {
    phantoms::BreastDceSpec spec;
    spec.seed = a.seed;
    spec.effects = effects;
    spec.phases = a.phases;
    applyGridOptions(a, spec.size, spec.spacing_mm);
    const phantoms::BreastPhantom p = phantoms::makeBreastDce(spec);
    const phantoms::WrittenPhantom w = phantoms::writeBreastDce(p, a.out);
    printBreastSummary(std::cout, p, w, elapsed());
  }
}

}  // namespace

void addPhantomCommand(CLI::App& app) {
  auto args = std::make_shared<PhantomArgs>();
  CLI::App* cmd = app.add_subcommand(
      "phantom", "Generate a synthetic thorax CT or breast DCE-MRI with ground truth as DICOM");
  cmd->add_option("kind", args->kind, "thorax | breast-dce")
      ->required()
      ->check(CLI::IsMember({"thorax", "breast-dce"}));
  cmd->add_option("--out", args->out, "Output folder (must not exist or be empty)")->required();
  cmd->add_option("--seed", args->seed, "Random seed (same seed, same phantom)")
      ->capture_default_str();
  cmd->add_option("--effects", args->effects,
                  "Comma list of effects to simulate: noise, pve, slice-thickness, motion, bias "
                  "(motion and bias: breast-dce only)")
      ->capture_default_str();
  cmd->add_option("--size", args->size,
                  "Grid NXxNYxNZ; the field of view is kept unless --spacing is given "
                  "(defaults: thorax 512x512x160, breast-dce 256x256x64)");
  cmd->add_option("--spacing", args->spacing, "Voxel spacing SX,SY,SZ in mm");
  cmd->add_option("--phases", args->phases, "DCE phases (breast-dce)")->capture_default_str();
  cmd->callback([args] { runPhantom(*args); });
}

}  // namespace idv::cli
