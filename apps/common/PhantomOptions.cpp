#include "PhantomOptions.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "idv/core/Errors.h"

namespace idv::cli {

namespace {

/// Splits "a<sep>b<sep>c" into three numbers; false unless the whole text is exactly that.
bool splitThree(const std::string& text, char sep, double out[3]) {
  std::size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? text.find(sep, pos) : text.size();
    if (end == std::string::npos || end == pos) {
      return false;
    }
    const std::string part = text.substr(pos, end - pos);
    if (part.find_first_not_of("0123456789.") != std::string::npos) {
      return false;
    }
    try {
      std::size_t used = 0;
      out[i] = std::stod(part, &used);
      if (used != part.size()) {
        return false;
      }
    } catch (...) {
      return false;
    }
    pos = end + 1;
  }
  return true;
}

}  // namespace

Size3 parseSize(const std::string& text) {
  double v[3];
  if (!splitThree(text, 'x', v) || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) ||
      v[2] != std::floor(v[2])) {
    throw InputError("--size '" + text + "': expected NXxNYxNZ, e.g. 512x512x160");
  }
  const Size3 s{static_cast<std::int64_t>(v[0]), static_cast<std::int64_t>(v[1]),
                static_cast<std::int64_t>(v[2])};
  if (s.x < 16 || s.y < 16 || s.z < 4 || s.x > 4096 || s.y > 4096 || s.z > 4096) {
    throw InputError("--size '" + text + "': each side must be 16..4096 (z: 4..4096)");
  }
  return s;
}

Vec3 parseSpacing(const std::string& text) {
  double v[3];
  if (!splitThree(text, ',', v)) {
    throw InputError("--spacing '" + text + "': expected SX,SY,SZ in mm, e.g. 0.7,0.7,2.0");
  }
  const Vec3 s{v[0], v[1], v[2]};
  for (double x : s) {
    if (!(x > 0.05 && x < 50.0)) {
      throw InputError("--spacing '" + text + "': each value must lie in (0.05, 50) mm");
    }
  }
  return s;
}

void applySizeOption(const std::string& text, Size3& size, Vec3& spacing) {
  if (!text.empty()) {
    const Size3 s = parseSize(text);
    spacing = spacingForSameFov(s, size, spacing);
    size = s;
  }
}

Vec3 spacingForSameFov(Size3 size, Size3 d, Vec3 ds) {
  return {ds[0] * static_cast<double>(d.x) / static_cast<double>(size.x),
          ds[1] * static_cast<double>(d.y) / static_cast<double>(size.y),
          ds[2] * static_cast<double>(d.z) / static_cast<double>(size.z)};
}

}  // namespace idv::cli
