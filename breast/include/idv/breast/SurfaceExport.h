// Exports a mask's surface as an STL mesh for surgical planning and 3D printing: VTK's discrete
// marching cubes on the label, windowed-sinc smoothing (a band-pass that keeps the volume,
// unlike Laplacian smoothing), normals, then binary STL. Vertices are in patient LPS mm (the
// grid's direction and spacing applied). The file is written to a temporary name and renamed,
// so a failed export never leaves a partial file.
#pragma once

#include <cstdint>
#include <filesystem>

#include "idv/core/LabelVolume.h"

namespace idv::breast {

struct SurfaceOptions {
  int smoothing_iterations = 20;  ///< 0: the raw marching-cubes surface
  double pass_band = 0.1;         ///< windowed-sinc pass band (lower: smoother)
};

struct SurfaceStats {
  std::size_t triangles = 0;
  double area_mm2 = 0.0;
  double enclosed_volume_mm3 = 0.0;  ///< from the divergence theorem over the closed mesh
};

/// Throws InputError when no voxel carries `label` (0: any label) or the file cannot be
/// written (naming it).
SurfaceStats exportSurfaceStl(const LabelVolume& mask, std::uint16_t label,
                              const std::filesystem::path& file,
                              const SurfaceOptions& options = {});

}  // namespace idv::breast
