#include "idv/breast/SurfaceExport.h"

#include <vtkDiscreteMarchingCubes.h>
#include <vtkImageData.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLWriter.h>
#include <vtkTriangleFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <system_error>

#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"

namespace idv::breast {

SurfaceStats exportSurfaceStl(const LabelVolume& mask, std::uint16_t label,
                              const std::filesystem::path& file, const SurfaceOptions& options) {
  if (!file.parent_path().empty() && !std::filesystem::is_directory(file.parent_path())) {
    throw InputError(file.string() + ": the folder does not exist");
  }
  const Geometry& g = mask.geometry();
  const Size3 n = g.size();
  // Binary image in index space, padded by one voxel so the surface is closed at the grid's
  // border.
  vtkNew<vtkImageData> image;
  image->SetDimensions(static_cast<int>(n.x + 2), static_cast<int>(n.y + 2),
                       static_cast<int>(n.z + 2));
  image->SetOrigin(-1.0, -1.0, -1.0);
  image->SetSpacing(1.0, 1.0, 1.0);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
  std::fill_n(px, (n.x + 2) * (n.y + 2) * (n.z + 2), static_cast<unsigned char>(0));
  std::size_t count = 0;
  for (std::int64_t k = 0; k < n.z; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      for (std::int64_t i = 0; i < n.x; ++i) {
        const std::uint16_t l = mask.voxels().at(i, j, k);
        if (l != 0 && (label == 0 || l == label)) {
          px[(i + 1) + (n.x + 2) * ((j + 1) + (n.y + 2) * (k + 1))] = 1;
          ++count;
        }
      }
    }
  }
  if (count == 0) {
    throw InputError(file.string() + ": no voxel of label " + std::to_string(label) + " to export");
  }
  vtkNew<vtkDiscreteMarchingCubes> cubes;
  cubes->SetInputData(image);
  cubes->SetValue(0, 1.0);
  cubes->ComputeNormalsOff();
  cubes->ComputeGradientsOff();
  cubes->Update();
  vtkSmartPointer<vtkPolyData> mesh = cubes->GetOutput();
  if (options.smoothing_iterations > 0) {
    vtkNew<vtkWindowedSincPolyDataFilter> smooth;
    smooth->SetInputData(mesh);
    smooth->SetNumberOfIterations(options.smoothing_iterations);
    smooth->SetPassBand(options.pass_band);
    smooth->BoundarySmoothingOff();
    smooth->FeatureEdgeSmoothingOff();
    smooth->NonManifoldSmoothingOn();
    smooth->NormalizeCoordinatesOn();
    smooth->Update();
    mesh = smooth->GetOutput();
  }
  // Index space -> LPS mm.
  vtkPoints* points = mesh->GetPoints();
  for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p) {
    double x[3];
    points->GetPoint(p, x);
    const Vec3 lps = g.indexToLps(Vec3{x[0], x[1], x[2]});
    points->SetPoint(p, lps[0], lps[1], lps[2]);
  }
  points->Modified();
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputData(mesh);
  triangles->Update();
  vtkNew<vtkMassProperties> mass;
  mass->SetInputConnection(triangles->GetOutputPort());
  mass->Update();
  SurfaceStats stats;
  stats.triangles = static_cast<std::size_t>(triangles->GetOutput()->GetNumberOfCells());
  stats.area_mm2 = mass->GetSurfaceArea();
  stats.enclosed_volume_mm3 = mass->GetVolume();

  StagedPath staged(file);
  vtkNew<vtkSTLWriter> writer;
  writer->SetInputConnection(triangles->GetOutputPort());
  writer->SetFileName(staged.temp().c_str());
  writer->SetFileTypeToBinary();
  if (writer->Write() != 1 || writer->GetErrorCode() != 0) {
    throw InputError(file.string() + ": cannot write the STL file");
  }
  staged.commit();
  return stats;
}

}  // namespace idv::breast
