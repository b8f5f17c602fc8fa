#include "idv/detection/BallMorphology.h"

#include <itkBinaryBallStructuringElement.h>

#include <algorithm>
#include <vector>

#include "idv/core/Parallel.h"
#include "idv/detection/IndexBox.h"

namespace idv::detection {
namespace {

/// The offsets of ITK's ball element of this radius, taken from ITK's own element so that the
/// shape is ITK's to the voxel.
std::vector<Index3> ballOffsets(const Index3& radius) {
  using Element = itk::BinaryBallStructuringElement<std::uint8_t, 3>;
  Element element;
  Element::SizeType r;
  r[0] = static_cast<itk::SizeValueType>(radius.i);
  r[1] = static_cast<itk::SizeValueType>(radius.j);
  r[2] = static_cast<itk::SizeValueType>(radius.k);
  element.SetRadius(r);
  element.CreateStructuringElement();
  std::vector<Index3> out;
  for (itk::SizeValueType n = 0; n < element.Size(); ++n) {
    if (element[n] != 0) {
      const auto o = element.GetOffset(n);
      out.push_back({o[0], o[1], o[2]});
    }
  }
  return out;
}

bool inside(const Size3& n, std::int64_t i, std::int64_t j, std::int64_t k) {
  return i >= 0 && j >= 0 && k >= 0 && i < n.x && j < n.y && k < n.z;
}

}  // namespace

Volume<std::uint8_t> erodeBall(const Volume<std::uint8_t>& mask, const Index3& radius) {
  const std::vector<Index3> ball = ballOffsets(radius);
  const Size3 n = mask.size();
  Volume<std::uint8_t> out(mask.geometry(), 0);
  parallelFor(std::int64_t{0}, n.z, [&](std::int64_t k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        if (mask.at(i, j, k) == 0) {
          continue;
        }
        bool keep = true;
        for (const Index3& d : ball) {
          const std::int64_t a = i + d.i;
          const std::int64_t b = j + d.j;
          const std::int64_t c = k + d.k;
          if (inside(n, a, b, c) && mask.at(a, b, c) == 0) {
            keep = false;
            break;
          }
        }
        out.at(i, j, k) = keep ? 1 : 0;
      }
    }
  });
  return out;
}

Volume<std::uint8_t> dilateBall(const Volume<std::uint8_t>& mask, const Index3& radius) {
  const Size3 n = mask.size();
  Volume<std::uint8_t> out(mask.geometry(), 0);
  IndexBox box{{n.x, n.y, n.z}, {0, 0, 0}};
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        if (mask.at(i, j, k) != 0) {
          box.lo = {std::min(box.lo.i, i), std::min(box.lo.j, j), std::min(box.lo.k, k)};
          box.hi = {std::max(box.hi.i, i + 1), std::max(box.hi.j, j + 1),
                    std::max(box.hi.k, k + 1)};
        }
      }
    }
  }
  if (box.empty()) {
    return out;
  }
  box = box.grown(radius, n);
  const std::vector<Index3> ball = ballOffsets(radius);  // symmetric: gather = scatter
  parallelFor(box.lo.k, box.hi.k, [&](std::int64_t k) {
    for (std::int64_t j = box.lo.j; j < box.hi.j; ++j) {
      for (std::int64_t i = box.lo.i; i < box.hi.i; ++i) {
        for (const Index3& d : ball) {
          const std::int64_t a = i + d.i;
          const std::int64_t b = j + d.j;
          const std::int64_t c = k + d.k;
          if (inside(n, a, b, c) && mask.at(a, b, c) != 0) {
            out.at(i, j, k) = 1;
            break;
          }
        }
      }
    }
  });
  return out;
}

}  // namespace idv::detection
