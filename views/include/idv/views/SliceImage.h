// The pictures the slice viewers paint: a volume resliced on a view's plane (VTK
// vtkImageReslice, trilinear, in the volume's index space so oblique grids come out right),
// then window/level to 8-bit grey, with an optional label overlay. Values in the volume's units
// (HU for CT); window centre and width in the same units.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/views/SliceCursor.h"

namespace idv::views {

struct WindowLevel {
  std::string name;
  double center = 40.0;
  double width = 400.0;
};

/// Lung 1500/-600, Mediastinum 350/50, Bone 1800/400, Soft tissue 400/40 (width/centre, HU).
std::vector<WindowLevel> ctWindowPresets();

/// MR: the window spanning the lo..hi percentiles of the non-zero voxels.
WindowLevel percentileWindow(const Volume<float>& volume, double lo_pct = 1.0,
                             double hi_pct = 99.0);

/// A thick slab along the view's normal, centred on its plane: maximum (MIP: vessels stay
/// tubes, nodules blobs), minimum (MinIP: airways, emphysema) or mean intensity of samples at
/// most one voxel apart along the normal (in index space, so oblique and anisotropic grids come
/// out right). thickness_mm 0: the plain slice.
enum class SlabMode { Mip, MinIp, Mean };
struct Slab {
  double thickness_mm = 0.0;
  SlabMode mode = SlabMode::Mip;
};
std::string_view toString(SlabMode m);
/// "mip", "minip", "mean"; nullopt for anything else.
std::optional<SlabMode> slabModeFromString(std::string_view s);
/// Samples along the normal a slab takes on this grid (1 for a plain slice).
int slabSamples(const Geometry& grid, const SliceFrame& frame, const Slab& slab);

/// Values (volume units) of the view's pixels, row-major; `outside` beyond the volume.
std::vector<float> resliceValues(const CtVolume& volume, const SliceFrame& frame,
                                 float outside = -1024.0F, const Slab& slab = {});
std::vector<float> resliceValues(const Volume<float>& volume, const SliceFrame& frame,
                                 float outside = 0.0F, const Slab& slab = {});

/// Nearest-neighbour labels of the view's pixels (0 outside).
std::vector<std::uint16_t> resliceLabels(const LabelVolume& labels, const SliceFrame& frame);

/// RGB8 pixels: grey from the window, labels blended in their colours with `opacity`.
std::vector<std::uint8_t> paintSlice(const std::vector<float>& values, const WindowLevel& window,
                                     const std::vector<std::uint16_t>* labels = nullptr,
                                     const LabelVolume* label_info = nullptr, double opacity = 0.4);

}  // namespace idv::views
