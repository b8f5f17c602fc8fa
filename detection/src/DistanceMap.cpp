#include "idv/detection/DistanceMap.h"

#include <itkSignedMaurerDistanceMapImageFilter.h>

#include <algorithm>

#include "idv/core/ItkView.h"

namespace idv::detection {

FloatVolume signedDistanceMm(const Volume<std::uint8_t>& mask) {
  using MaskImage = itk::Image<std::uint8_t, 3>;
  using DistanceImage = itk::Image<float, 3>;
  auto filter = itk::SignedMaurerDistanceMapImageFilter<MaskImage, DistanceImage>::New();
  // The filter only reads its input; the view needs a mutable volume.
  filter->SetInput(asItkImage(const_cast<Volume<std::uint8_t>&>(mask)));
  filter->SetUseImageSpacing(true);
  filter->SetSquaredDistance(false);
  filter->SetInsideIsPositive(false);
  filter->SetBackgroundValue(0);
  // A candidate's box (a few thousand voxels, measured in parallel with the others) costs less
  // than handing its pieces to threads; large masks keep ITK's threads.
  if (mask.voxelCount() < (std::size_t{1} << 18)) {
    filter->SetNumberOfWorkUnits(1);
  }
  filter->Update();
  FloatVolume out(mask.geometry());
  std::copy_n(filter->GetOutput()->GetBufferPointer(), out.voxelCount(), out.data());
  return out;
}

}  // namespace idv::detection
