#include "idv/views/SliceImage.h"

#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "idv/core/Parallel.h"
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

/// The index axis a view's normal runs along (patient-aligned views of a grid whose axes are
/// patient-aligned), or -1 when it runs along none (oblique grids).
int normalAxis(const Geometry& g, const SliceFrame& f) {
  const Vec3 in = g.lpsToIndex(f.origin + f.normal) - g.lpsToIndex(f.origin);
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(in[static_cast<std::size_t>(a)]) > std::abs(in[static_cast<std::size_t>(axis)])) {
      axis = a;
    }
  }
  const double big = std::abs(in[static_cast<std::size_t>(axis)]);
  for (int a = 0; a < 3; ++a) {
    if (a != axis && std::abs(in[static_cast<std::size_t>(a)]) > 1e-9 * big) {
      return -1;
    }
  }
  return big > 0.0 ? axis : -1;
}

/// A slab along an index axis: the same samples along the normal as the general path (linear
/// between voxel planes, at most one voxel apart, those beyond the volume's half-voxel border
/// left out), combined at every voxel of the plane in one pass over the slab's voxel planes,
/// then resliced once like a plain slice. The in-plane interpolation then follows the
/// combination (the general path interpolates first): the same for the mean, and for a maximum
/// or minimum the same where the view's pixels sit on voxel centres, else within what the
/// field changes over one voxel.
template <typename T>
std::vector<float> resliceAxisSlab(const Volume<T>& volume, const SliceFrame& f, float outside,
                                   const Slab& slab, int axis, int samples) {
  const Geometry& g = volume.geometry();
  const auto a = static_cast<std::size_t>(axis);
  const Vec3 i0 = g.lpsToIndex(f.origin);
  const double perMm = (g.lpsToIndex(f.origin + f.normal) - i0)[a];
  const std::array<std::int64_t, 3> n{g.size().x, g.size().y, g.size().z};
  const std::array<std::int64_t, 3> stride{1, n[0], n[0] * n[1]};
  const std::size_t p = a == 0 ? 1 : 0;  // the plane's axes, p fastest
  const std::size_t q = a == 2 ? 1 : 2;
  const double step = slab.thickness_mm / static_cast<double>(samples - 1);
  // Sample positions along the axis (continuous index) and their two voxel planes.
  struct Sample {
    std::int64_t k0, k1;
    float w;
  };
  std::vector<Sample> taken;
  for (int s = 0; s < samples; ++s) {
    const double t = i0[a] + (step * static_cast<double>(s) - 0.5 * slab.thickness_mm) * perMm;
    const double last = static_cast<double>(n[a] - 1);
    if (!(t >= -0.5 && t <= last + 0.5)) {
      continue;  // beyond the volume (and its half-voxel border): no sample
    }
    const double tc = std::clamp(t, 0.0, last);
    const auto k0 = static_cast<std::int64_t>(std::floor(tc));
    taken.push_back(
        {k0, std::min(k0 + 1, n[a] - 1), static_cast<float>(tc - static_cast<double>(k0))});
  }
  if (taken.empty()) {
    return std::vector<float>(
        static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height), outside);
  }
  // One voxel thick along the slab's axis; two along k (the second a copy of the first): VTK
  // reslices a volume one slice thick on its slow path (2.2 instead of 0.6 ms, 512 x 512 axial).
  Size3 planeSize = g.size();
  (a == 0 ? planeSize.x : a == 1 ? planeSize.y : planeSize.z) = a == 2 ? 2 : 1;
  Vec3 originIndex{0.0, 0.0, 0.0};
  originIndex[a] = i0[a];
  Volume<float> plane(Geometry(planeSize, g.spacing(), g.indexToLps(originIndex), g.direction()));
  float* out = plane.voxels().data();
  const T* in = volume.voxels().data();
  const float init = slab.mode == SlabMode::Mip     ? -std::numeric_limits<float>::infinity()
                     : slab.mode == SlabMode::MinIp ? std::numeric_limits<float>::infinity()
                                                    : 0.0F;
  const float meanScale = 1.0F / static_cast<float>(taken.size());
  // One row of the plane at a time, the mode fixed per loop (so the loop vectorises); a sample
  // on a voxel plane (the usual case when scrolling by slices) reads that plane only.
  const auto combine = [&](auto op) {
    parallelFor(std::int64_t{0}, n[q], [&](std::int64_t row) {
      float* o = out + row * n[p];
      std::fill(o, o + n[p], init);
      const std::int64_t sp = stride[p];
      const std::int64_t len = n[p];
      for (const Sample& t : taken) {
        const T* x0 = in + row * stride[q] + t.k0 * stride[a];
        const T* x1 = in + row * stride[q] + t.k1 * stride[a];
        const float w = t.w;
        if (sp == 1 && w < 1e-6F) {  // rows of x (axial, coronal) on a voxel plane
          for (std::int64_t i = 0; i < len; ++i) {
            o[i] = op(o[i], static_cast<float>(x0[i]));
          }
        } else if (sp == 1) {
          for (std::int64_t i = 0; i < len; ++i) {
            o[i] = op(o[i], (1.0F - w) * static_cast<float>(x0[i]) + w * static_cast<float>(x1[i]));
          }
        } else {  // rows of y (sagittal)
          for (std::int64_t i = 0; i < len; ++i) {
            o[i] = op(o[i], (1.0F - w) * static_cast<float>(x0[i * sp]) +
                                w * static_cast<float>(x1[i * sp]));
          }
        }
      }
      if (slab.mode == SlabMode::Mean) {
        for (std::int64_t i = 0; i < len; ++i) {
          o[i] *= meanScale;
        }
      }
    });
  };
  switch (slab.mode) {
    case SlabMode::Mip:
      combine([](float x, float y) { return std::max(x, y); });
      break;
    case SlabMode::MinIp:
      combine([](float x, float y) { return std::min(x, y); });
      break;
    case SlabMode::Mean:
      combine([](float x, float y) { return x + y; });
      break;
  }
  if (a == 2) {  // the copy the fast path needs; the view's plane lies on k = 0
    std::copy_n(out, static_cast<std::size_t>(n[0] * n[1]), out + n[0] * n[1]);
  }
  return reslice(plane, f, outside, false);
}

/// A slab as the combination of plain reslices of planes along the normal: each plane takes
/// VTK's fast path (vtkImageReslice's own slab mode runs its general path, about 50 times the
/// cost of a plain slice for 9 samples).
template <typename T>
std::vector<float> resliceSlab(const Volume<T>& volume, const SliceFrame& f, float outside,
                               const Slab& slab) {
  const int samples = slabSamples(volume.geometry(), f, slab);
  if (samples <= 1) {
    return reslice(volume, f, outside, false);
  }
  if (const int axis = normalAxis(volume.geometry(), f); axis >= 0) {
    return resliceAxisSlab(volume, f, outside, slab, axis, samples);
  }
  const double step = slab.thickness_mm / static_cast<double>(samples - 1);
  // NaN marks what lies beyond the volume (a real value may equal `outside`); max and min
  // keep their first argument against NaN, so those samples drop out without a branch.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> out;
  std::vector<std::uint16_t> count;  // samples inside the volume, per pixel (the mean)
  for (int s = 0; s < samples; ++s) {
    SliceFrame plane = f;
    plane.origin = f.origin + (step * static_cast<double>(s) - 0.5 * slab.thickness_mm) * f.normal;
    const std::vector<float> v = reslice(volume, plane, nan, false);
    if (out.empty()) {
      out.assign(v.size(), slab.mode == SlabMode::Mip     ? -inf
                           : slab.mode == SlabMode::MinIp ? inf
                                                          : 0.0F);
      count.assign(slab.mode == SlabMode::Mean ? v.size() : 0, 0);
    }
    float* o = out.data();
    const float* x = v.data();
    const std::size_t n = v.size();
    switch (slab.mode) {
      case SlabMode::Mip:
        for (std::size_t i = 0; i < n; ++i) {
          o[i] = std::max(o[i], x[i]);
        }
        break;
      case SlabMode::MinIp:
        for (std::size_t i = 0; i < n; ++i) {
          o[i] = std::min(o[i], x[i]);
        }
        break;
      case SlabMode::Mean:
        for (std::size_t i = 0; i < n; ++i) {
          const bool in = !std::isnan(x[i]);
          o[i] += in ? x[i] : 0.0F;
          count[i] = static_cast<std::uint16_t>(count[i] + (in ? 1 : 0));
        }
        break;
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (slab.mode == SlabMode::Mean) {
      out[i] = count[i] > 0 ? out[i] / static_cast<float>(count[i]) : outside;
    } else if (std::isinf(out[i])) {
      out[i] = outside;  // no sample inside the volume
    }
  }
  return out;
}

}  // namespace

std::string_view toString(SlabMode m) {
  switch (m) {
    case SlabMode::Mip:
      return "mip";
    case SlabMode::MinIp:
      return "minip";
    case SlabMode::Mean:
      return "mean";
  }
  return "mip";
}

std::optional<SlabMode> slabModeFromString(std::string_view s) {
  for (const SlabMode m : {SlabMode::Mip, SlabMode::MinIp, SlabMode::Mean}) {
    if (toString(m) == s) {
      return m;
    }
  }
  return std::nullopt;
}

int slabSamples(const Geometry& g, const SliceFrame& f, const Slab& slab) {
  if (!(slab.thickness_mm > 0.0) || !std::isfinite(slab.thickness_mm)) {
    return 1;
  }
  // Index step per mm along the normal: samples at most one voxel apart on every axis.
  const Vec3 step = g.lpsToIndex(f.origin + f.normal) - g.lpsToIndex(f.origin);
  const double perMm = std::max({std::abs(step[0]), std::abs(step[1]), std::abs(step[2]), 1e-9});
  const double voxels = slab.thickness_mm * perMm;
  return std::max(2, static_cast<int>(std::ceil(voxels - 1e-9)) + 1);
}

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

std::vector<float> resliceValues(const CtVolume& volume, const SliceFrame& frame, float outside,
                                 const Slab& slab) {
  return resliceSlab(volume, frame, outside, slab);
}

std::vector<float> resliceValues(const Volume<float>& volume, const SliceFrame& frame,
                                 float outside, const Slab& slab) {
  return resliceSlab(volume, frame, outside, slab);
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
