#include "idv/importance/Scene.h"

#include <algorithm>
#include <cmath>

#include "idv/core/Errors.h"

namespace idv::importance {

const Geometry& Scene::geometry() const {
  if (volumes.empty()) {
    throw InputError("scene: no volume");
  }
  return std::visit([](const auto& v) -> const Geometry& { return v->geometry(); },
                    volumes.front());
}

void Scene::validate() const {
  const Geometry& g = geometry();
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    const bool null = std::visit([](const auto& v) { return v == nullptr; }, volumes[i]);
    if (null) {
      throw InputError("scene: volume " + std::to_string(i) + " is missing");
    }
    const Geometry& gi =
        std::visit([](const auto& v) -> const Geometry& { return v->geometry(); }, volumes[i]);
    if (!gi.sameGrid(g, 1e-3)) {
      throw InputError("scene: volume " + std::to_string(i) + " is not on the grid of volume 0");
    }
  }
  if (objects.empty()) {
    throw InputError("scene: no objects");
  }
  if (objects.size() > 250) {
    throw InputError("scene: at most 250 objects");
  }
  for (const SceneObject& o : objects) {
    if (!std::isfinite(o.importance) || o.importance < 0.0) {
      throw InputError("scene: object '" + o.name + "' has importance " +
                       std::to_string(o.importance) + "; importance must be finite and >= 0");
    }
    if (o.volume < 0 || o.volume >= static_cast<int>(volumes.size())) {
      throw InputError("scene: object '" + o.name + "' samples volume " + std::to_string(o.volume) +
                       ", which does not exist");
    }
    if (o.source.kind == ObjectSource::Kind::Label &&
        (labels == nullptr || !labels->geometry().sameGrid(g, 1e-3))) {
      throw InputError("scene: object '" + o.name + "' needs a label volume on the scene's grid");
    }
    if (!(o.summation_length_mm >= 0.0) || !std::isfinite(o.summation_length_mm) ||
        (!std::isnan(o.summation_lo) && !std::isnan(o.summation_hi) &&
         !(o.summation_hi > o.summation_lo))) {
      throw InputError("scene: object '" + o.name +
                       "': summation needs hi > lo and a length >= 0 (0: the volume's extent)");
    }
  }
  if (!(sample_distance_mm > 0.0) || !std::isfinite(sample_distance_mm)) {
    throw InputError("scene: sample distance must be positive");
  }
  // Finer than 1/100 of a voxel buys nothing and, in float ray parameters, can stop a ray
  // from advancing at all.
  const double finest = 0.01 * std::min({g.spacing()[0], g.spacing()[1], g.spacing()[2]});
  if (sample_distance_mm < finest) {
    throw InputError("scene: sample distance " + std::to_string(sample_distance_mm) +
                     " mm is below 1/100 of the smallest voxel spacing (" + std::to_string(finest) +
                     " mm)");
  }
  if (!(effects.cutout_slope > 0.0)) {
    throw InputError("scene: cut-out slope must be positive");
  }
  camera.validate();
}

std::vector<int> Scene::focusObjects() const {
  std::vector<int> flagged;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].focus) {
      flagged.push_back(static_cast<int>(i));
    }
  }
  if (!flagged.empty()) {
    return flagged;
  }
  double best = -1.0;
  for (const auto& o : objects) {
    best = std::max(best, o.importance);
  }
  std::vector<int> top;
  bool anyLower = false;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].importance == best) {
      top.push_back(static_cast<int>(i));
    } else {
      anyLower = true;
    }
  }
  return anyLower ? top : std::vector<int>{};  // all equal: nothing stands out as focus
}

}  // namespace idv::importance
