// The scene file (JSON; reference in docs/scene-format.md). Parsing fills everything but the
// voxels: volume and label sources stay JSON for the caller to resolve (the CLI resolves
// phantoms, DICOM folders and volume files), so this module needs neither DICOM nor phantoms.
// Transfer-function presets are read from `<resources>/tf/<name>.json`. Errors name the file
// and the problem (missing object fields, unknown styles, negative or NaN importance, ...).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "idv/importance/FindingImportance.h"
#include "idv/importance/Scene.h"

namespace idv::importance {

struct SceneFile {
  Scene scene;                          ///< volumes and labels empty until resolved
  std::vector<nlohmann::json> volumes;  ///< one source description per volume
  nlohmann::json labels;                ///< null when the scene needs no label volume
  nlohmann::json camera;                ///< the camera block (framing needs the grid)
  /// The "findings" block: where the findings come from ({"detect": true} or {"file": ...});
  /// null when absent. Its importance mapping is parsed into finding_params.
  nlohmann::json findings;
  FindingImportanceParams finding_params;
};

/// Parses `text` (named `where` in errors).
SceneFile parseScene(const std::string& text, const std::string& where,
                     const std::filesystem::path& resources);
SceneFile readSceneFile(const std::filesystem::path& file, const std::filesystem::path& resources);

/// Applies the camera block once the grid is known: explicit position/focal point/up, or
/// framing from a direction ("anterior", "left", ... or [x, y, z]) with azimuth/elevation.
Camera cameraFromJson(const nlohmann::json& camera, const Geometry& grid, int width, int height);

TransferFunction transferFunctionFromJson(const nlohmann::json& j,
                                          const std::filesystem::path& resources,
                                          const std::string& where);

std::string toString(Style s);
std::string toString(Compositing c);

}  // namespace idv::importance
