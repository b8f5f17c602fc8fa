// The lung mask's erosion and dilation by a ball, computed directly, against ITK's
// BinaryErodeImageFilter / BinaryDilateImageFilter with a BinaryBallStructuringElement on the
// same masks: every voxel equal, for the flat in-plane radii the trachea removal uses and a 3D
// one, on a mask whose objects touch the grid's border (ITK's boundary conventions).
#include <gtest/gtest.h>
#include <itkBinaryBallStructuringElement.h>
#include <itkBinaryDilateImageFilter.h>
#include <itkBinaryErodeImageFilter.h>

#include <cstdint>
#include <random>

#include "idv/core/ItkView.h"
#include "idv/detection/BallMorphology.h"

namespace idv::detection {
namespace {

using Mask = Volume<std::uint8_t>;
using MaskImage = itk::Image<std::uint8_t, 3>;
using Element = itk::BinaryBallStructuringElement<std::uint8_t, 3>;

template <typename Filter>
Mask withItk(const Mask& mask, const Index3& radius) {
  const Element::SizeType size = {{static_cast<itk::SizeValueType>(radius.i),
                                   static_cast<itk::SizeValueType>(radius.j),
                                   static_cast<itk::SizeValueType>(radius.k)}};
  Element element;
  element.SetRadius(size);
  element.CreateStructuringElement();
  Mask in = mask.clone();
  auto filter = Filter::New();
  filter->SetInput(asItkImage(in));
  filter->SetKernel(element);
  filter->SetForegroundValue(1);
  filter->SetBackgroundValue(0);
  filter->Update();
  Mask out(mask.geometry());
  std::copy_n(filter->GetOutput()->GetBufferPointer(), out.voxelCount(), out.data());
  return out;
}

/// Blobs of random radius (some cut by the border) with salt noise, 0 / 1.
Mask blobs(std::uint32_t seed) {
  const Geometry g({40, 36, 18}, {1.4, 1.4, 1.25}, {0.0, 0.0, 0.0});
  Mask m(g, 0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int b = 0; b < 12; ++b) {
    const double ci = u(rng) * 40.0;
    const double cj = u(rng) * 36.0;
    const double ck = u(rng) * 18.0;
    const double r = 1.0 + 5.0 * u(rng);
    for (std::int64_t k = 0; k < 18; ++k) {
      for (std::int64_t j = 0; j < 36; ++j) {
        for (std::int64_t i = 0; i < 40; ++i) {
          const double d2 = (i - ci) * (i - ci) + (j - cj) * (j - cj) + (k - ck) * (k - ck);
          if (d2 <= r * r) {
            m.at(i, j, k) = 1;
          }
        }
      }
    }
  }
  for (std::size_t v = 0; v < m.voxelCount(); ++v) {
    if (u(rng) < 0.03) {
      m.data()[v] = static_cast<std::uint8_t>(1 - m.data()[v]);
    }
  }
  return m;
}

std::size_t differing(const Mask& a, const Mask& b) {
  std::size_t n = 0;
  for (std::size_t v = 0; v < a.voxelCount(); ++v) {
    n += (a.data()[v] != 0) != (b.data()[v] != 0) ? 1 : 0;
  }
  return n;
}

std::size_t count(const Mask& a) {
  std::size_t n = 0;
  for (const auto v : a.voxels()) {
    n += v != 0 ? 1 : 0;
  }
  return n;
}

TEST(BallMorphology, SameVoxelsAsItksFilters) {
  for (const std::uint32_t seed : {1u, 2u, 3u}) {
    const Mask m = blobs(seed);
    for (const Index3 r : {Index3{1, 1, 0}, Index3{2, 2, 0}, Index3{2, 2, 1}, Index3{3, 2, 2}}) {
      const Mask e = erodeBall(m, r);
      const Mask d = dilateBall(m, r);
      const Mask ei = withItk<itk::BinaryErodeImageFilter<MaskImage, MaskImage, Element>>(m, r);
      const Mask di = withItk<itk::BinaryDilateImageFilter<MaskImage, MaskImage, Element>>(m, r);
      EXPECT_EQ(differing(e, ei), 0u)
          << "erosion, seed " << seed << " radius " << r.i << "," << r.j << "," << r.k;
      EXPECT_EQ(differing(d, di), 0u)
          << "dilation, seed " << seed << " radius " << r.i << "," << r.j << "," << r.k;
      // Not trivially equal: erosion removed voxels, dilation added some.
      EXPECT_LT(count(e), count(m));
      EXPECT_GT(count(d), count(m));
    }
  }
}

TEST(BallMorphology, EmptyAndFullMasks) {
  const Geometry g({8, 8, 4}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0});
  const Mask empty(g, 0);
  const Mask full(g, 1);
  EXPECT_EQ(count(dilateBall(empty, {2, 2, 1})), 0u);
  EXPECT_EQ(count(erodeBall(empty, {2, 2, 1})), 0u);
  // Outside the grid counts as foreground for erosion: a full mask stays full.
  EXPECT_EQ(count(erodeBall(full, {2, 2, 1})), full.voxelCount());
  EXPECT_EQ(count(dilateBall(full, {2, 2, 1})), full.voxelCount());
}

}  // namespace
}  // namespace idv::detection
