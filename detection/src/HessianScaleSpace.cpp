#include "idv/detection/HessianScaleSpace.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "idv/core/Errors.h"
#include "idv/detection/BlobMeasure.h"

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

SmoothedLevel smoothSubsampled(const FloatVolume& image, double sigma_mm, const Index3& f) {
  const Geometry& g = image.geometry();
  const Size3 n = g.size();
  const Geometry out_g = subsampledGeometry(g, f);
  const Size3 m = out_g.size();
  const std::vector<float> wx = gaussianKernel(sigma_mm / g.spacing()[0]);
  const std::vector<float> wy = gaussianKernel(sigma_mm / g.spacing()[1]);
  const std::vector<float> wz = gaussianKernel(sigma_mm / g.spacing()[2]);
  const auto rx = static_cast<std::int64_t>(wx.size() / 2);
  const auto ry = static_cast<std::int64_t>(wy.size() / 2);
  const auto rz = static_cast<std::int64_t>(wz.size() / 2);

  // x: (n.x, n.y, n.z) -> (m.x, n.y, n.z)
  FloatVolume ax(Geometry({m.x, n.y, n.z}, g.spacing(), g.origin(), g.direction()));
  tbb::parallel_for(std::int64_t{0}, n.z, [&](std::int64_t k) {
    for (std::int64_t j = 0; j < n.y; ++j) {
      const float* src = image.data() + image.offset(0, j, k);
      float* dst = ax.data() + ax.offset(0, j, k);
      for (std::int64_t i = 0; i < m.x; ++i) {
        const std::int64_t c = i * f.i;
        float acc = 0.0F;
        if (c - rx >= 0 && c + rx < n.x) {
          for (std::int64_t t = -rx; t <= rx; ++t) {
            acc += wx[static_cast<std::size_t>(t + rx)] * src[c + t];
          }
        } else {
          for (std::int64_t t = -rx; t <= rx; ++t) {
            acc += wx[static_cast<std::size_t>(t + rx)] * src[clampIndex(c + t, n.x)];
          }
        }
        dst[i] = acc;
      }
    }
  });
  // y: -> (m.x, m.y, n.z)
  FloatVolume ay(Geometry({m.x, m.y, n.z}, g.spacing(), g.origin(), g.direction()), 0.0F);
  tbb::parallel_for(std::int64_t{0}, n.z, [&](std::int64_t k) {
    for (std::int64_t j = 0; j < m.y; ++j) {
      float* dst = ay.data() + ay.offset(0, j, k);
      for (std::int64_t t = -ry; t <= ry; ++t) {
        const float w = wy[static_cast<std::size_t>(t + ry)];
        const float* src = ax.data() + ax.offset(0, clampIndex(j * f.j + t, n.y), k);
        for (std::int64_t i = 0; i < m.x; ++i) {
          dst[i] += w * src[i];
        }
      }
    }
  });
  // z: -> (m.x, m.y, m.z), with the first and second z-derivatives from derivative kernels.
  // Derivative kernels need sigma to span a slice; below that they are worse than central
  // differences of the smoothed image, which are used instead (filled in after the pass).
  const bool kernels = sigma_mm >= g.spacing()[2];
  std::vector<float> dz1(wz.size(), 0.0F);
  std::vector<float> dz2(wz.size(), 0.0F);
  if (kernels) {
    derivativeKernels(sigma_mm / g.spacing()[2], g.spacing()[2], dz1, dz2);
  }
  SmoothedLevel out{FloatVolume(out_g, 0.0F), FloatVolume(out_g, 0.0F), FloatVolume(out_g, 0.0F)};
  const auto plane = static_cast<std::size_t>(m.x * m.y);
  tbb::parallel_for(std::int64_t{0}, m.z, [&](std::int64_t k) {
    const std::size_t at = static_cast<std::size_t>(k) * plane;
    float* s0 = out.s.data() + at;
    float* s1 = out.sz.data() + at;
    float* s2 = out.szz.data() + at;
    for (std::int64_t t = -rz; t <= rz; ++t) {
      const auto n2 = static_cast<std::size_t>(t + rz);
      const float w0 = wz[n2];
      const float w1 = dz1[n2];
      const float w2 = dz2[n2];
      const float* src = ay.data() + static_cast<std::size_t>(clampIndex(k * f.k + t, n.z)) * plane;
      for (std::size_t v = 0; v < plane; ++v) {
        s0[v] += w0 * src[v];
        s1[v] += w1 * src[v];
        s2[v] += w2 * src[v];
      }
    }
  });
  if (!kernels) {
    const double h = out_g.spacing()[2];
    tbb::parallel_for(std::int64_t{0}, m.z, [&](std::int64_t k) {
      const float* a = out.s.data() + static_cast<std::size_t>(clampIndex(k - 1, m.z)) * plane;
      const float* c = out.s.data() + static_cast<std::size_t>(k) * plane;
      const float* b = out.s.data() + static_cast<std::size_t>(clampIndex(k + 1, m.z)) * plane;
      float* s1 = out.sz.data() + static_cast<std::size_t>(k) * plane;
      float* s2 = out.szz.data() + static_cast<std::size_t>(k) * plane;
      for (std::size_t v = 0; v < plane; ++v) {
        s1[v] =
            static_cast<float>((static_cast<double>(b[v]) - static_cast<double>(a[v])) / (2.0 * h));
        s2[v] = static_cast<float>((static_cast<double>(b[v]) + static_cast<double>(a[v]) -
                                    2.0 * static_cast<double>(c[v])) /
                                   (h * h));
      }
    });
  }
  return out;
}

SymMat3 hessianAt(const SmoothedLevel& s, std::int64_t i, std::int64_t j, std::int64_t k) {
  const Vec3& h = s.s.geometry().spacing();
  const auto sx = static_cast<std::int64_t>(1);
  const std::int64_t sy = s.s.size().x;
  const std::size_t o = s.s.offset(i, j, k);
  const float* p = s.s.data() + o;
  const float* pz = s.sz.data() + o;
  const double c = 2.0 * static_cast<double>(p[0]);
  const auto at = [p](std::int64_t d) { return static_cast<double>(p[d]); };
  const auto atz = [pz](std::int64_t d) { return static_cast<double>(pz[d]); };
  SymMat3 m;
  m.xx = (at(sx) + at(-sx) - c) / (h[0] * h[0]);
  m.yy = (at(sy) + at(-sy) - c) / (h[1] * h[1]);
  m.xy = (at(sx + sy) - at(sx - sy) - at(-sx + sy) + at(-sx - sy)) / (4.0 * h[0] * h[1]);
  m.zz = static_cast<double>(s.szz.data()[o]);
  m.xz = (atz(sx) - atz(-sx)) / (2.0 * h[0]);
  m.yz = (atz(sy) - atz(-sy)) / (2.0 * h[1]);
  return m;
}

ScaleLevel blobResponse(const FloatVolume& hu, const Volume<std::uint8_t>& mask, double sigma_mm,
                        double min_level_sigma_vox) {
  ScaleLevel level;
  level.sigma_mm = sigma_mm;
  level.factor = levelFactor(hu.geometry(), sigma_mm, min_level_sigma_vox);
  level.smoothed = smoothSubsampled(hu, sigma_mm, level.factor);
  level.response = FloatVolume(level.smoothed.s.geometry(), 0.0F);
  const Size3 m = level.smoothed.s.size();
  const Index3 f = level.factor;
  const double s2 = sigma_mm * sigma_mm;
  if (m.x < 3 || m.y < 3 || m.z < 3) {
    return level;  // no interior voxel: no second derivative on this level
  }
  tbb::parallel_for(std::int64_t{1}, m.z - 1, [&](std::int64_t k) {
    for (std::int64_t j = 1; j < m.y - 1; ++j) {
      const std::uint8_t* mrow = mask.data() + mask.offset(0, j * f.j, k * f.k);
      float* out = level.response.data() + level.response.offset(0, j, k);
      for (std::int64_t i = 1; i < m.x - 1; ++i) {
        if (mrow[i * f.i] == 0) {
          continue;
        }
        const SymMat3 h = hessianAt(level.smoothed, i, j, k);
        if (!negativeDefinite(h)) {
          continue;
        }
        out[i] = static_cast<float>(s2 * dotMeasure(eigenvaluesByMagnitude(h)));
      }
    }
  });
  return level;
}

}  // namespace idv::detection
