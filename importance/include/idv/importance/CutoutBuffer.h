// The cut-out depth buffer (thesis Sec. 4.4): from the focus footprint (per pixel the last-hit
// depth of the focus, +inf elsewhere) a 2D vector distance transform finds for every pixel its
// nearest footprint pixel; outside the footprint the cut depth is e_i = e_max - d_i / s_c
// (Eq. 4.2; d_i in mm on the image plane at depth e_max, e_max the deepest last hit of the
// footprint component the nearest pixel belongs to, so separate foci get separate cones);
// inside, e_i is the pixel's own last hit; cylindrical cuts stop at the footprint. The unit
// vector to the nearest footprint pixel gives the wall normal.
#pragma once

#include <limits>
#include <vector>

#include "idv/importance/Camera.h"

namespace idv::importance {

struct FootprintDepth {
  int width = 0;
  int height = 0;
  std::vector<float> last_hit;    ///< mm along the ray; +inf where no focus
  std::vector<float> importance;  ///< importance of the focus hit (0 where none)
};

struct CutoutBuffer {
  int width = 0;
  int height = 0;
  std::vector<float> depth;        ///< e_i (mm); -inf: nothing is cut on this ray
  std::vector<float> importance;   ///< samples of objects less important than this are cut
  std::vector<float> distance_px;  ///< d_i in pixels to the nearest footprint pixel (inf if none)
  std::vector<float> dir_x,
      dir_y;  ///< unit image-plane vector from the footprint (x right, y down)

  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(width) * static_cast<std::size_t>(y);
  }
};

/// Temporaries of buildCutout, kept by a caller that builds one buffer per frame so their
/// memory is reused instead of allocated (and faulted in) again.
struct CutoutWorkspace {
  std::vector<bool> seed;
  std::vector<int> nearest, row, component, stack;
  std::vector<float> componentMax;
  std::vector<double> componentPixelMm;
  std::vector<float> rowSum, rowCount;  ///< the brick cut's smoothing: per-row box sums
};

/// Exact Euclidean nearest-seed transform (separable, Felzenszwalb-Huttenlocher; rows and
/// columns in parallel): per pixel the index of the nearest pixel where `seed` is true (one of
/// them on ties), -1 if there is none.
std::vector<int> nearestSeed(int width, int height, const std::vector<bool>& seed);
/// The same into `nearest`, with `row` as scratch (both resized as needed).
void nearestSeed(int width, int height, const std::vector<bool>& seed, std::vector<int>& nearest,
                 std::vector<int>& row);

/// Builds the buffer. conical = false gives the cylindrical cut (footprint only).
CutoutBuffer buildCutout(const FootprintDepth& footprint, const Camera& camera, bool conical,
                         double slope);
/// The same into `out`, reusing its and the workspace's memory.
void buildCutout(const FootprintDepth& footprint, const Camera& camera, bool conical, double slope,
                 CutoutBuffer& out, CutoutWorkspace& work);

}  // namespace idv::importance
