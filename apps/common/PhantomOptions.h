// Parsing of the phantom grid options shared by `idv phantom` and `idv demo`.
#pragma once

#include <string>

#include "idv/core/Vec3.h"

namespace idv::cli {

/// "512x512x160" -> Size3; throws InputError on anything else.
Size3 parseSize(const std::string& text);
/// "0.7,0.7,2.0" -> Vec3 (mm); throws InputError on anything else.
Vec3 parseSpacing(const std::string& text);
/// Spacing that keeps the field of view of (defaultSize, defaultSpacing) on a new grid size.
Vec3 spacingForSameFov(Size3 size, Size3 defaultSize, Vec3 defaultSpacing);
/// A non-empty "NXxNYxNZ" replaces `size` and scales `spacing` to keep the field of view.
void applySizeOption(const std::string& text, Size3& size, Vec3& spacing);

}  // namespace idv::cli
