// Turns a scene file's volume and label sources into voxels: phantoms (generated in memory),
// analytic scenes, DICOM folders (through dicom/) and volume files (through ITK IO). Relative
// paths are taken from the scene file's folder.
#pragma once

#include <filesystem>

#include "idv/importance/SceneJson.h"

namespace idv::cli {

/// Fills scene.volumes, scene.labels and scene.camera; throws InputError naming the source.
importance::Scene resolveScene(importance::SceneFile file, const std::filesystem::path& sceneDir);

/// Where transfer-function presets and example scenes live (IDV_RESOURCES overrides).
std::filesystem::path resourceDir();

/// The nodule model the detection uses by default (resourceDir()/detection/nodule-model.json).
std::filesystem::path noduleModelFile();

}  // namespace idv::cli
