#include "idv/importance/LabelDrawing.h"

#include <vtkFreeTypeTools.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkStdString.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

namespace idv::importance {
namespace {

constexpr Rgba kLeader{0.95f, 0.9f, 0.45f, 1.0f};
constexpr int kDpi = 72;  // FreeType's points are pixels at 72 dpi

void textProperty(vtkTextProperty* p) {
  p->SetFontFamilyToArial();
  p->SetFontSize(kLabelFontPx);
  p->SetColor(1.0, 1.0, 1.0);
  p->SetOpacity(1.0);
  p->SetJustificationToLeft();
  p->SetVerticalJustificationToBottom();
}

/// `c` (premultiplied, coverage `a`) over the pixel at (x, y), when inside the image.
void over(RgbaImage& image, int x, int y, const Rgba& c, float a) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || a <= 0.0f) {
    return;
  }
  Rgba& p = image.at(x, y);
  const float k = 1.0f - c.a * a;
  p = {c.r * a + p.r * k, c.g * a + p.g * k, c.b * a + p.b * k, c.a * a + p.a * k};
}

/// An anti-aliased line one pixel wide: per step along the major axis, the two pixels across it
/// share the coverage by distance (Wu's algorithm).
void line(RgbaImage& image, double x0, double y0, double x1, double y1, const Rgba& c) {
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  const bool steep = std::abs(dy) > std::abs(dx);
  const double length = std::max(std::abs(dx), std::abs(dy));
  if (length < 1e-9) {
    over(image, static_cast<int>(std::lround(x0)), static_cast<int>(std::lround(y0)), c, 1.0f);
    return;
  }
  const auto steps = static_cast<int>(std::ceil(length));
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    const double x = x0 + t * dx;
    const double y = y0 + t * dy;
    const double across = steep ? x : y;
    const double base = std::floor(across);
    const auto f = static_cast<float>(across - base);
    const auto b = static_cast<int>(base);
    if (steep) {
      const auto yy = static_cast<int>(std::lround(y));
      over(image, b, yy, c, 1.0f - f);
      over(image, b + 1, yy, c, f);
    } else {
      const auto xx = static_cast<int>(std::lround(x));
      over(image, xx, b, c, 1.0f - f);
      over(image, xx, b + 1, c, f);
    }
  }
}

}  // namespace

TextSize labelTextSize() {
  return [](const std::string& text) -> std::array<double, 2> {
    vtkNew<vtkTextProperty> p;
    textProperty(p);
    int box[4] = {0, 0, 0, 0};
    if (text.empty() || !vtkFreeTypeTools::GetInstance()->GetBoundingBox(
                            p.GetPointer(), vtkStdString(text), kDpi, box)) {
      return {2.0 * kLabelPaddingPx, 2.0 * kLabelPaddingPx + kLabelFontPx};
    }
    return {static_cast<double>(box[1] - box[0] + 1) + 2.0 * kLabelPaddingPx,
            static_cast<double>(box[3] - box[2] + 1) + 2.0 * kLabelPaddingPx};
  };
}

void drawLabels(RgbaImage& image, const std::vector<PlacedLabel>& labels) {
  vtkNew<vtkTextProperty> p;
  textProperty(p);
  vtkFreeTypeTools* ft = vtkFreeTypeTools::GetInstance();
  ft->ScaleToPowerTwoOff();
  for (const PlacedLabel& l : labels) {
    line(image, l.anchor_x, l.anchor_y, l.leader_x, l.leader_y, kLeader);
    for (int dy = -1; dy <= 1; ++dy) {  // the centre's dot
      for (int dx = -1; dx <= 1; ++dx) {
        over(image, static_cast<int>(std::lround(l.anchor_x)) + dx,
             static_cast<int>(std::lround(l.anchor_y)) + dy, kLeader, 1.0f);
      }
    }
    const auto x0 = static_cast<int>(std::lround(l.box_x));
    const auto y0 = static_cast<int>(std::lround(l.box_y));
    const auto w = static_cast<int>(std::lround(l.box_w));
    const auto h = static_cast<int>(std::lround(l.box_h));
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) {
        const bool edge = y == y0 || y == y0 + h - 1 || x == x0 || x == x0 + w - 1;
        over(image, x, y, edge ? kLeader : Rgba{0.0f, 0.0f, 0.0f, 1.0f}, edge ? 0.9f : 0.6f);
      }
    }
    vtkNew<vtkImageData> text;
    int dims[2] = {0, 0};
    if (l.text.empty() ||
        !ft->RenderString(p.GetPointer(), vtkStdString(l.text), kDpi, text.GetPointer(), dims)) {
      continue;
    }
    int extent[6];
    text->GetExtent(extent);
    const int tw = extent[1] - extent[0] + 1;
    const int th = extent[3] - extent[2] + 1;
    const int comps = text->GetNumberOfScalarComponents();
    const auto* px = static_cast<const unsigned char*>(text->GetScalarPointer());
    const int pad = static_cast<int>(kLabelPaddingPx);
    for (int ty = 0; ty < std::min(th, dims[1]); ++ty) {
      for (int tx = 0; tx < std::min(tw, dims[0]); ++tx) {
        const unsigned char* q = px + static_cast<std::ptrdiff_t>((ty * tw + tx) * comps);
        const float a = comps == 4 ? static_cast<float>(q[3]) / 255.0f : 1.0f;
        // VTK's rows run up: the text's top row is the last.
        over(image, x0 + pad + tx, y0 + pad + (dims[1] - 1 - ty), Rgba{1.0f, 1.0f, 1.0f, 1.0f}, a);
      }
    }
  }
}

}  // namespace idv::importance
