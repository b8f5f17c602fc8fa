#include "idv/importance/TransferFunction.h"

#include <algorithm>
#include <cmath>

#include "Sparseness.h"
#include "idv/core/Errors.h"

namespace idv::importance {

TransferFunction::TransferFunction(std::vector<TfPoint> points, double reference_mm)
    : points_(std::move(points)), reference_mm_(reference_mm) {
  if (!(reference_mm_ > 0.0) || !std::isfinite(reference_mm_)) {
    throw InputError("transfer function: reference distance must be positive");
  }
  for (const TfPoint& p : points_) {
    if (!std::isfinite(p.value) || !(p.opacity >= 0.0 && p.opacity <= 1.0) || !std::isfinite(p.r) ||
        !std::isfinite(p.g) || !std::isfinite(p.b)) {
      throw InputError("transfer function: point at value " + std::to_string(p.value) +
                       " needs finite colour and opacity in [0, 1]");
    }
  }
  std::stable_sort(points_.begin(), points_.end(),
                   [](const TfPoint& a, const TfPoint& b) { return a.value < b.value; });
}

TransferFunction TransferFunction::constant(double r, double g, double b, double opacity,
                                            double reference_mm) {
  return TransferFunction({{-1e9, r, g, b, opacity}, {1e9, r, g, b, opacity}}, reference_mm);
}

TfPoint TransferFunction::evaluate(double value) const {
  if (points_.empty()) {
    return {value, 0, 0, 0, 0};
  }
  if (!(value > points_.front().value)) {  // also NaN: the first point, never past the end
    return points_.front();
  }
  if (value >= points_.back().value) {
    return points_.back();
  }
  const auto it = std::upper_bound(points_.begin(), points_.end(), value,
                                   [](double v, const TfPoint& p) { return v < p.value; });
  const TfPoint& b = *it;
  const TfPoint& a = *(it - 1);
  const double w = (b.value > a.value) ? (value - a.value) / (b.value - a.value) : 0.0;
  return {value, a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b),
          a.opacity + w * (b.opacity - a.opacity)};
}

bool TransferFunction::transparentEverywhere() const {
  return std::all_of(points_.begin(), points_.end(),
                     [](const TfPoint& p) { return p.opacity <= 0.0; });
}

TfTable::TfTable(const TransferFunction& tf, double lo, double hi, float step_mm, int size) {
  if (hi <= lo) {
    hi = lo + 1.0;
  }
  lo_ = static_cast<float>(lo);
  reference_mm_ = static_cast<float>(tf.referenceMm());
  scale_ = static_cast<float>((size - 1) / (hi - lo));
  entries_.resize(static_cast<std::size_t>(size));
  last_ = static_cast<float>(size - 1);
  for (int i = 0; i < size; ++i) {
    const double v = lo + (hi - lo) * i / (size - 1);
    const TfPoint p = tf.evaluate(v);
    const float a = correctOpacity(static_cast<float>(p.opacity), step_mm,
                                   static_cast<float>(tf.referenceMm()));
    entries_[static_cast<std::size_t>(i)] = {
        static_cast<float>(p.r) * a, static_cast<float>(p.g) * a, static_cast<float>(p.b) * a, a};
  }
  // The same expression the sparseness scaling evaluates (Sparseness.h), so a sample taking
  // this entry's value gets the same bits.
  step_mm_ = step_mm;
  step_over_reference_ = step_mm / reference_mm_;
  reference_opacity_.resize(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    reference_opacity_[i] = detail::referenceOpacity(entries_[i].a, step_over_reference_);
  }
  // Sparse table: sparse_[l][i] = max opacity of entries [i, i + 2^l).
  sparse_.emplace_back(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    sparse_[0][i] = entries_[i].a;
  }
  for (std::size_t len = 2; len <= entries_.size(); len *= 2) {
    const auto& prev = sparse_.back();
    std::vector<float> next(entries_.size() - len + 1);
    for (std::size_t i = 0; i < next.size(); ++i) {
      next[i] = std::max(prev[i], prev[i + len / 2]);
    }
    sparse_.push_back(std::move(next));
  }
}

float TfTable::maxOpacity(float a, float b) const {
  auto index = [&](float v) {
    const float x = std::clamp((v - lo_) * scale_, 0.0f, static_cast<float>(entries_.size() - 1));
    return static_cast<std::size_t>(x + 0.5f);  // NOLINT(bugprone-incorrect-roundings): x >= 0
  };
  std::size_t i = index(std::min(a, b));
  std::size_t j = index(std::max(a, b));
  const std::size_t len = j - i + 1;
  std::size_t level = 0;
  while ((std::size_t{2} << level) <= len) {
    ++level;
  }
  return std::max(sparse_[level][i], sparse_[level][j + 1 - (std::size_t{1} << level)]);
}

}  // namespace idv::importance
