#include "idv/report/KeyImages.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "idv/importance/FindingScene.h"
#include "idv/importance/Image.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/views/SliceCursor.h"
#include "idv/views/SliceImage.h"

namespace idv::report {
namespace {

/// Pixel coordinates of an LPS point on a frame (right and down are per-pixel steps).
std::array<double, 2> pixelOf(const views::SliceFrame& f, const Vec3& p) {
  const Vec3 d = p - f.origin;
  return {dot(d, f.right) / dot(f.right, f.right), dot(d, f.down) / dot(f.down, f.down)};
}

void drawLine(importance::RgbaImage& img, const std::array<double, 2>& a,
              const std::array<double, 2>& b, const importance::Rgba& colour) {
  const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * len)));
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    const int x = static_cast<int>(std::lround(a[0] + t * (b[0] - a[0])));
    const int y = static_cast<int>(std::lround(a[1] + t * (b[1] - a[1])));
    if (x >= 0 && y >= 0 && x < img.width && y < img.height) {
      img.at(x, y) = colour;
    }
  }
}

}  // namespace

void writeAxialKeyImage(const CtVolume& ct, const LabelVolume& regions, const Finding& f,
                        const std::filesystem::path& png) {
  const double pixel = 0.5;
  const double fov = std::max(60.0, 4.0 * f.long_axis.length_mm);
  const int n = static_cast<int>(std::lround(fov / pixel));
  const Vec3 centre = f.long_axis.length_mm > 0.0
                          ? 0.5 * (f.long_axis.from_lps + f.long_axis.to_lps)
                          : f.center_lps;
  // An axial frame centred on the nodule: LPS x to the right of the screen is the patient's
  // left as radiologists view it (patient's right on the screen's left).
  views::SliceFrame frame;
  frame.orientation = views::SliceOrientation::Axial;
  frame.right = {pixel, 0.0, 0.0};
  frame.down = {0.0, pixel, 0.0};
  frame.normal = {0.0, 0.0, 1.0};
  frame.width = n;
  frame.height = n;
  frame.origin = centre - (0.5 * (n - 1)) * frame.right - (0.5 * (n - 1)) * frame.down;
  const views::WindowLevel lung = views::ctWindowPresets().front();
  const std::vector<std::uint16_t> labels = views::resliceLabels(regions, frame);
  const std::vector<std::uint8_t> rgb =
      views::paintSlice(views::resliceValues(ct, frame), lung, &labels, &regions, 0.25);
  importance::RgbaImage img = importance::fromRgb8(rgb, n, n);
  if (f.long_axis.length_mm > 0.0) {
    drawLine(img, pixelOf(frame, f.long_axis.from_lps), pixelOf(frame, f.long_axis.to_lps),
             {1.0F, 0.9F, 0.1F, 1.0F});
  }
  if (f.short_axis.length_mm > 0.0) {
    drawLine(img, pixelOf(frame, f.short_axis.from_lps), pixelOf(frame, f.short_axis.to_lps),
             {0.1F, 0.9F, 1.0F, 1.0F});
  }
  importance::writePng(img, png);
}

void writeImportanceView(const CtVolume& ct, const LabelVolume& regions,
                         const std::vector<Finding>& findings,
                         const std::filesystem::path& resources, const std::filesystem::path& png) {
  // The renderer keeps the volume; a copy (the report runs once, the CT stays the caller's).
  const auto volume = std::make_shared<const CtVolume>(ct.clone());
  std::vector<Finding> focus = findings;
  for (Finding& f : focus) {
    f.probability = 1.0;  // reported: the reader's nodules, all of the highest importance
  }
  importance::FindingSceneOptions options;
  options.min_probability = 0.0;
  options.sample_distance_mm = 0.8;
  options.halo_width_px = 4.0;
  importance::Scene scene = importance::findingScene(volume, focus, &regions, resources, options);
  // Labelled with what the report states: the id and the long axis (the reader's nodules carry
  // no detection probability worth printing).
  for (importance::SceneObject& o : scene.objects) {
    for (const Finding& f : findings) {
      if (o.focus && o.name == f.id) {
        char text[64];
        std::snprintf(text, sizeof text, "%s  %.1f mm", f.id.c_str(),
                      f.long_axis.length_mm > 0.0 ? f.long_axis.length_mm : f.diameter_mm);
        o.annotation = text;
      }
    }
  }
  importance::Renderer renderer(scene);
  importance::writePng(renderer.render(), png);
}

}  // namespace idv::report
