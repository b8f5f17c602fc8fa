#include "GoldenImage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include "idv/importance/Image.h"

namespace idv::test {

namespace fs = std::filesystem;

void expectMatchesGolden(const std::string& name, const fs::path& actual) {
  const fs::path golden = fs::path(IDV_SOURCE_DIR) / "tests" / "golden" / (name + ".png");
  if (std::getenv("IDV_UPDATE_GOLDEN") != nullptr) {
    fs::copy_file(actual, golden, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "golden image " << golden << " regenerated";
  }
  ASSERT_TRUE(fs::exists(golden)) << golden
                                  << " missing; run with IDV_UPDATE_GOLDEN=1 to create it";
  const importance::RgbaImage a = importance::readPng(actual);
  const importance::RgbaImage g = importance::readPng(golden);
  ASSERT_EQ(a.width, g.width) << name;
  ASSERT_EQ(a.height, g.height) << name;
  importance::RgbaImage diff(a.width, a.height);
  int bad = 0;
  float worst = 0.0F;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const float d =
        std::max({std::abs(a.pixels[i].r - g.pixels[i].r), std::abs(a.pixels[i].g - g.pixels[i].g),
                  std::abs(a.pixels[i].b - g.pixels[i].b)});
    diff.pixels[i] = {std::min(1.0F, 10.0F * d), 0.0F, 0.0F, 1.0F};
    worst = std::max(worst, d);
    bad += d * 255.0F > 6.0F ? 1 : 0;
  }
  // Beside the test's working folder, which outlives a test's temporary folders.
  const fs::path diffPng = fs::current_path() / (name + "-diff.png");
  if (bad > 0) {
    importance::writePng(diff, diffPng);
    const fs::path kept = fs::current_path() / (name + "-actual.png");
    std::error_code ec;
    if (!fs::equivalent(actual, kept, ec)) {
      fs::copy_file(actual, kept, fs::copy_options::overwrite_existing, ec);
    }
  }
  EXPECT_LE(bad, static_cast<int>(0.005 * static_cast<double>(a.pixels.size())))
      << name << ": " << bad << " of " << a.pixels.size() << " pixels differ by more than 6/255 "
      << "(largest " << std::lround(worst * 255.0F) << "/255); diff image " << diffPng;
}

}  // namespace idv::test
