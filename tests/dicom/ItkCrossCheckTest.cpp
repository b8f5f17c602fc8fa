// Our DCMTK reader against ITK's GDCM reader on the thorax phantom: same grid, same voxels.
#include <gtest/gtest.h>

#include "ItkReference.h"
#include "TestSupport.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/phantoms/PhantomWriter.h"

namespace idv {
namespace {

TEST(ItkCrossCheck, PhantomSeriesMatchesItkGdcmReader) {
  test::TempDir dir("itk");
  phantoms::ThoraxSpec spec;
  spec.size = {128, 128, 40};
  spec.spacing_mm = {2.8, 2.8, 8.0};
  spec.effects = phantoms::EffectSpec::parse("noise");
  const auto p = phantoms::makeThorax(spec);
  phantoms::writeThorax(p, dir / "ph");
  const auto ours = dicom::loadPath(dir / "ph" / "CT");
  const CtVolume itk = test::readWithItkGdcm(dir / "ph" / "CT");
  EXPECT_TRUE(ours.geometry.sameGrid(itk.geometry(), 1e-4))
      << ours.geometry.describe() << " vs " << itk.geometry().describe();
  const auto& v = ours.int16_phases.at(0);
  EXPECT_TRUE(std::equal(v.voxels().begin(), v.voxels().end(), itk.voxels().begin()));
  EXPECT_TRUE(std::equal(v.voxels().begin(), v.voxels().end(), p.hu.voxels().begin()));
}

}  // namespace
}  // namespace idv
