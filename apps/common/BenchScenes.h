// Scenes the benchmarks share (idv bench and the bench/ programs): the noisy thorax phantom
// with its nodules as focus (ct-lung and nodule-red presets), framed from anterior.
#pragma once

#include <filesystem>

#include "idv/importance/Scene.h"

namespace idv::bench {

/// quick: 256x256x80 at 1.4 x 1.4 x 4 mm; else the default 512x512x160 at 0.7 x 0.7 x 2 mm.
importance::Scene thoraxNodulesScene(bool quick, int image_px,
                                     const std::filesystem::path& resources);

}  // namespace idv::bench
