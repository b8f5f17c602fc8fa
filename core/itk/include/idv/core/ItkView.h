// Zero-copy itk::Image views of idv volumes: the image aliases the volume's buffer (the
// volume must outlive the image) and carries its spacing (mm), origin and direction (LPS).
#pragma once

#include <itkImage.h>
#include <itkImportImageContainer.h>

#include "idv/core/Volume.h"

namespace idv {

template <typename T>
typename itk::Image<T, 3>::Pointer asItkImage(Volume<T>& v) {
  using ImageType = itk::Image<T, 3>;
  const Geometry& g = v.geometry();
  auto image = ImageType::New();
  typename ImageType::SizeType size;
  size[0] = static_cast<itk::SizeValueType>(g.size().x);
  size[1] = static_cast<itk::SizeValueType>(g.size().y);
  size[2] = static_cast<itk::SizeValueType>(g.size().z);
  typename ImageType::IndexType start;
  start.Fill(0);
  image->SetRegions(typename ImageType::RegionType(start, size));
  typename ImageType::SpacingType spacing;
  typename ImageType::PointType origin;
  typename ImageType::DirectionType direction;
  for (unsigned a = 0; a < 3; ++a) {
    spacing[a] = g.spacing()[a];
    origin[a] = g.origin()[a];
    for (unsigned b = 0; b < 3; ++b) {
      direction[a][b] = g.direction()[3 * a + b];
    }
  }
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->GetPixelContainer()->SetImportPointer(v.data(), v.voxelCount(), false);
  return image;
}

/// Geometry of an ITK image (throws GeometryError when it is not usable).
template <typename ImageType>
Geometry geometryOf(const ImageType* image) {
  const auto& region = image->GetLargestPossibleRegion();
  Size3 size{static_cast<std::int64_t>(region.GetSize()[0]),
             static_cast<std::int64_t>(region.GetSize()[1]),
             static_cast<std::int64_t>(region.GetSize()[2])};
  Vec3 spacing{};
  Vec3 origin{};
  Mat3 direction{};
  for (unsigned a = 0; a < 3; ++a) {
    spacing[a] = image->GetSpacing()[a];
    origin[a] = image->GetOrigin()[a];
    for (unsigned b = 0; b < 3; ++b) {
      direction[3 * a + b] = image->GetDirection()[a][b];
    }
  }
  // An image whose region does not start at 0 is shifted so index 0 is its first voxel.
  Geometry g0(size, spacing, origin, direction);
  const auto idx = region.GetIndex();
  const Vec3 first = g0.indexToLps(
      Vec3{static_cast<double>(idx[0]), static_cast<double>(idx[1]), static_cast<double>(idx[2])});
  return {size, spacing, first, direction};
}

}  // namespace idv
