#include "idv/phantoms/Effects.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"
#include "idv/phantoms/Rng.h"

namespace idv::phantoms {

EffectSpec EffectSpec::parse(const std::string& list) {
  EffectSpec e;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty() || item == "none") {
      continue;
    }
    if (item == "noise") {
      e.noise = true;
    } else if (item == "pve" || item == "blur") {
      e.pve = true;
    } else if (item == "slice-thickness" || item == "thickness") {
      e.slice_thickness = true;
    } else if (item == "motion") {
      e.motion = true;
    } else if (item == "bias" || item == "bias-field") {
      e.bias_field = true;
    } else {
      throw InputError("unknown phantom effect '" + item +
                       "' (known: noise, pve, slice-thickness, motion, bias)");
    }
  }
  return e;
}

std::vector<std::string> EffectSpec::enabled() const {
  std::vector<std::string> out;
  if (motion) {
    out.emplace_back("motion");
  }
  if (slice_thickness) {
    out.emplace_back("slice-thickness");
  }
  if (pve) {
    out.emplace_back("pve");
  }
  if (bias_field) {
    out.emplace_back("bias");
  }
  if (noise) {
    out.emplace_back("noise");
  }
  return out;
}

nlohmann::json EffectSpec::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  if (motion) {
    j["motion"] = {{"rms_mm", motion_mm}};
  }
  if (slice_thickness) {
    j["slice-thickness"] = {{"width_mm", slice_thickness_mm}};
  }
  if (pve) {
    j["pve"] = {{"psf_fwhm_mm", psf_fwhm_mm}};
  }
  if (bias_field) {
    j["bias"] = {{"amplitude", bias_amplitude}};
  }
  if (noise) {
    j["noise"] = {{"sigma", noise_sigma}};
  }
  return j;
}

namespace {

/// 1D convolution of v along `axis` with a symmetric kernel (index 0 = centre), clamping at
/// the borders (replicate), parallel over the other two axes.
void convolveAxis(FloatVolume& v, int axis, const std::vector<double>& kernel) {
  const Size3 n = v.size();
  const std::int64_t len = axis == 0 ? n.x : axis == 1 ? n.y : n.z;
  const std::int64_t stride = axis == 0 ? 1 : axis == 1 ? n.x : n.x * n.y;
  const auto radius = static_cast<std::int64_t>(kernel.size()) - 1;
  if (radius == 0 || len == 1) {
    return;
  }
  // Lines are enumerated by their first voxel.
  const std::int64_t lines = n.count() / len;
  float* data = v.data();
  parallelFor(std::int64_t{0}, lines, [&](std::int64_t line) {
    std::int64_t startOffset = 0;
    if (axis == 0) {
      startOffset = line * n.x;
    } else if (axis == 1) {
      const std::int64_t k = line / n.x;
      const std::int64_t i = line % n.x;
      startOffset = i + k * n.x * n.y;
    } else {
      startOffset = line;
    }
    std::vector<float> in(static_cast<std::size_t>(len));
    for (std::int64_t t = 0; t < len; ++t) {
      in[static_cast<std::size_t>(t)] = data[startOffset + t * stride];
    }
    for (std::int64_t t = 0; t < len; ++t) {
      double acc = kernel[0] * static_cast<double>(in[static_cast<std::size_t>(t)]);
      for (std::int64_t r = 1; r <= radius; ++r) {
        const std::int64_t lo = std::max<std::int64_t>(0, t - r);
        const std::int64_t hi = std::min<std::int64_t>(len - 1, t + r);
        acc += kernel[static_cast<std::size_t>(r)] *
               (static_cast<double>(in[static_cast<std::size_t>(lo)]) +
                static_cast<double>(in[static_cast<std::size_t>(hi)]));
      }
      data[startOffset + t * stride] = static_cast<float>(acc);
    }
  });
}

std::vector<double> gaussianKernel(double sigmaVoxels) {
  const auto radius = static_cast<std::size_t>(std::ceil(3.0 * sigmaVoxels));
  std::vector<double> k(radius + 1);
  double sum = 0.0;
  for (std::size_t r = 0; r <= radius; ++r) {
    k[r] = std::exp(-0.5 * static_cast<double>(r * r) / (sigmaVoxels * sigmaVoxels));
    sum += (r == 0 ? 1.0 : 2.0) * k[r];
  }
  for (double& w : k) {
    w /= sum;
  }
  return k;
}

/// A counter-based normal deviate: the same value for voxel v whatever the thread layout.
double hashedNormal(std::uint64_t seed, std::uint64_t v, std::uint64_t stream) {
  auto mix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  };
  const std::uint64_t h1 = mix(seed ^ mix(v * 2 + stream * 0x5851f42d4c957f2dull));
  const std::uint64_t h2 = mix(h1);
  const double u1 = (static_cast<double>(h1 >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace

void applySliceProfile(FloatVolume& v, double width_mm) {
  const double w = width_mm / v.geometry().spacing()[2];  // profile width in slices
  if (w <= 1.0) {
    return;  // the profile is no wider than a slice: nothing to average
  }
  const double half = 0.5 * w;
  const auto radius = static_cast<std::size_t>(std::ceil(half - 0.5));
  std::vector<double> k(radius + 1, 1.0);
  // The outermost tap covers only the part of its slice inside the profile.
  const double edge = half - (static_cast<double>(radius) - 0.5);
  k[radius] = std::clamp(edge, 0.0, 1.0);
  double sum = k[0];
  for (std::size_t r = 1; r <= radius; ++r) {
    sum += 2.0 * k[r];
  }
  for (double& x : k) {
    x /= sum;
  }
  convolveAxis(v, 2, k);
}

void applyGaussianBlur(FloatVolume& v, double fwhm_mm) {
  const double sigma_mm = fwhm_mm / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  for (int axis = 0; axis < 3; ++axis) {
    const double sv = sigma_mm / v.geometry().spacing()[static_cast<std::size_t>(axis)];
    if (sv < 0.05) {
      continue;  // negligible on this axis
    }
    convolveAxis(v, axis, gaussianKernel(sv));
  }
}

void applyBiasField(FloatVolume& v, double amplitude, std::uint64_t seed) {
  Rng rng(seed);
  double c[6];
  for (double& x : c) {
    x = rng.uniform(-1.0, 1.0);
  }
  double norm1 = 0.0;
  for (double x : c) {
    norm1 += std::abs(x);
  }
  const Size3 n = v.size();
  parallelFor(std::int64_t{0}, n.z, [&](std::int64_t k) {
    const double z =
        2.0 * static_cast<double>(k) / std::max<double>(1.0, static_cast<double>(n.z - 1)) - 1.0;
    for (std::int64_t j = 0; j < n.y; ++j) {
      const double y =
          2.0 * static_cast<double>(j) / std::max<double>(1.0, static_cast<double>(n.y - 1)) - 1.0;
      for (std::int64_t i = 0; i < n.x; ++i) {
        const double x =
            2.0 * static_cast<double>(i) / std::max<double>(1.0, static_cast<double>(n.x - 1)) -
            1.0;
        const double p =
            (c[0] * x + c[1] * y + c[2] * z + c[3] * x * y + c[4] * y * z + c[5] * x * x) / norm1;
        v.at(i, j, k) =
            static_cast<float>(static_cast<double>(v.at(i, j, k)) * (1.0 + amplitude * p));
      }
    }
  });
}

void addGaussianNoise(FloatVolume& v, double sigma, std::uint64_t seed) {
  auto data = v.voxels();
  parallelFor(std::size_t{0}, data.size(), [&](std::size_t i) {
    data[i] = static_cast<float>(static_cast<double>(data[i]) + sigma * hashedNormal(seed, i, 0));
  });
}

void addRicianNoise(FloatVolume& v, double sigma, std::uint64_t seed) {
  auto data = v.voxels();
  parallelFor(std::size_t{0}, data.size(), [&](std::size_t i) {
    const double re = static_cast<double>(data[i]) + sigma * hashedNormal(seed, i, 0);
    const double im = sigma * hashedNormal(seed, i, 1);
    data[i] = static_cast<float>(std::sqrt(re * re + im * im));
  });
}

}  // namespace idv::phantoms
