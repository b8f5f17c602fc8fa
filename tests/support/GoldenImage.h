// Golden-image comparison shared by the renderer and CLI suites: each 8-bit colour channel
// within 6 levels, at most 0.5% of pixels beyond (threading never changes a pixel, compilers
// may round differently). A mismatch reports how many pixels differ and writes <name>-diff.png
// (red: 10x the largest channel difference) and <name>-actual.png into the test's working
// folder. The golden
// is rewritten only on purpose: IDV_UPDATE_GOLDEN=1 copies the actual image over it and skips.
#pragma once

#include <filesystem>
#include <string>

namespace idv::test {

/// Compares the PNG `actual` with tests/golden/<name>.png (gtest assertions).
void expectMatchesGolden(const std::string& name, const std::filesystem::path& actual);

}  // namespace idv::test
