#include "idv/core/ItkImageIo.h"

#include <cmath>
#include <mutex>

#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>

#include "idv/core/Errors.h"
#include "idv/core/ItkView.h"
#include "idv/core/StagedPath.h"

namespace idv {

namespace fs = std::filesystem;

namespace {

void registerFactories() {
  static std::once_flag once;
  std::call_once(once, [] {
    itk::NrrdImageIOFactory::RegisterOneFactory();
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::MetaImageIOFactory::RegisterOneFactory();
  });
}

std::string lower(std::string s) {
  for (char& c : s) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

}  // namespace

bool isVolumeFile(const fs::path& file) {
  const std::string name = lower(file.filename().string());
  for (const char* ext : {".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd"}) {
    const std::string e(ext);
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) {
      return true;
    }
  }
  return false;
}

template <typename T>
void writeVolumeFile(const Volume<T>& v, const fs::path& file) {
  registerFactories();
  if (!isVolumeFile(file)) {
    throw InputError(file.string() +
                     ": unknown volume format (use .nrrd, .nii, .nii.gz, .mha or .mhd)");
  }
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
  }
  StagedPath staged(file);
  // ITK wants a non-const buffer for the view; it only reads it.
  auto image = asItkImage(const_cast<Volume<T>&>(v));
  auto writer = itk::ImageFileWriter<itk::Image<T, 3>>::New();
  writer->SetInput(image);
  writer->SetFileName(staged.temp().string());
  writer->SetUseCompression(true);
  try {
    writer->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError(file.string() + ": cannot write: " + e.GetDescription());
  }
  staged.commit();
}

Volume<float> readVolumeFile(const fs::path& file) {
  registerFactories();
  using Image = itk::Image<float, 3>;
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetFileName(file.string());
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError(file.string() + ": cannot read volume: " + e.GetDescription());
  }
  Image* image = reader->GetOutput();
  const Geometry g = geometryOf(image);
  Volume<float> out(g);
  std::copy_n(image->GetBufferPointer(), out.voxelCount(), out.data());
  return out;
}

LabelVolume readLabelFile(const fs::path& file) {
  const Volume<float> v = readVolumeFile(file);
  LabelVolume out(v.geometry());
  std::vector<bool> seen(65536, false);
  auto dst = out.voxels().voxels();
  const auto src = v.voxels();
  for (std::size_t i = 0; i < src.size(); ++i) {
    const float x = src[i];
    if (!(x >= 0.0f) || x > 65535.0f || x != std::round(x)) {
      throw InputError(file.string() + ": voxel value " + std::to_string(x) +
                       " is not a label (0..65535)");
    }
    dst[i] = static_cast<std::uint16_t>(x);
    seen[dst[i]] = true;
  }
  for (std::size_t id = 1; id < seen.size(); ++id) {
    if (seen[id]) {
      out.setLabel({static_cast<std::uint16_t>(id), "label " + std::to_string(id), {255, 0, 0}});
    }
  }
  return out;
}

template void writeVolumeFile(const Volume<std::int16_t>&, const fs::path&);
template void writeVolumeFile(const Volume<std::uint16_t>&, const fs::path&);
template void writeVolumeFile(const Volume<float>&, const fs::path&);

}  // namespace idv
