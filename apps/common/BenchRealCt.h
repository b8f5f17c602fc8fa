// `idv bench --real-ct DIR`: the renderer's modes on a real chest CT as a reader meets them in the
// workstation -- the series with its detected findings as focus in two context bands (the scene
// of resources/scenes/thorax-detected.json), lung transfer function, shaded, 512 x 512 -- each
// mode a fresh renderer over an orbit of new views: the first frame (prepare and the first
// view's cast, gradient bricks built where that view needs them) and the steady frames after it.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace idv::cli {

/// One mode's frames over the orbit (ms; samples per steady frame, medians).
struct RealCtRow {
  std::string name;
  double first_ms = 0.0;
  double steady_ms = 0.0;
  double samples = 0.0;
  double samples_cut = 0.0;
};

/// Renders the modes over `views` orbit views of the CT folder `ct` (plain DVR first); writes
/// real-ct.csv into `dir` and a markdown section to `md`, and returns the rows. Throws
/// InputError when `ct` cannot be loaded.
std::vector<RealCtRow> benchRealCt(const std::filesystem::path& ct, int views,
                                   const std::filesystem::path& dir, std::ostream& md);

}  // namespace idv::cli
