// Where idv's resources live (transfer-function presets, example scenes, the nodule model):
// $IDV_RESOURCES when set; else <prefix>/share/idv beside the running program
// (<prefix>/bin/<program>, an install, or a plugin loaded by it); else the source tree's
// resources/ (a build tree).
#pragma once

#include <filesystem>

namespace idv {

std::filesystem::path resourceDir();

}  // namespace idv
