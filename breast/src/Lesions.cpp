#include "idv/breast/Lesions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <itkImage.h>
#include <itkScalarConnectedComponentImageFilter.h>

#include "idv/core/ItkView.h"

namespace idv::breast {

LesionSet splitLesions(const LabelVolume& mask, double min_volume_mm3) {
  const Geometry& g = mask.geometry();
  LesionSet out;
  out.labels = LabelVolume(g);
  if (g.voxelCount() == 0) {
    return out;
  }
  // Connected parts of equal label value, 26-connected; background stays 0.
  Volume<std::uint16_t> labels = mask.voxels().clone();  // ITK needs a non-const buffer
  using LabelImage = itk::Image<std::uint16_t, 3>;
  using PartImage = itk::Image<std::uint32_t, 3>;
  auto filter = itk::ScalarConnectedComponentImageFilter<LabelImage, PartImage>::New();
  filter->SetInput(asItkImage(labels));
  filter->SetDistanceThreshold(0);
  filter->SetFullyConnected(true);
  filter->SetBackgroundValue(0);
  filter->Update();
  const std::uint32_t* parts = filter->GetOutput()->GetBufferPointer();

  struct Part {
    std::uint16_t mask_label = 0;
    std::vector<std::int64_t> voxels;
  };
  std::map<std::uint32_t, Part> byPart;
  const auto n = static_cast<std::int64_t>(g.voxelCount());
  for (std::int64_t v = 0; v < n; ++v) {
    const std::uint16_t l = labels.data()[v];
    if (l == 0) {
      continue;
    }
    Part& p = byPart[parts[v]];
    p.mask_label = l;
    p.voxels.push_back(v);
  }
  const double voxelMm3 = g.voxelVolumeMm3();
  std::vector<Part> kept;
  std::map<std::uint16_t, int> partsOfLabel;
  for (auto& [id, p] : byPart) {
    const double volume = static_cast<double>(p.voxels.size()) * voxelMm3;
    if (volume < min_volume_mm3) {
      std::ostringstream w;
      w << "a " << std::lround(volume) << " mm^3 part of mask label " << p.mask_label
        << " is below the " << min_volume_mm3 << " mm^3 of a lesion and was left out";
      out.warnings.push_back(w.str());
      continue;
    }
    ++partsOfLabel[p.mask_label];
    kept.push_back(std::move(p));
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const Part& a, const Part& b) { return a.voxels.size() > b.voxels.size(); });
  if (kept.size() > 65535) {
    kept.resize(65535);
    out.warnings.push_back("more than 65535 lesions: the smallest were left out");
  }
  std::map<std::uint16_t, int> partNumber;
  auto& dst = out.labels.voxels();
  for (std::size_t k = 0; k < kept.size(); ++k) {
    Lesion lesion;
    lesion.id = static_cast<std::uint16_t>(k + 1);
    lesion.mask_label = kept[k].mask_label;
    const auto info = mask.label(lesion.mask_label);
    lesion.name =
        info && !info->name.empty() ? info->name : "label " + std::to_string(lesion.mask_label);
    if (partsOfLabel[lesion.mask_label] > 1) {
      lesion.name += " part " + std::to_string(++partNumber[lesion.mask_label]);
    }
    lesion.voxels = std::move(kept[k].voxels);
    for (const std::int64_t v : lesion.voxels) {
      dst.data()[v] = lesion.id;
    }
    out.labels.setLabel(
        {lesion.id, lesion.name, info ? info->rgb : std::array<std::uint8_t, 3>{255, 210, 0}});
    out.lesions.push_back(std::move(lesion));
  }
  return out;
}

}  // namespace idv::breast
