#include "idv/plugin/WorkstationScene.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/importance/FindingImportance.h"
#include "idv/importance/SceneJson.h"

namespace idv::plugin {
namespace {

importance::TransferFunction preset(const std::filesystem::path& resources, const std::string& n) {
  return importance::transferFunctionFromJson(nlohmann::json{{"preset", n}}, resources,
                                              "workstation");
}

void styleContext(importance::SceneObject& o, const RenderSettings& s) {
  o.style = s.context_style;
  o.sparseness = s.sparseness;
  o.contour_kgc = s.contour_kgc;
  o.contour_kgs = s.contour_kgs;
  o.contour_kge = s.contour_kge;
  o.local_mip_threshold = s.local_mip_threshold;
  o.shaded = s.shaded;
}

}  // namespace

importance::Scene buildWorkstationScene(const Dataset& dataset, std::size_t phase,
                                        const RenderSettings& settings, const FocusChoice& focus,
                                        const std::filesystem::path& resources,
                                        const importance::Camera& camera) {
  if (dataset.phases.empty()) {
    throw InputError("workstation: no dataset is open");
  }
  if (phase >= dataset.phases.size()) {
    throw InputError("workstation: phase " + std::to_string(phase + 1) + " of " +
                     std::to_string(dataset.phases.size()) + " does not exist");
  }
  const bool ct = dataset.modality == "CT";
  const std::string contextPreset =
      settings.context_preset.empty() ? (ct ? "ct-lung" : "mr-breast") : settings.context_preset;
  importance::Scene scene;
  scene.volumes.emplace_back(dataset.phases[phase]);
  scene.camera = camera;
  scene.sample_distance_mm = settings.sample_distance_mm;
  scene.effects.cutout_slope = settings.cutout_slope;
  scene.effects.halo = settings.halo;
  scene.effects.halo_width_px = settings.halo_width_px;
  scene.effects.halo_rgb = settings.halo_rgb;
  bool hasFocus = false;
  if (!focus.findings.empty()) {
    importance::FindingImportanceParams params;
    params.focus_tf = preset(resources, "nodule-red");
    params.context_tf = preset(resources, contextPreset);
    params.shaded = settings.shaded;
    params.min_probability = 0.0;  // chosen by the user: every selected finding is focus
    params.focus_min *= settings.focus_importance_scale;
    params.focus_max *= settings.focus_importance_scale;
    params.band_importance.assign(settings.band_importance.begin(), settings.band_importance.end());
    importance::FindingObjects objects = importance::importanceFromFindings(
        focus.findings, dataset.geometry(), params, focus.regions);
    scene.labels = objects.labels;
    scene.objects = std::move(objects.objects);
    for (importance::SceneObject& o : scene.objects) {
      o.focus = o.source.kind == importance::ObjectSource::Kind::Label &&
                o.source.label < importance::kBandLabel0;  // a finding, not a distance band
      if (!o.focus) {
        styleContext(o, settings);
      }
    }
    hasFocus = true;
  } else {
    importance::SceneObject context;
    context.name = ct ? "chest" : "breast";
    context.importance = settings.context_importance;
    context.tf = preset(resources, contextPreset);
    styleContext(context, settings);
    scene.objects.push_back(context);
    if (focus.mask && dataset.mask) {
      scene.labels = dataset.mask;
      importance::SceneObject tumour;
      tumour.name = dataset.mask_name.empty() ? "mask" : dataset.mask_name;
      tumour.source.kind = importance::ObjectSource::Kind::Label;
      tumour.source.label = 0;  // any label of the mask
      tumour.importance = settings.focus_importance_scale;
      tumour.focus = true;
      tumour.tf = preset(resources, ct ? "nodule-red" : "mr-tumour");
      tumour.shaded = settings.shaded;
      scene.objects.push_back(tumour);
      hasFocus = true;
    }
  }
  scene.compositing = hasFocus ? settings.compositing : importance::Compositing::None;
  scene.effects.halo = hasFocus && settings.halo;
  scene.validate();
  return scene;
}

std::vector<int> validFindingIndices(const std::vector<int>& indices, std::size_t count) {
  std::vector<int> out;
  for (const int i : indices) {
    if (i >= 0 && static_cast<std::size_t>(i) < count) {
      out.push_back(i);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Finding> selectFindings(const std::vector<Finding>& findings,
                                    const std::vector<int>& indices) {
  std::vector<Finding> out;
  for (const int i : validFindingIndices(indices, findings.size())) {
    out.push_back(findings[static_cast<std::size_t>(i)]);
  }
  return out;
}

importance::Camera defaultCamera(const Dataset& dataset, int width, int height) {
  if (dataset.modality == "MR") {
    return importance::cameraFromJson(nlohmann::json{{"from", "inferior"}}, dataset.geometry(),
                                      width, height);
  }
  return importance::cameraFromJson(nlohmann::json{{"from", "anterior"}, {"elevation", 10}},
                                    dataset.geometry(), width, height);
}

const std::vector<std::pair<std::string, importance::Compositing>>& compositingChoices() {
  using C = importance::Compositing;
  static const std::vector<std::pair<std::string, C>> choices = {
      {"DVR", C::None},
      {"MImP cylindrical", C::MImPCylindrical},
      {"MImP conical", C::MImPConical},
      {"AImC image space", C::AImCImage},
      {"AImC object space", C::AImCObject},
      {"VPImC local", C::VPImCLocal},
      {"VPImC global", C::VPImCGlobal},
  };
  return choices;
}

const std::vector<std::pair<std::string, importance::Sparseness>>& sparsenessChoices() {
  using S = importance::Sparseness;
  static const std::vector<std::pair<std::string, S>> choices = {
      {"opacity", S::Opacity},        {"opacity + saturation", S::OpacitySaturation},
      {"screen door", S::ScreenDoor}, {"style (contour when sparse)", S::Style},
      {"thinning", S::Thinning},
  };
  return choices;
}

const std::vector<std::pair<std::string, importance::Style>>& styleChoices() {
  using S = importance::Style;
  static const std::vector<std::pair<std::string, S>> choices = {
      {"DVR", S::DVR},
      {"contour", S::Contour},
      {"MIP", S::MIP},
      {"summation", S::Summation},
      {"local MIP", S::LocalMIP},
  };
  return choices;
}

}  // namespace idv::plugin
