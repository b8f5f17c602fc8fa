// Acquisition effects a phantom spec may ask for. Each is off by default; a phantom runs only
// the effects that are on, in physical order: motion (between DCE phases) -> slice profile
// (slice thickness) -> point-spread blur (partial volume) -> bias field (MR) -> noise.
// Lengths in mm; CT noise in HU, MR noise in scanner units.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "idv/core/Volume.h"

namespace idv::phantoms {

struct EffectSpec {
  double noise_sigma = 20.0;        ///< HU for CT (Gaussian), MR units for MR (Rician)
  double psf_fwhm_mm = 1.0;         ///< isotropic Gaussian point-spread function
  double slice_thickness_mm = 2.5;  ///< width of the rectangular slice profile
  double motion_mm = 1.5;           ///< RMS rigid translation between DCE phases
  double bias_amplitude = 0.15;     ///< peak relative gain deviation of the MR bias field
  bool noise = false;
  bool pve = false;
  bool slice_thickness = false;
  bool motion = false;
  bool bias_field = false;

  /// Parses "noise,pve,slice-thickness,motion,bias" (also "none"); throws InputError naming
  /// an unknown effect.
  static EffectSpec parse(const std::string& list);
  [[nodiscard]] bool any() const { return noise || pve || slice_thickness || motion || bias_field; }
  /// Names of the effects that are on, in the order they run.
  [[nodiscard]] std::vector<std::string> enabled() const;
  [[nodiscard]] nlohmann::json toJson() const;
};

/// Convolves along z with a rectangular slice profile of `width_mm` (fractional end taps).
void applySliceProfile(FloatVolume& v, double width_mm);
/// Separable Gaussian blur with the given FWHM in mm on each axis (anisotropic spacing aware).
void applyGaussianBlur(FloatVolume& v, double fwhm_mm);
/// Multiplies by a smooth low-order polynomial gain field 1 + a * p(x, y, z), |p| <= 1.
void applyBiasField(FloatVolume& v, double amplitude, std::uint64_t seed);
/// Adds white Gaussian noise; deterministic per seed and independent of thread count.
void addGaussianNoise(FloatVolume& v, double sigma, std::uint64_t seed);
/// Rician magnitude noise: sqrt((s + n1)^2 + n2^2) with n1, n2 ~ N(0, sigma).
void addRicianNoise(FloatVolume& v, double sigma, std::uint64_t seed);

}  // namespace idv::phantoms
