#include "idv/plugin/WorkstationScene.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "idv/breast/KineticMap.h"
#include "idv/breast/Subtraction.h"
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

/// The early subtraction's context: clear below the enhancement range, rising to 0.25 opacity
/// per mm at its top, in `rgb` (grey-white for the plain subtraction).
importance::TransferFunction subtractionTf(const DceImages& im, const std::array<double, 3>& rgb) {
  const double lo = im.enhancement_lo;
  const double hi = std::max(im.enhancement_hi, lo + 1.0);
  return importance::TransferFunction({{lo, rgb[0], rgb[1], rgb[2], 0.0},
                                       {lo + 0.3 * (hi - lo), rgb[0], rgb[1], rgb[2], 0.04},
                                       {hi, rgb[0], rgb[1], rgb[2], 0.25}},
                                      1.0);
}

/// The value at fraction q (0..1) of the sorted positive values; 0 when there are none.
double positivePercentile(std::vector<float> positive, double q) {
  if (positive.empty()) {
    return 0.0;
  }
  const auto n = static_cast<std::size_t>(q * static_cast<double>(positive.size() - 1));
  std::nth_element(positive.begin(), positive.begin() + static_cast<std::ptrdiff_t>(n),
                   positive.end());
  return static_cast<double>(positive[n]);
}

}  // namespace

DceImages dceImages(const breast::DceSeries& dce) {
  if (dce.phases.size() < 2) {
    throw InputError("workstation: a subtraction needs a pre-contrast and a later phase");
  }
  DceImages im;
  auto sub = std::make_shared<FloatVolume>(breast::subtraction(dce, 1));
  std::vector<float> positive;
  for (const float v : sub->voxels()) {
    if (v > 0.0F) {
      positive.push_back(v);
    }
  }
  // Unenhanced tissue is noise about 0: its positive half has the median 0.674 sigma (half-normal;
  // enhancing voxels are a few percent and move it little). Clear below 3 sigma.
  im.enhancement_lo = 3.0 * positivePercentile(positive, 0.5) / 0.674;
  im.enhancement_hi = positivePercentile(std::move(positive), 0.999);
  im.subtraction = std::move(sub);
  if (dce.phases.size() >= 3) {
    im.kinetic_map = std::make_shared<const LabelVolume>(breast::kineticMap(dce));
  }
  return im;
}

importance::Scene buildWorkstationScene(const Dataset& dataset, std::size_t phase,
                                        const RenderSettings& settings, const FocusChoice& focus,
                                        const std::filesystem::path& resources,
                                        const importance::Camera& camera, const DceContext* dce) {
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
    const bool dceContext = !ct && dce != nullptr && dce->kind != DceContextKind::Phase;
    const bool kinetic = dceContext && dce->kind == DceContextKind::KineticMap;
    if (dceContext && !dce->images) {
      throw InputError("workstation: the DCE context needs the study's early subtraction");
    }
    if (kinetic && !dce->images->kinetic_map) {
      throw InputError("workstation: the kinetic map needs a study of at least 3 phases");
    }
    importance::SceneObject context;
    context.name = ct ? "chest" : "breast";
    context.importance = settings.context_importance;
    context.tf = preset(resources, contextPreset);
    styleContext(context, settings);
    std::shared_ptr<LabelVolume> combined;  // tumour 1, kinetic classes 2..4
    const bool tumour = focus.mask && dataset.mask;
    if (dceContext) {
      scene.volumes.emplace_back(dce->images->subtraction);
    }
    if (dceContext && !kinetic) {  // in kinetic colours the breast stays its phase: anatomy
      context.volume = 1;
      context.name = "breast (early subtraction)";
      context.tf = subtractionTf(*dce->images, {0.85, 0.85, 0.8});
    }
    scene.objects.push_back(context);
    if (kinetic) {
      const LabelVolume& k = *dce->images->kinetic_map;
      combined = std::make_shared<LabelVolume>(dataset.geometry());
      const std::uint16_t* kv = k.voxels().data();
      const std::uint16_t* mv = tumour ? dataset.mask->voxels().data() : nullptr;
      std::uint16_t* out = combined->voxels().data();
      for (std::size_t v = 0; v < combined->voxels().voxelCount(); ++v) {
        out[v] = mv != nullptr && mv[v] != 0 ? 1
                 : kv[v] != 0                ? static_cast<std::uint16_t>(1 + kv[v])
                                             : 0;
      }
      for (const LabelInfo& info : k.labels()) {
        importance::SceneObject o = context;
        o.name = info.name + " enhancement";
        o.volume = 1;  // the subtraction
        o.source.kind = importance::ObjectSource::Kind::Label;
        o.source.label = static_cast<std::uint16_t>(1 + info.id);
        o.tf = subtractionTf(*dce->images,
                             {info.rgb[0] / 255.0, info.rgb[1] / 255.0, info.rgb[2] / 255.0});
        scene.objects.push_back(o);
      }
      scene.labels = combined;
    }
    if (tumour) {
      if (!combined) {
        scene.labels = dataset.mask;
      }
      importance::SceneObject t;
      t.name = dataset.mask_name.empty() ? "mask" : dataset.mask_name;
      t.source.kind = importance::ObjectSource::Kind::Label;
      t.source.label = combined ? 1 : 0;  // 0: any label of the mask
      t.importance = settings.focus_importance_scale;
      t.focus = true;
      t.tf = preset(resources, ct ? "nodule-red" : "mr-tumour");
      t.shaded = settings.shaded;
      scene.objects.push_back(t);
      hasFocus = true;
    }
  }
  scene.compositing = hasFocus ? settings.compositing : importance::Compositing::None;
  scene.effects.halo = hasFocus && settings.halo;
  scene.effects.labels = hasFocus && settings.labels;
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
