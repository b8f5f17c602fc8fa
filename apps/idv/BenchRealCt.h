// `idv bench --real-ct DIR`: the renderer's modes on a real chest CT as a reader meets them in the
// workstation -- the series with its detected findings as focus in two context bands (the scene
// of resources/scenes/thorax-detected.json), lung transfer function, shaded, 512 x 512 -- each
// mode a fresh renderer over an orbit of new views: the first frame (prepare and the first
// view's cast, gradient bricks built where that view needs them) and the steady frames after it.
#pragma once

#include <filesystem>
#include <ostream>

namespace idv::cli {

/// Renders the modes over `views` orbit views of the CT folder `ct`; writes real-ct.csv into
/// `dir` and a markdown section to `md`. Throws InputError when `ct` cannot be loaded.
void benchRealCt(const std::filesystem::path& ct, int views, const std::filesystem::path& dir,
                 std::ostream& md);

}  // namespace idv::cli
