#include <cmath>

#include <gtest/gtest.h>

#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/core/ItkImageIo.h"
#include "idv/core/ItkView.h"
#include "idv/core/VtkView.h"

namespace idv {
namespace {

Mat3 obliqueDirection() {
  // Rotation of 20 degrees about z followed by 10 degrees about x: a tilted, rotated stack.
  const double a = 20.0 * M_PI / 180.0;
  const double b = 10.0 * M_PI / 180.0;
  const Mat3 rz{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  const Mat3 rx{1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
  Mat3 m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        m[3 * r + c] += rx[3 * r + k] * rz[3 * k + c];
      }
    }
  }
  return m;
}

CtVolume makeRamp() {
  const Geometry g({7, 5, 4}, {0.7, 0.9, 2.0}, {-12.5, 30.0, -200.0}, obliqueDirection());
  CtVolume v(g);
  for (std::int64_t k = 0; k < 4; ++k) {
    for (std::int64_t j = 0; j < 5; ++j) {
      for (std::int64_t i = 0; i < 7; ++i) {
        v.at(i, j, k) = static_cast<std::int16_t>(100 * k + 10 * j + i);
      }
    }
  }
  return v;
}

TEST(ToolkitViews, ItkImageAliasesTheBufferAndCarriesGeometry) {
  CtVolume v = makeRamp();
  auto image = asItkImage(v);
  EXPECT_EQ(image->GetBufferPointer(), v.data());
  v.at(2, 3, 1) = 1234;  // zero copy: ITK sees the change
  itk::Index<3> idx{{2, 3, 1}};
  EXPECT_EQ(image->GetPixel(idx), 1234);
  const Geometry back = geometryOf(image.GetPointer());
  EXPECT_TRUE(back.sameGrid(v.geometry(), 1e-12));
}

TEST(ToolkitViews, VtkImageAliasesTheBufferAndCarriesGeometry) {
  CtVolume v = makeRamp();
  auto image = asVtkImage(v);
  EXPECT_EQ(image->GetScalarPointer(), static_cast<void*>(v.data()));
  v.at(6, 4, 3) = -77;
  EXPECT_EQ(*static_cast<std::int16_t*>(image->GetScalarPointer(6, 4, 3)), -77);
}

TEST(ToolkitViews, ItkAndVtkSeeTheSameVoxelAtTheSamePhysicalPoint) {
  CtVolume v = makeRamp();
  auto itkImage = asItkImage(v);
  auto vtkImage = asVtkImage(v);
  for (std::int64_t k = 0; k < 4; ++k) {
    for (std::int64_t j = 0; j < 5; ++j) {
      for (std::int64_t i = 0; i < 7; ++i) {
        const Vec3 p = v.geometry().indexToLps(Index3{i, j, k});
        // ITK: physical point -> index -> value.
        itk::Point<double, 3> pt;
        pt[0] = p[0];
        pt[1] = p[1];
        pt[2] = p[2];
        itk::Index<3> idx;
        ASSERT_TRUE(itkImage->TransformPhysicalPointToIndex(pt, idx));
        // VTK: physical point -> continuous index -> value.
        double xyz[3] = {p[0], p[1], p[2]};
        double ijk[3];
        vtkImage->TransformPhysicalPointToContinuousIndex(xyz, ijk);
        const int vi = static_cast<int>(std::lround(ijk[0]));
        const int vj = static_cast<int>(std::lround(ijk[1]));
        const int vk = static_cast<int>(std::lround(ijk[2]));
        EXPECT_NEAR(ijk[0], static_cast<double>(i), 1e-9);
        EXPECT_NEAR(ijk[1], static_cast<double>(j), 1e-9);
        EXPECT_NEAR(ijk[2], static_cast<double>(k), 1e-9);
        const auto vtkValue = *static_cast<std::int16_t*>(vtkImage->GetScalarPointer(vi, vj, vk));
        EXPECT_EQ(itkImage->GetPixel(idx), v.at(i, j, k));
        EXPECT_EQ(vtkValue, v.at(i, j, k));
        // And both map the index back to the same physical point.
        double back[3];
        vtkImage->TransformIndexToPhysicalPoint(vi, vj, vk, back);
        itk::Point<double, 3> itkBack;
        itkImage->TransformIndexToPhysicalPoint(idx, itkBack);
        for (int a = 0; a < 3; ++a) {
          EXPECT_NEAR(back[a], p[static_cast<std::size_t>(a)], 1e-9);
          EXPECT_NEAR(itkBack[static_cast<unsigned>(a)], p[static_cast<std::size_t>(a)], 1e-9);
        }
      }
    }
  }
}

TEST(VolumeFiles, LabelVolumesRoundTripThroughNrrdNiftiAndMetaImageWithLpsGeometry) {
  test::TempDir dir("io");
  LabelVolume labels(
      Geometry({7, 5, 4}, {0.7, 0.9, 2.0}, {-12.5, 30.0, -200.0}, obliqueDirection()));
  labels.voxels().at(1, 2, 3) = 4;
  labels.voxels().at(6, 4, 0) = 65535;
  for (const char* name : {"m.nrrd", "m.nii.gz", "m.mha"}) {
    writeVolumeFile(labels.voxels(), dir / name);
    const LabelVolume back = readLabelFile(dir / name);
    EXPECT_TRUE(back.geometry().sameGrid(labels.geometry(), 1e-4))
        << name << ": " << back.geometry().describe();
    EXPECT_TRUE(std::equal(back.voxels().voxels().begin(), back.voxels().voxels().end(),
                           labels.voxels().voxels().begin()))
        << name;
    EXPECT_EQ(back.labels().size(), 2u) << name;
  }
  CtVolume hu = makeRamp();
  writeVolumeFile(hu, dir / "ct.nrrd");
  const FloatVolume f = readVolumeFile(dir / "ct.nrrd");
  EXPECT_EQ(f.at(2, 3, 1), hu.at(2, 3, 1));
  EXPECT_THROW(writeVolumeFile(hu, dir / "ct.png"), InputError);
  EXPECT_THROW(readLabelFile(dir / "missing.nrrd"), InputError);
}

}  // namespace
}  // namespace idv
