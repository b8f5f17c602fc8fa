#include "idv/importance/FindingScene.h"

#include <nlohmann/json.hpp>

#include "idv/importance/SceneJson.h"

namespace idv::importance {

Scene findingScene(std::shared_ptr<const CtVolume> ct, const std::vector<Finding>& findings,
                   const LabelVolume* regions, const std::filesystem::path& resources,
                   const FindingSceneOptions& o) {
  Scene scene;
  scene.volumes.emplace_back(std::move(ct));
  const auto preset = [&](const char* name) {
    return transferFunctionFromJson(nlohmann::json{{"preset", name}}, resources, "finding scene");
  };
  FindingImportanceParams params;
  params.focus_tf = preset("nodule-red");
  params.context_tf = preset("ct-lung");
  params.shaded = true;
  params.min_probability = o.min_probability;
  FindingObjects objects = importanceFromFindings(findings, scene.geometry(), params, regions);
  scene.labels = objects.labels;
  scene.objects = std::move(objects.objects);
  const bool focus = !objects.used.empty();
  scene.compositing = focus ? Compositing::MImPConical : Compositing::None;
  scene.effects.halo = focus;
  scene.effects.halo_width_px = o.halo_width_px;
  scene.effects.labels = focus;
  scene.sample_distance_mm = o.sample_distance_mm;
  scene.camera = cameraFromJson(nlohmann::json{{"from", "anterior"}, {"elevation", 10}},
                                scene.geometry(), o.size, o.size);
  return scene;
}

}  // namespace idv::importance
