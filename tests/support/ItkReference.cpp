#include "ItkReference.h"

#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImageSeriesReader.h>

#include "idv/core/ItkView.h"

namespace idv::test {

CtVolume readWithItkGdcm(const std::filesystem::path& dir, double*) {
  using Image = itk::Image<std::int16_t, 3>;
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(false);
  names->SetDirectory(dir.string());
  const auto uids = names->GetSeriesUIDs();
  auto reader = itk::ImageSeriesReader<Image>::New();
  auto io = itk::GDCMImageIO::New();
  reader->SetImageIO(io);
  reader->SetFileNames(names->GetFileNames(uids.front()));
  reader->Update();
  Image* image = reader->GetOutput();
  CtVolume out(geometryOf(image));
  std::copy_n(image->GetBufferPointer(), out.voxelCount(), out.data());
  return out;
}

}  // namespace idv::test
