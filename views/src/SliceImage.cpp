#include "idv/views/SliceImage.h"

#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include <algorithm>
#include <cmath>

#include "idv/core/VtkView.h"

namespace idv::views {
namespace {

/// Reslice axes from output pixels (u, v, 0) to input continuous indices.
vtkNew<vtkMatrix4x4> resliceAxes(const Geometry& g, const SliceFrame& f) {
  // index = lpsToIndex(origin + u right + v down): affine in (u, v).
  const Vec3 i0 = g.lpsToIndex(f.origin);
  const Vec3 iu = g.lpsToIndex(f.origin + f.right) - i0;
  const Vec3 iv = g.lpsToIndex(f.origin + f.down) - i0;
  const Vec3 in = g.lpsToIndex(f.origin + f.normal) - i0;
  vtkNew<vtkMatrix4x4> m;
  for (int r = 0; r < 3; ++r) {
    m->SetElement(r, 0, iu[static_cast<std::size_t>(r)]);
    m->SetElement(r, 1, iv[static_cast<std::size_t>(r)]);
    m->SetElement(r, 2, in[static_cast<std::size_t>(r)]);
    m->SetElement(r, 3, i0[static_cast<std::size_t>(r)]);
  }
  return m;
}

template <typename T>
std::vector<float> reslice(const Volume<T>& volume, const SliceFrame& f, float outside,
                           bool nearest) {
  // Read-only alias of the volume's buffer, in index space (origin 0, spacing 1, identity).
  auto image = asVtkImage(const_cast<Volume<T>&>(volume));  // NOLINT: VTK reads only
  image->SetOrigin(0.0, 0.0, 0.0);
  image->SetSpacing(1.0, 1.0, 1.0);
  image->SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1);
  vtkNew<vtkImageReslice> r;
  r->SetInputData(image);
  r->SetResliceAxes(resliceAxes(volume.geometry(), f));
  r->SetOutputOrigin(0.0, 0.0, 0.0);
  r->SetOutputSpacing(1.0, 1.0, 1.0);
  r->SetOutputExtent(0, f.width - 1, 0, f.height - 1, 0, 0);
  r->SetOutputScalarType(VTK_FLOAT);
  r->SetBackgroundLevel(static_cast<double>(outside));
  if (nearest) {
    r->SetInterpolationModeToNearestNeighbor();
  } else {
    r->SetInterpolationModeToLinear();
  }
  r->Update();
  const auto* p = static_cast<const float*>(r->GetOutput()->GetScalarPointer());
  return {p, p + static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height)};
}

}  // namespace

std::vector<WindowLevel> ctWindowPresets() {
  return {{"Lung", -600.0, 1500.0},
          {"Mediastinum", 50.0, 350.0},
          {"Bone", 400.0, 1800.0},
          {"Soft tissue", 40.0, 400.0}};
}

WindowLevel percentileWindow(const Volume<float>& volume, double lo_pct, double hi_pct) {
  std::vector<float> v;
  for (const float x : volume.voxels()) {
    if (x != 0.0F && std::isfinite(x)) {
      v.push_back(x);
    }
  }
  if (v.empty()) {
    return {"Percentiles", 0.5, 1.0};
  }
  const auto at = [&](double pct) {
    const auto k = static_cast<std::size_t>(std::clamp(pct / 100.0, 0.0, 1.0) *
                                            static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return static_cast<double>(v[k]);
  };
  const double lo = at(lo_pct);
  const double hi = at(hi_pct);
  return {"Percentiles", 0.5 * (lo + hi), std::max(hi - lo, 1e-6)};
}

std::vector<float> resliceValues(const CtVolume& volume, const SliceFrame& frame, float outside) {
  return reslice(volume, frame, outside, false);
}

std::vector<float> resliceValues(const Volume<float>& volume, const SliceFrame& frame,
                                 float outside) {
  return reslice(volume, frame, outside, false);
}

std::vector<std::uint16_t> resliceLabels(const LabelVolume& labels, const SliceFrame& frame) {
  const std::vector<float> v = reslice(labels.voxels(), frame, 0.0F, true);
  std::vector<std::uint16_t> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(),
                 [](float x) { return static_cast<std::uint16_t>(std::lround(x)); });
  return out;
}

std::vector<std::uint8_t> paintSlice(const std::vector<float>& values, const WindowLevel& w,
                                     const std::vector<std::uint16_t>* labels,
                                     const LabelVolume* info, double opacity) {
  std::vector<std::uint8_t> rgb(3 * values.size());
  const double lo = w.center - 0.5 * w.width;
  const double width = std::max(w.width, 1e-9);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double x = std::isfinite(values[i]) ? (static_cast<double>(values[i]) - lo) / width : 0.0;
    const double g = 255.0 * std::clamp(x, 0.0, 1.0);
    double c[3] = {g, g, g};
    if (labels != nullptr && (*labels)[i] != 0) {
      std::array<std::uint8_t, 3> col{255, 0, 0};
      if (info != nullptr) {
        if (const auto l = info->label((*labels)[i])) {
          col = l->rgb;
        }
      }
      for (int k = 0; k < 3; ++k) {
        c[k] = (1.0 - opacity) * c[k] + opacity * col[static_cast<std::size_t>(k)];
      }
    }
    for (int k = 0; k < 3; ++k) {
      rgb[3 * i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(c[k]));
    }
  }
  return rgb;
}

}  // namespace idv::views
