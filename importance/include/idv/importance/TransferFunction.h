// A 1D transfer function: piecewise-linear colour (0..1) and opacity over the volume's values
// (HU for CT), with opacity given for a reference sampling distance (mm). Baked into a lookup
// table of opacity-corrected, premultiplied samples for one step length before casting.
#pragma once

#include <string>
#include <vector>

#include "idv/importance/Compositing.h"

namespace idv::importance {

struct TfPoint {
  double value = 0.0;  ///< HU / scanner units
  double r = 1.0;
  double g = 1.0;
  double b = 1.0;
  double opacity = 0.0;  ///< for reference_mm
};

class TransferFunction {
 public:
  TransferFunction() = default;
  /// Points are sorted by value; throws InputError for NaN values or opacities outside [0, 1].
  TransferFunction(std::vector<TfPoint> points, double reference_mm = 1.0);

  /// Constant colour and opacity everywhere.
  static TransferFunction constant(double r, double g, double b, double opacity,
                                   double reference_mm = 1.0);

  [[nodiscard]] const std::vector<TfPoint>& points() const { return points_; }
  [[nodiscard]] double referenceMm() const { return reference_mm_; }
  /// Colour and (uncorrected) opacity at a value; clamped outside the points.
  [[nodiscard]] TfPoint evaluate(double value) const;
  [[nodiscard]] bool transparentEverywhere() const;

 private:
  std::vector<TfPoint> points_;
  double reference_mm_ = 1.0;
};

/// The baked table: `size` entries over [lo, hi], premultiplied and corrected for step_mm, plus
/// a range-maximum structure over opacity for empty-space skipping.
class TfTable {
 public:
  TfTable() = default;
  TfTable(const TransferFunction& tf, double lo, double hi, float step_mm, int size = 4096);

  [[nodiscard]] const Rgba& at(float value) const { return entries_[index(value)]; }
  /// The entry `at` takes for `value`.
  [[nodiscard]] std::size_t index(float value) const {
    float x = (value - lo_) * scale_;
    // NaN (a NaN voxel) maps to the first entry: `x > 0` is false for it, unlike std::clamp,
    // which would pass NaN through to the index conversion.
    x = x > 0.0f ? std::min(x, last_) : 0.0f;
    // A signed 32-bit conversion (one instruction; the index is < 2^24).
    return static_cast<std::size_t>(
        static_cast<int>(x + 0.5f));  // NOLINT(bugprone-incorrect-roundings): x >= 0
  }
  [[nodiscard]] const Rgba& entry(std::size_t i) const { return entries_[i]; }
  /// Entry i's opacity per reference length, 1 - (1 - a)^(ref / step) -- what importance
  /// compositing scales by a sparseness (Sec. 4.1) -- computed once instead of per sample.
  [[nodiscard]] float referenceOpacity(std::size_t i) const { return reference_opacity_[i]; }
  /// The sample distance (mm) the entries' opacities are corrected to, and it over the
  /// reference length.
  [[nodiscard]] float stepMm() const { return step_mm_; }
  [[nodiscard]] float stepOverReference() const { return step_over_reference_; }
  /// The transfer function's reference length (mm): its opacities are per this much ray.
  [[nodiscard]] float referenceMm() const { return reference_mm_; }
  /// Largest corrected opacity for values in [a, b].
  [[nodiscard]] float maxOpacity(float a, float b) const;

 private:
  float lo_ = 0.0f;
  float scale_ = 1.0f;
  float last_ = 0.0f;  // index of the last entry
  float reference_mm_ = 1.0f;
  float step_mm_ = 1.0f;
  float step_over_reference_ = 1.0f;
  std::vector<Rgba> entries_;
  std::vector<float> reference_opacity_;
  std::vector<std::vector<float>> sparse_;  // sparse table of opacity maxima
};

}  // namespace idv::importance
