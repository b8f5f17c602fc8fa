#include "idv/importance/RenderPlan.h"

#include <algorithm>
#include <functional>

namespace idv::importance {

const char* passName(Pass pass) {
  switch (pass) {
    case Pass::Prepare:
      return "prepare";
    case Pass::Footprint:
      return "footprint";
    case Pass::Cutout:
      return "cutout";
    case Pass::Importance:
      return "importance";
    case Pass::MainCast:
      return "main_cast";
    case Pass::VpimcLocal:
      return "vpimc_local";
    case Pass::Visibility:
      return "visibility";
    case Pass::Halo:
      return "halo";
    case Pass::Labels:
      return "labels";
  }
  return "?";
}

bool RenderPlan::has(Pass pass) const {
  return std::find(passes.begin(), passes.end(), pass) != passes.end();
}

RenderPlan RenderPlan::build(const Scene& scene) {
  RenderPlan plan;
  plan.focus = scene.focusObjects();
  // Global VPImC balances opacity scales around plain casts (VisibilityBalance.h).
  const bool importanceMode = scene.compositing != Compositing::None &&
                              scene.compositing != Compositing::VPImCGlobal && !plan.focus.empty();
  const bool usesStyleLevels =
      importanceMode &&
      std::any_of(scene.objects.begin(), scene.objects.end(),
                  [](const SceneObject& o) { return o.sparseness == Sparseness::Style; });
  for (const SceneObject& o : scene.objects) {
    const bool styleNeedsGradient =
        o.style == Style::Contour || (usesStyleLevels && o.sparse_style == Style::Contour);
    plan.gradients = plan.gradients || o.shaded || styleNeedsGradient;
  }
  const Style first = scene.objects.front().style;
  plan.two_level = usesStyleLevels ||
                   std::any_of(scene.objects.begin(), scene.objects.end(),
                               [&](const SceneObject& o) { return o.style != first; }) ||
                   first != Style::DVR;
  plan.footprint_all_objects = importanceMode && (scene.compositing == Compositing::AImCImage ||
                                                  scene.compositing == Compositing::AImCObject);
  const bool localVp = importanceMode && scene.compositing == Compositing::VPImCLocal;
  plan.cut_depth = importanceMode && (scene.compositing == Compositing::MImPCylindrical ||
                                      scene.compositing == Compositing::MImPConical ||
                                      scene.compositing == Compositing::AImCObject || localVp);
  plan.visibility =
      scene.effects.visibility || localVp || scene.compositing == Compositing::VPImCGlobal;
  if (importanceMode && (scene.compositing == Compositing::MImPCylindrical ||
                         scene.compositing == Compositing::MImPConical)) {
    std::vector<float> levels;
    for (const SceneObject& o : scene.objects) {
      levels.push_back(static_cast<float>(o.importance));
    }
    std::sort(levels.begin(), levels.end(), std::greater<>());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    levels.pop_back();  // the lowest level cuts nothing
    const auto most = static_cast<std::size_t>(
        std::clamp(scene.effects.max_cut_tiers, 1, static_cast<int>(RenderPlan::kMaxCutTiers)));
    levels.resize(std::min(levels.size(), most));
    if (levels.size() > 1) {
      plan.cut_tiers = levels;
    }
  }
  const bool halo = scene.effects.halo && !plan.focus.empty();
  plan.passes.push_back(Pass::Prepare);
  if (importanceMode || halo) {
    plan.passes.push_back(Pass::Footprint);
  }
  if (plan.cut_depth || halo) {
    plan.passes.push_back(Pass::Cutout);
  }
  if (importanceMode && (scene.compositing == Compositing::AImCImage ||
                         scene.compositing == Compositing::AImCObject)) {
    plan.passes.push_back(Pass::Importance);
  }
  plan.passes.push_back(Pass::MainCast);
  if (localVp) {
    plan.passes.push_back(Pass::VpimcLocal);
  }
  if (plan.visibility) {
    plan.passes.push_back(Pass::Visibility);
  }
  if (halo) {
    plan.passes.push_back(Pass::Halo);
  }
  if (scene.effects.labels && !plan.focus.empty()) {
    plan.passes.push_back(Pass::Labels);
  }
  return plan;
}

}  // namespace idv::importance
