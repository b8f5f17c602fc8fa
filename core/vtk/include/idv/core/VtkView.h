// Zero-copy vtkImageData views of idv volumes: the scalars alias the volume's buffer (the
// volume must outlive the image data) and the image carries spacing (mm), origin and the
// VTK 9 direction matrix (LPS).
#pragma once

#include <vtkAOSDataArrayTemplate.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include "idv/core/Volume.h"

namespace idv {

template <typename T>
vtkSmartPointer<vtkImageData> asVtkImage(Volume<T>& v) {
  const Geometry& g = v.geometry();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(g.size().x), static_cast<int>(g.size().y),
                       static_cast<int>(g.size().z));
  image->SetSpacing(g.spacing()[0], g.spacing()[1], g.spacing()[2]);
  image->SetOrigin(g.origin()[0], g.origin()[1], g.origin()[2]);
  vtkNew<vtkMatrix3x3> direction;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      direction->SetElement(a, b, g.direction()[static_cast<std::size_t>(3 * a + b)]);
    }
  }
  image->SetDirectionMatrix(direction);
  vtkNew<vtkAOSDataArrayTemplate<T>> scalars;
  scalars->SetNumberOfComponents(1);
  // save = 1: VTK never frees the volume's buffer.
  scalars->SetArray(v.data(), static_cast<vtkIdType>(v.voxelCount()), 1);
  scalars->SetName("scalars");
  image->GetPointData()->SetScalars(scalars);
  return image;
}

}  // namespace idv
