#include <algorithm>
#include <cmath>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"
#include "idv/importance/Image.h"

namespace idv::importance {

namespace fs = std::filesystem;

RgbaImage fromRgb8(const std::vector<std::uint8_t>& rgb, int width, int height) {
  RgbaImage img(width, height);
  if (rgb.size() != 3 * img.pixels.size()) {
    throw InputError("fromRgb8: " + std::to_string(rgb.size()) + " values for a " +
                     std::to_string(width) + "x" + std::to_string(height) + " RGB image");
  }
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    img.pixels[i] = {static_cast<float>(rgb[3 * i]) / 255.0F,
                     static_cast<float>(rgb[3 * i + 1]) / 255.0F,
                     static_cast<float>(rgb[3 * i + 2]) / 255.0F, 1.0F};
  }
  return img;
}

void writePng(const RgbaImage& image, const fs::path& file, std::array<double, 3> bg) {
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgba& p = image.at(x, y);
      // VTK images start at the bottom row.
      unsigned char* q = out + 3 * (x + image.width * (image.height - 1 - y));
      const auto r = static_cast<double>(p.r), g = static_cast<double>(p.g),
                 b = static_cast<double>(p.b), a = static_cast<double>(p.a);
      const double c[3] = {r + (1.0 - a) * bg[0], g + (1.0 - a) * bg[1], b + (1.0 - a) * bg[2]};
      for (int k = 0; k < 3; ++k) {
        q[k] = static_cast<unsigned char>(std::clamp(std::lround(c[k] * 255.0), 0L, 255L));
      }
    }
  }
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
  }
  StagedPath staged(file);
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(data);
  writer->SetFileName(staged.temp().c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !fs::exists(staged.temp())) {
    throw InputError(file.string() + ": cannot write PNG");
  }
  staged.commit();
}

RgbaImage readPng(const fs::path& file) {
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(file.c_str())) {
    throw InputError(file.string() + ": not a readable PNG");
  }
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  const int comps = data->GetNumberOfScalarComponents();
  RgbaImage image(dims[0], dims[1]);
  const auto* in = static_cast<const unsigned char*>(data->GetScalarPointer());
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const unsigned char* q = in + comps * (x + image.width * (image.height - 1 - y));
      image.at(x, y) = {q[0] / 255.0f, q[comps > 1 ? 1 : 0] / 255.0f, q[comps > 2 ? 2 : 0] / 255.0f,
                        1.0f};
    }
  }
  return image;
}

}  // namespace idv::importance
