// A rendered image: premultiplied RGBA floats, row 0 at the top, plus PNG output through VTK
// (composited over a background colour, 8 bits per channel).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "idv/importance/Compositing.h"

namespace idv::importance {

struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<Rgba> pixels;  ///< width * height, x fastest

  RgbaImage() = default;
  RgbaImage(int w, int h)
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {}
  /// Pixel index in size_t arithmetic (no int overflow for large images).
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(width) * static_cast<std::size_t>(y);
  }
  Rgba& at(int x, int y) { return pixels[index(x, y)]; }
  [[nodiscard]] const Rgba& at(int x, int y) const { return pixels[index(x, y)]; }
};

/// An opaque image from 8-bit RGB pixels, row-major (w * h * 3 values, as views::paintSlice
/// paints them).
RgbaImage fromRgb8(const std::vector<std::uint8_t>& rgb, int width, int height);

/// Writes `image` over `background` as an 8-bit RGB PNG (atomically); throws InputError.
void writePng(const RgbaImage& image, const std::filesystem::path& file,
              std::array<double, 3> background = {0, 0, 0});

/// Reads an 8-bit PNG written by writePng as opaque RGBA (for golden-image tests).
RgbaImage readPng(const std::filesystem::path& file);

/// Root-mean-square difference over R, G and B in 8-bit units (images of the same size).
inline double rmse8(const RgbaImage& a, const RgbaImage& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double dr = static_cast<double>(a.pixels[i].r - b.pixels[i].r);
    const double dg = static_cast<double>(a.pixels[i].g - b.pixels[i].g);
    const double db = static_cast<double>(a.pixels[i].b - b.pixels[i].b);
    s += dr * dr + dg * dg + db * db;
  }
  return a.pixels.empty() ? 0.0
                          : 255.0 * std::sqrt(s / (3.0 * static_cast<double>(a.pixels.size())));
}

}  // namespace idv::importance
