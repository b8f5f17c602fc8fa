#include "idv/detection/HessianScaleSpace.h"

#include <array>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"
#include "idv/detection/BlobMeasure.h"

// The separable passes (multiply-adds along rows of voxels) are also built for AVX2 on x86-64,
// eight floats to a register, and the clone the CPU supports is chosen when the program loads.
// AVX2 brings no fused multiply-add, so both clones round alike: the same numbers on every CPU.
// Measured, LIDC-IDRI-0002 (512 x 512 x 261): its sigma 1.27 mm level 167 -> 135 ms. Not under
// ThreadSanitizer: with GCC 12 a program with clones crashes at start in a TSan build.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define IDV_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define IDV_VECTOR_CLONES
#endif

namespace idv::detection {
namespace {

std::vector<float> gaussianKernel(double sigma_vox) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_vox)));
  std::vector<float> w(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0.0;
  for (int t = -radius; t <= radius; ++t) {
    const double x = static_cast<double>(t);
    const double v =
        sigma_vox > 1e-6 ? std::exp(-0.5 * x * x / (sigma_vox * sigma_vox)) : (t == 0 ? 1.0 : 0.0);
    w[static_cast<std::size_t>(t + radius)] = static_cast<float>(v);
    sum += v;
  }
  for (float& v : w) {
    v = static_cast<float>(static_cast<double>(v) / sum);
  }
  return w;
}

/// Sampled first and second Gaussian derivative kernels in physical units (spacing h mm),
/// as correlations out(x) = sum_t k(t) in(x + t), corrected so that they are exact on
/// polynomials: sum k' = 0, sum t k' = 1; sum k'' = 0, sum t^2 k'' = 2.
void derivativeKernels(double sigma_vox, double h, std::vector<float>& d1, std::vector<float>& d2) {
  const std::vector<float> g = gaussianKernel(sigma_vox);
  const auto radius = static_cast<int>(g.size() / 2);
  const double s2 = std::max(sigma_vox * sigma_vox, 1e-6);
  std::vector<double> a(g.size());
  std::vector<double> b(g.size());
  double t1 = 0.0;
  double sumB = 0.0;
  for (int t = -radius; t <= radius; ++t) {
    const auto n = static_cast<std::size_t>(t + radius);
    const double x = static_cast<double>(t);
    a[n] = x * static_cast<double>(g[n]);
    t1 += x * h * a[n];
    b[n] = (x * x / s2 - 1.0) * static_cast<double>(g[n]);
    sumB += b[n];
  }
  double t2 = 0.0;
  for (int t = -radius; t <= radius; ++t) {
    const auto n = static_cast<std::size_t>(t + radius);
    const double x = static_cast<double>(t) * h;
    b[n] -= sumB * static_cast<double>(g[n]);  // g sums to 1: now sum b = 0
    t2 += x * x * b[n];
  }
  d1.resize(g.size());
  d2.resize(g.size());
  for (std::size_t n = 0; n < g.size(); ++n) {
    d1[n] = static_cast<float>(t1 != 0.0 ? a[n] / t1 : 0.0);
    d2[n] = static_cast<float>(t2 != 0.0 ? 2.0 * b[n] / t2 : 0.0);
  }
}

std::int64_t clampIndex(std::int64_t i, std::int64_t n) {
  return std::clamp<std::int64_t>(i, 0, n - 1);
}

Geometry subsampledGeometry(const Geometry& g, const Index3& f) {
  const Size3 n{(g.size().x + f.i - 1) / f.i, (g.size().y + f.j - 1) / f.j,
                (g.size().z + f.k - 1) / f.k};
  return {n,
          {g.spacing()[0] * static_cast<double>(f.i), g.spacing()[1] * static_cast<double>(f.j),
           g.spacing()[2] * static_cast<double>(f.k)},
          g.origin(),
          g.direction()};
}

}  // namespace

double minimumSigmaMm(const Geometry& g) {
  return 0.5 * std::max({g.spacing()[0], g.spacing()[1], g.spacing()[2]});
}

std::vector<double> defaultSigmas(const Geometry& g, int count, double r_min_mm, double r_max_mm) {
  const double lo = std::max(r_min_mm / std::sqrt(3.0), minimumSigmaMm(g));
  const double hi = std::max(lo, r_max_mm / std::sqrt(3.0));
  std::vector<double> s;
  if (count <= 1) {
    return {lo};
  }
  for (int n = 0; n < count; ++n) {
    s.push_back(lo * std::pow(hi / lo, static_cast<double>(n) / static_cast<double>(count - 1)));
  }
  return s;
}

std::vector<double> clampSigmas(std::vector<double> sigmas, const Geometry& g,
                                std::vector<std::string>& warnings) {
  const double lo = minimumSigmaMm(g);
  for (double& s : sigmas) {
    if (!std::isfinite(s) || s <= 0.0) {
      throw InputError("detection scale sigma " + std::to_string(s) +
                       " mm is not a positive number");
    }
    if (s < lo) {
      std::ostringstream msg;
      msg << "scale sigma " << s << " mm is below half the coarsest voxel spacing; clamped to "
          << lo << " mm";
      warnings.push_back(msg.str());
      s = lo;
    }
  }
  std::sort(sigmas.begin(), sigmas.end());
  sigmas.erase(std::unique(sigmas.begin(), sigmas.end(),
                           [](double a, double b) { return std::abs(a - b) <= 1e-9 * b; }),
               sigmas.end());
  return sigmas;
}

Index3 levelFactor(const Geometry& g, double sigma_mm, double min_level_sigma_vox) {
  if (min_level_sigma_vox <= 0.0) {
    return {1, 1, 1};
  }
  const auto f = [&](int a) {
    return std::max<std::int64_t>(
        1,
        static_cast<std::int64_t>(std::floor(sigma_mm / (min_level_sigma_vox * g.spacing()[a]))));
  };
  return {f(0), f(1), f(2)};
}

FloatVolume ScaleSpaceBuffers::take(int which, const Geometry& g) {
  const auto n = static_cast<std::size_t>(g.voxelCount());
  VoxelBuffer<float>& buffer = buffer_[which];
  if (n > buffer.size()) {
    buffer = VoxelBuffer<float>(n);  // not filled: every level writes all of its voxels
  }
  return FloatVolume::view(g, buffer.get());
}

namespace {

/// Slices [first, last) of smoothInPlane with the kernels wx, wy.
IDV_VECTOR_CLONES
void smoothSlices(const FloatVolume& image, const std::vector<float>& wx,
                  const std::vector<float>& wy, const Index3& f, FloatVolume& xy,
                  std::int64_t first, std::int64_t last) {
  const Size3 n = image.size();
  const Size3 m = xy.size();
  const auto rx = static_cast<std::int64_t>(wx.size() / 2);
  const auto ry = static_cast<std::int64_t>(wy.size() / 2);
  std::vector<float> ax(static_cast<std::size_t>(m.x * n.y));
  // A row with its edge voxels replicated rx times on each side: the taps need no clamping,
  // and the loop over taps runs outside the loop over voxels (vectorised; every output sums
  // its taps in the same order as a per-voxel loop).
  std::vector<float> padded(static_cast<std::size_t>(n.x + 2 * rx));
  for (std::int64_t k = first; k != last; ++k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      const float* src = image.data() + image.offset(0, j, k);
      std::fill_n(padded.begin(), rx, src[0]);
      std::copy_n(src, n.x, padded.begin() + rx);
      std::fill_n(padded.begin() + rx + n.x, rx, src[n.x - 1]);
      float* dst = ax.data() + j * m.x;
      std::fill_n(dst, m.x, 0.0F);
      for (std::int64_t t = 0; t <= 2 * rx; ++t) {
        const float w = wx[static_cast<std::size_t>(t)];
        const float* p = padded.data() + t;
        if (f.i == 1) {
          for (std::int64_t i = 0; i < m.x; ++i) {
            dst[i] += w * p[i];
          }
        } else {
          for (std::int64_t i = 0; i < m.x; ++i) {
            dst[i] += w * p[i * f.i];
          }
        }
      }
    }
    for (std::int64_t j = 0; j < m.y; ++j) {
      float* dst = xy.data() + xy.offset(0, j, k);
      std::fill_n(dst, m.x, 0.0F);
      for (std::int64_t t = -ry; t <= ry; ++t) {
        const float w = wy[static_cast<std::size_t>(t + ry)];
        const float* src = ax.data() + clampIndex(j * f.j + t, n.y) * m.x;
        for (std::int64_t i = 0; i < m.x; ++i) {
          dst[i] += w * src[i];
        }
      }
    }
  }
}

/// The level's smoothing along x and y: per crop slice, x into a scratch plane, then y into
/// `xy` (the same sums in the same order as two whole-volume passes, without the first one's
/// volume).
void smoothInPlane(const FloatVolume& image, double sigma_mm, const Index3& f, FloatVolume& xy) {
  const Geometry& g = image.geometry();
  const std::vector<float> wx = gaussianKernel(sigma_mm / g.spacing()[0]);
  const std::vector<float> wy = gaussianKernel(sigma_mm / g.spacing()[1]);
  parallelForChunks(std::int64_t{0}, g.size().z, [&](std::int64_t first, std::int64_t last) {
    smoothSlices(image, wx, wy, f, xy, first, last);
  });
}

SliceKernels sliceKernels(double sigma_mm, double slice_mm) {
  SliceKernels z;
  z.smooth = gaussianKernel(sigma_mm / slice_mm);
  z.d1.assign(z.smooth.size(), 0.0F);
  z.d2.assign(z.smooth.size(), 0.0F);
  z.derivative = sigma_mm >= slice_mm;
  if (z.derivative) {
    derivativeKernels(sigma_mm / slice_mm, slice_mm, z.d1, z.d2);
  }
  return z;
}

/// The k-pass of level slice k over `count` columns of xy starting at `first` (a plane, or a
/// row of three): s, s_z, s_zz (the last two only with derivative kernels).
IDV_VECTOR_CLONES
void slicePass(const ScaleLevel& level, std::int64_t k, std::size_t first, std::size_t count,
               float* s0, float* s1, float* s2) {
  const SliceKernels& z = level.z;
  const auto rz = static_cast<std::int64_t>(z.smooth.size() / 2);
  const std::int64_t nz = level.xy.size().z;
  const auto plane = static_cast<std::size_t>(level.xy.size().x * level.xy.size().y);
  std::fill_n(s0, count, 0.0F);
  if (z.derivative) {
    std::fill_n(s1, count, 0.0F);
    std::fill_n(s2, count, 0.0F);
  }
  for (std::int64_t t = -rz; t <= rz; ++t) {
    const auto n2 = static_cast<std::size_t>(t + rz);
    const float w0 = z.smooth[n2];
    const float* src = level.xy.data() +
                       static_cast<std::size_t>(clampIndex(k * level.factor.k + t, nz)) * plane +
                       first;
    if (z.derivative) {
      const float w1 = z.d1[n2];
      const float w2 = z.d2[n2];
      for (std::size_t v = 0; v < count; ++v) {
        s0[v] += w0 * src[v];
        s1[v] += w1 * src[v];
        s2[v] += w2 * src[v];
      }
    } else {
      for (std::size_t v = 0; v < count; ++v) {
        s0[v] += w0 * src[v];
      }
    }
  }
}

/// Without derivative kernels: s_z and s_zz from the smoothed slices below (a), at (c) and
/// above (b), central differences h mm apart.
IDV_VECTOR_CLONES
void centralDifferences(const float* a, const float* c, const float* b, std::size_t count, double h,
                        float* s1, float* s2) {
  for (std::size_t v = 0; v < count; ++v) {
    s1[v] = static_cast<float>((static_cast<double>(b[v]) - static_cast<double>(a[v])) / (2.0 * h));
    s2[v] = static_cast<float>(
        (static_cast<double>(b[v]) + static_cast<double>(a[v]) - 2.0 * static_cast<double>(c[v])) /
        (h * h));
  }
}

/// The Hessian at offset o of planes s, s_z, s_zz with row stride sy.
SymMat3 hessianFromPlanes(const float* s, const float* sz, const float* szz, std::size_t o,
                          std::int64_t sy, const Vec3& h) {
  const auto sx = static_cast<std::int64_t>(1);
  const float* p = s + o;
  const float* pz = sz + o;
  const double c = 2.0 * static_cast<double>(p[0]);
  const auto at = [p](std::int64_t d) { return static_cast<double>(p[d]); };
  const auto atz = [pz](std::int64_t d) { return static_cast<double>(pz[d]); };
  SymMat3 m;
  m.xx = (at(sx) + at(-sx) - c) / (h[0] * h[0]);
  m.yy = (at(sy) + at(-sy) - c) / (h[1] * h[1]);
  m.xy = (at(sx + sy) - at(sx - sy) - at(-sx + sy) + at(-sx - sy)) / (4.0 * h[0] * h[1]);
  m.zz = static_cast<double>(szz[o]);
  m.xz = (atz(sx) - atz(-sx)) / (2.0 * h[0]);
  m.yz = (atz(sy) - atz(-sy)) / (2.0 * h[1]);
  return m;
}

}  // namespace

SymMat3 hessianAt(const ScaleLevel& level, std::int64_t i, std::int64_t j, std::int64_t k) {
  const Geometry& lg = level.grid;
  const std::int64_t mx = level.xy.size().x;
  // 3x3 patches of s, s_z, s_zz around (i, j) on level slice k, computed row by row.
  std::array<float, 9> s{};
  std::array<float, 9> sz{};
  std::array<float, 9> szz{};
  for (std::int64_t dj = -1; dj <= 1; ++dj) {
    const auto first = static_cast<std::size_t>((i - 1) + mx * (j + dj));
    const auto row = static_cast<std::size_t>(3 * (dj + 1));
    slicePass(level, k, first, 3, s.data() + row, sz.data() + row, szz.data() + row);
    if (!level.z.derivative) {
      const std::int64_t mz = lg.size().z;
      std::array<float, 3> a{};
      std::array<float, 3> b{};
      slicePass(level, clampIndex(k - 1, mz), first, 3, a.data(), nullptr, nullptr);
      slicePass(level, clampIndex(k + 1, mz), first, 3, b.data(), nullptr, nullptr);
      centralDifferences(a.data(), s.data() + row, b.data(), 3, lg.spacing()[2], sz.data() + row,
                         szz.data() + row);
    }
  }
  return hessianFromPlanes(s.data(), sz.data(), szz.data(), 4, 3, lg.spacing());
}

ScaleLevel smoothedLevel(const FloatVolume& hu, double sigma_mm, double min_level_sigma_vox,
                         ScaleSpaceBuffers* buffers) {
  ScaleLevel level;
  level.sigma_mm = sigma_mm;
  const Geometry& g = hu.geometry();
  level.factor = levelFactor(g, sigma_mm, min_level_sigma_vox);
  level.grid = subsampledGeometry(g, level.factor);
  const Size3 m = level.grid.size();
  const Geometry xyGrid({m.x, m.y, g.size().z}, g.spacing(), g.origin(), g.direction());
  level.xy = buffers != nullptr ? buffers->take(0, xyGrid) : FloatVolume(xyGrid);
  level.z = sliceKernels(sigma_mm, g.spacing()[2]);
  smoothInPlane(hu, sigma_mm, level.factor, level.xy);
  return level;
}

ResponseSlices::ResponseSlices(const ScaleLevel& level, const Volume<std::uint8_t>& mask)
    : level_(level), mask_(mask) {
  const auto plane = static_cast<std::size_t>(level.grid.size().x * level.grid.size().y);
  s_.resize(plane);
  sz_.resize(plane);
  szz_.resize(plane);
  if (!level.z.derivative) {
    below_.resize(plane);
    above_.resize(plane);
  }
}

void ResponseSlices::compute(std::int64_t k, float* out) {
  const Geometry& lg = level_.grid;
  const Size3 m = lg.size();
  const Index3& f = level_.factor;
  const auto plane = static_cast<std::size_t>(m.x * m.y);
  const bool interior = m.x >= 3 && m.y >= 3 && m.z >= 3;
  if (!interior || k == 0 || k == m.z - 1) {
    std::fill_n(out, plane, 0.0F);
    last_ = -2;
    return;
  }
  // s, s_z, s_zz of slice k; without derivative kernels the smoothed slices below and above it
  // too, rolled on from the previous slice when it was k - 1.
  if (level_.z.derivative) {
    slicePass(level_, k, 0, plane, s_.data(), sz_.data(), szz_.data());
  } else {
    if (last_ == k - 1) {
      std::swap(below_, s_);
      std::swap(s_, above_);
    } else {
      slicePass(level_, k - 1, 0, plane, below_.data(), nullptr, nullptr);
      slicePass(level_, k, 0, plane, s_.data(), nullptr, nullptr);
    }
    slicePass(level_, std::min(k + 1, m.z - 1), 0, plane, above_.data(), nullptr, nullptr);
    centralDifferences(below_.data(), s_.data(), above_.data(), plane, lg.spacing()[2], sz_.data(),
                       szz_.data());
  }
  last_ = k;
  const double s2 = level_.sigma_mm * level_.sigma_mm;
  std::fill_n(out, m.x, 0.0F);
  std::fill_n(out + (m.y - 1) * m.x, m.x, 0.0F);
  for (std::int64_t j = 1; j < m.y - 1; ++j) {
    const std::uint8_t* mrow = mask_.data() + mask_.offset(0, j * f.j, k * f.k);
    float* row = out + j * m.x;
    row[0] = 0.0F;
    row[m.x - 1] = 0.0F;
    for (std::int64_t i = 1; i < m.x - 1; ++i) {
      row[i] = 0.0F;
      if (mrow[i * f.i] == 0) {
        continue;
      }
      const SymMat3 h = hessianFromPlanes(s_.data(), sz_.data(), szz_.data(),
                                          static_cast<std::size_t>(i + j * m.x), m.x, lg.spacing());
      if (!negativeDefinite(h)) {
        continue;
      }
      row[i] = static_cast<float>(s2 * dotMeasure(eigenvaluesByMagnitude(h)));
    }
  }
}

ScaleLevel blobResponse(const FloatVolume& hu, const Volume<std::uint8_t>& mask, double sigma_mm,
                        double min_level_sigma_vox, ScaleSpaceBuffers* buffers) {
  ScaleLevel level = smoothedLevel(hu, sigma_mm, min_level_sigma_vox, buffers);
  level.response = buffers != nullptr ? buffers->take(1, level.grid) : FloatVolume(level.grid);
  const Size3 m = level.grid.size();
  const auto plane = static_cast<std::size_t>(m.x * m.y);
  parallelForChunks(std::int64_t{0}, m.z, [&](std::int64_t first, std::int64_t last) {
    ResponseSlices slices(level, mask);
    for (std::int64_t k = first; k != last; ++k) {
      slices.compute(k, level.response.data() + static_cast<std::size_t>(k) * plane);
    }
  });
  return level;
}

}  // namespace idv::detection
