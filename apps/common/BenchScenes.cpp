#include "BenchScenes.h"

#include <nlohmann/json.hpp>

#include "idv/importance/SceneJson.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::bench {

importance::Scene thoraxNodulesScene(bool quick, int image,
                                     const std::filesystem::path& resources) {
  phantoms::ThoraxSpec spec;
  if (quick) {
    spec.size = {256, 256, 80};
    spec.spacing_mm = {1.4, 1.4, 4.0};
  }
  spec.effects = phantoms::EffectSpec::parse("noise,pve");
  phantoms::ThoraxPhantom p = phantoms::makeThorax(spec);
  importance::Scene s;
  s.volumes.emplace_back(std::make_shared<const CtVolume>(std::move(p.hu)));
  s.labels = std::make_shared<const LabelVolume>(std::move(p.nodules));
  const auto preset = [&](const char* name) {
    return importance::transferFunctionFromJson(nlohmann::json{{"preset", name}}, resources,
                                                "bench");
  };
  importance::SceneObject chest;
  chest.name = "chest";
  chest.importance = 0.2;
  chest.tf = preset("ct-lung");
  importance::SceneObject nodules;
  nodules.name = "nodules";
  nodules.source.kind = importance::ObjectSource::Kind::Label;
  nodules.importance = 1.0;
  nodules.tf = preset("nodule-red");
  s.objects = {chest, nodules};
  s.sample_distance_mm = 0.7;
  s.camera =
      importance::cameraFromJson(nlohmann::json{{"from", "anterior"}}, s.geometry(), image, image);
  return s;
}

}  // namespace idv::bench
