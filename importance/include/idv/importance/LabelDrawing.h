// Draws laid-out labels (LabelLayout.h) into a rendered image: the leader as an anti-aliased
// line from a dot on the object's centre to the box, the box dark and half transparent, the
// text white, rasterised by VTK's FreeType tools (no window, no OpenGL). Pixels, y down.
#pragma once

#include <vector>

#include "idv/importance/Image.h"
#include "idv/importance/LabelLayout.h"

namespace idv::importance {

inline constexpr int kLabelFontPx = 14;
inline constexpr double kLabelPaddingPx = 3.0;

/// The box (text plus padding) a label's text needs at kLabelFontPx, as drawLabels draws it.
TextSize labelTextSize();

/// Composites the labels over `image` (premultiplied RGBA), clipped to it.
void drawLabels(RgbaImage& image, const std::vector<PlacedLabel>& labels);

}  // namespace idv::importance
