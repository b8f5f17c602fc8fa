#include "idv/dicom/SliceSorting.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "idv/core/Errors.h"

namespace idv::dicom {

namespace {

constexpr double kSamePosition = 0.01;  // mm
constexpr double kFitSlack = 0.01;      // mm beyond the written precision (rule 4)

/// Largest error along the unit vector u of a position whose values are written to `quantum`.
double roundingAlong(const Vec3& u, const Vec3& quantum) {
  return 0.5 *
         (quantum[0] * std::abs(u[0]) + quantum[1] * std::abs(u[1]) + quantum[2] * std::abs(u[2]));
}

/// How far a slice may stray from the fitted grid beyond rounding: 0.01 mm or 0.5% of a gap.
double residualSlack(double spacing) {
  return std::max(kFitSlack, 0.005 * spacing);
}

/// y = a + b x by least squares (b = 0 when x does not vary).
struct LineFit {
  double a = 0.0;
  double b = 0.0;
};

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double mx = 0.0;
  double my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  LineFit f;
  f.b = sxx > 0.0 ? sxy / sxx : 0.0;
  f.a = my - f.b * mx;
  return f;
}

Vec3 normalOf(const FrameInfo& f) {
  return normalized(cross(f.row, f.col));
}

std::string mm(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// Positions along n of `subset`, rounded to the tolerance, as a sorted set signature.
std::vector<long long> positionSignature(const std::vector<FrameInfo>& frames,
                                         const std::vector<std::size_t>& subset, const Vec3& n) {
  std::vector<long long> sig;
  sig.reserve(subset.size());
  for (std::size_t i : subset) {
    sig.push_back(std::llround(dot(frames[i].position, n) / kSamePosition));
  }
  std::sort(sig.begin(), sig.end());
  return sig;
}

bool hasDuplicates(std::vector<long long> sig) {
  return std::adjacent_find(sig.begin(), sig.end()) != sig.end();
}

struct Key {
  const char* name;
  double (*value)(const FrameInfo&);  // < 0 = absent
};

const Key kKeys[] = {
    {"TemporalPositionIdentifier",
     [](const FrameInfo& f) { return static_cast<double>(f.temporal_position); }},
    {"TriggerTime", [](const FrameInfo& f) { return f.trigger_time_ms; }},
    {"AcquisitionNumber",
     [](const FrameInfo& f) { return static_cast<double>(f.acquisition_number); }},
    {"AcquisitionTime", [](const FrameInfo& f) { return f.acquisition_time_s; }},
};

/// Spacing and orientation checks every stacking rule relies on.
void validateFrames(const std::vector<FrameInfo>& frames, const std::vector<std::size_t>& subset) {
  for (std::size_t i : subset) {
    const FrameInfo& f = frames[i];
    if (!(f.row_spacing > 0.0) || !(f.col_spacing > 0.0) || !std::isfinite(f.row_spacing) ||
        !std::isfinite(f.col_spacing)) {
      throw InputError(f.file + ": PixelSpacing is missing, zero, negative or not finite (" +
                       mm(f.row_spacing) + "\\" + mm(f.col_spacing) + ")");
    }
    const bool finite = std::isfinite(dot(f.row, f.row)) && std::isfinite(dot(f.col, f.col)) &&
                        std::isfinite(dot(f.position, f.position));
    if (!finite || std::abs(norm(f.row) - 1.0) > 1e-3 || std::abs(norm(f.col) - 1.0) > 1e-3 ||
        std::abs(dot(f.row, f.col)) > 1e-3) {
      throw InputError(f.file + ": ImageOrientationPatient is not two orthonormal unit vectors" +
                       (finite ? std::string() : std::string(" (or a value is not finite)")));
    }
  }
}

}  // namespace

PhaseSplit splitPhases(const std::vector<FrameInfo>& frames) {
  PhaseSplit split;
  std::vector<std::size_t> all(frames.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i] = i;
  }
  if (frames.empty()) {
    return split;
  }
  validateFrames(frames, all);
  const Vec3 n = normalOf(frames.front());
  if (!hasDuplicates(positionSignature(frames, all, n))) {
    split.phases.push_back(all);
    split.times_s.push_back(0.0);
    return split;
  }
  for (const Key& key : kKeys) {
    std::map<double, std::vector<std::size_t>> groups;
    bool present = true;
    for (std::size_t i : all) {
      const double v = key.value(frames[i]);
      if (!(v >= 0.0)) {
        present = false;
        break;
      }
      groups[v].push_back(i);
    }
    if (!present || groups.size() < 2) {
      continue;
    }
    const auto first = positionSignature(frames, groups.begin()->second, n);
    bool consistent = !hasDuplicates(first);
    for (const auto& [v, members] : groups) {
      consistent = consistent && positionSignature(frames, members, n) == first;
    }
    if (!consistent) {
      continue;
    }
    split.key = key.name;
    // Phase times: the trigger time when it split the phases; otherwise the acquisition time
    // when every phase has a distinct one, else the trigger time, else the phase index.
    auto earliest = [&](const std::vector<std::size_t>& members, auto get) {
      double t = std::numeric_limits<double>::infinity();
      for (std::size_t i : members) {
        const double v = get(frames[i]);
        t = v >= 0.0 ? std::min(t, v) : t;
      }
      return t;
    };
    std::vector<double> acq;
    std::vector<double> trig;
    for (const auto& [v, members] : groups) {
      acq.push_back(earliest(members, [](const FrameInfo& f) { return f.acquisition_time_s; }));
      trig.push_back(
          earliest(members, [](const FrameInfo& f) { return f.trigger_time_ms / 1000.0; }));
    }
    auto usable = [](std::vector<double> t) {
      std::sort(t.begin(), t.end());
      return std::isfinite(t.back()) && std::adjacent_find(t.begin(), t.end()) == t.end();
    };
    const bool byTrigger = std::string(key.name) == "TriggerTime" || (!usable(acq) && usable(trig));
    std::vector<std::pair<double, std::vector<std::size_t>>> phases;
    std::size_t g = 0;
    for (const auto& [v, members] : groups) {
      const double t = byTrigger ? trig[g] : usable(acq) ? acq[g] : static_cast<double>(g);
      phases.emplace_back(t, members);
      ++g;
    }
    std::stable_sort(phases.begin(), phases.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [t, members] : phases) {
      split.phases.push_back(members);
      split.times_s.push_back(t - phases.front().first);
    }
    return split;
  }
  // Name two frames that collide.
  std::vector<std::pair<long long, std::size_t>> byPos;
  byPos.reserve(all.size());
  for (std::size_t i : all) {
    byPos.emplace_back(std::llround(dot(frames[i].position, n) / kSamePosition), i);
  }
  std::sort(byPos.begin(), byPos.end());
  for (std::size_t i = 1; i < byPos.size(); ++i) {
    if (byPos[i].first == byPos[i - 1].first) {
      const FrameInfo& a = frames[byPos[i - 1].second];
      const FrameInfo& b = frames[byPos[i].second];
      throw InputError(a.file + ": duplicate slice position " + mm(dot(a.position, n)) +
                       " mm (also in " + b.file +
                       ") and no temporal attribute tells the phases apart");
    }
  }
  throw InputError("duplicate slice positions");
}

SortedStack sortStack(const std::vector<FrameInfo>& frames,
                      const std::vector<std::size_t>& subset) {
  if (subset.empty()) {
    throw InputError("no frames to stack");
  }
  const FrameInfo& ref = frames[subset.front()];
  const Vec3 n = normalOf(ref);
  for (std::size_t i : subset) {
    const FrameInfo& f = frames[i];
    if (f.rows != ref.rows || f.columns != ref.columns || norm(f.row - ref.row) > 1e-4 ||
        norm(f.col - ref.col) > 1e-4 || std::abs(f.row_spacing - ref.row_spacing) > 1e-4 ||
        std::abs(f.col_spacing - ref.col_spacing) > 1e-4) {
      throw InputError(f.file + ": slice layout differs from " + ref.file +
                       " (size, spacing or orientation); not stacked together");
    }
  }
  validateFrames(frames, subset);
  SortedStack out;
  out.order = subset;
  std::stable_sort(out.order.begin(), out.order.end(), [&](std::size_t a, std::size_t b) {
    return dot(frames[a].position, n) < dot(frames[b].position, n);
  });
  std::vector<double> depth;
  for (std::size_t i : out.order) {
    depth.push_back(dot(frames[i].position, n));
  }
  for (std::size_t s = 1; s < depth.size(); ++s) {
    if (depth[s] - depth[s - 1] < kSamePosition) {
      throw InputError(frames[out.order[s]].file + ": duplicate slice position " + mm(depth[s]) +
                       " mm (also in " + frames[out.order[s - 1]].file + ")");
    }
  }

  // The precision of each position value: the finest it was written with in this stack.
  Vec3 quantum = frames[subset.front()].position_quantum;
  for (std::size_t i : subset) {
    for (int c = 0; c < 3; ++c) {
      quantum[c] = std::min(quantum[c], frames[i].position_quantum[c]);
    }
  }
  const double errAlong = roundingAlong(n, quantum);
  const double errPlane =
      std::max(roundingAlong(ref.row, quantum), roundingAlong(ref.col, quantum));

  // Rule 4: slice numbers from the median gap, then a straight-line fit of depth.
  double spacing = ref.row_spacing;  // one slice: thickness unknown, use the in-plane spacing
  std::vector<double> number(depth.size(), 0.0);
  std::vector<double> gaps;
  double median = spacing;
  bool regular = true;
  if (depth.size() > 1) {
    for (std::size_t s = 1; s < depth.size(); ++s) {
      gaps.push_back(depth[s] - depth[s - 1]);
    }
    std::vector<double> sorted = gaps;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    median = sorted[sorted.size() / 2];
    for (std::size_t s = 1; s < depth.size(); ++s) {
      number[s] = number[s - 1] + std::max(1.0, std::round(gaps[s - 1] / median));
    }
    const LineFit fit = fitLine(number, depth);
    for (std::size_t s = 0; s < depth.size(); ++s) {
      out.max_residual_mm =
          std::max(out.max_residual_mm, std::abs(depth[s] - (fit.a + fit.b * number[s])));
    }
    regular = fit.b > 0.0 && out.max_residual_mm <= errAlong + residualSlack(fit.b);
    spacing = regular ? fit.b : median;
  }
  out.irregular = !regular;

  // Rule 5: in-plane offsets from the first slice, fitted as a line of depth.
  const Vec3 p0 = frames[out.order.front()].position;
  std::vector<double> alongRow(depth.size());
  std::vector<double> alongCol(depth.size());
  std::vector<double> rel(depth.size());
  for (std::size_t s = 0; s < out.order.size(); ++s) {
    const Vec3 d = frames[out.order[s]].position - p0;
    const Vec3 inPlane = d - dot(d, n) * n;
    alongRow[s] = dot(inPlane, ref.row);
    alongCol[s] = dot(inPlane, ref.col);
    rel[s] = depth[s] - depth.front();
  }
  double slopeRow = 0.0;
  double slopeCol = 0.0;
  if (depth.size() > 1) {
    slopeRow = fitLine(rel, alongRow).b;
    slopeCol = fitLine(rel, alongCol).b;
  }
  const double shiftOverStack = std::hypot(slopeRow, slopeCol) * rel.back();
  const bool tilted = shiftOverStack > 3.0 * errPlane + 2.0 * kFitSlack;
  // The source pixel that lands on output pixel (i, j) is (i - du, j - dv).
  std::vector<double> du(out.order.size(), 0.0);
  std::vector<double> dv(out.order.size(), 0.0);
  if (tilted) {
    for (std::size_t s = 0; s < out.order.size(); ++s) {
      du[s] = slopeRow * rel[s] / ref.col_spacing;
      dv[s] = slopeCol * rel[s] / ref.row_spacing;
    }
    out.tilt_deg = std::atan(std::hypot(slopeRow, slopeCol)) * 180.0 / std::numbers::pi;
    out.warnings.push_back("gantry tilt of " + mm(out.tilt_deg) +
                           " degrees detected; slices sheared onto an orthogonal grid");
  }

  auto recipeFrom = [&](std::size_t sa, std::size_t sb, double weight) {
    SliceRecipe r;
    r.a = out.order[sa];
    r.b = out.order[sb];
    r.weight = sa == sb ? 0.0 : weight;
    r.du_a = du[sa];
    r.dv_a = dv[sa];
    r.du_b = du[sb];
    r.dv_b = dv[sb];
    return r;
  };
  std::size_t count = 1;
  if (depth.size() == 1) {
    out.recipes.push_back(recipeFrom(0, 0, 0.0));
  } else if (regular) {
    // Every source slice is copied onto its number; skipped numbers are interpolated.
    count = static_cast<std::size_t>(number.back()) + 1;
    std::size_t s = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const auto kd = static_cast<double>(k);
      while (s + 1 < number.size() && number[s + 1] <= kd) {
        ++s;
      }
      out.recipes.push_back(
          number[s] == kd ? recipeFrom(s, s, 0.0)
                          : recipeFrom(s, s + 1, (kd - number[s]) / (number[s + 1] - number[s])));
    }
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      const auto skipped = static_cast<long>(number[g + 1] - number[g]) - 1;
      if (skipped > 0) {
        out.warnings.push_back(std::to_string(skipped) + " missing slice(s) between " +
                               mm(depth[g]) + " and " + mm(depth[g + 1]) + " mm (spacing " +
                               mm(spacing) + " mm); interpolated");
      }
    }
  } else {
    // Irregular: a grid of about the median spacing from the first to the last slice.
    const double extent = depth.back() - depth.front();
    count = static_cast<std::size_t>(std::max(1LL, std::llround(extent / median))) + 1;
    spacing = extent / static_cast<double>(count - 1);
    const double same = std::min(errAlong + kFitSlack, 0.25 * spacing);
    std::size_t s = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const double target =
          k + 1 == count ? depth.back() : depth.front() + static_cast<double>(k) * spacing;
      while (s + 1 < depth.size() && depth[s + 1] <= target) {
        ++s;
      }
      if (std::abs(depth[s] - target) <= same || s + 1 == depth.size()) {
        out.recipes.push_back(recipeFrom(s, s, 0.0));
      } else if (std::abs(depth[s + 1] - target) <= same) {
        out.recipes.push_back(recipeFrom(s + 1, s + 1, 0.0));
      } else {
        out.recipes.push_back(
            recipeFrom(s, s + 1, (target - depth[s]) / (depth[s + 1] - depth[s])));
      }
    }
    bool named = false;
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      const double multiple = std::max(1.0, std::round(gaps[g] / median));
      if (std::abs(gaps[g] - multiple * median) <= 2.0 * errAlong + residualSlack(median)) {
        continue;
      }
      named = true;
      out.warnings.push_back("irregular slice spacing: " + mm(gaps[g]) + " mm between positions " +
                             mm(depth[g]) + " and " + mm(depth[g + 1]) + " mm (median " +
                             mm(median) + " mm); resampled onto " + std::to_string(count) +
                             " slices of " + mm(spacing) + " mm from the first to the last");
    }
    if (!named) {
      out.warnings.push_back("slice positions stray up to " + mm(out.max_residual_mm) +
                             " mm from a regular grid (beyond the " + mm(errAlong) +
                             " mm their text was written to); resampled onto " +
                             std::to_string(count) + " slices of " + mm(spacing) +
                             " mm from the first to the last");
    }
  }
  for (const SliceRecipe& r : out.recipes) {
    out.resampled = out.resampled || r.weight != 0.0 || r.du_a != 0.0 || r.dv_a != 0.0;
  }
  const Mat3 direction{ref.row[0], ref.col[0], n[0],       ref.row[1], ref.col[1],
                       n[1],       ref.row[2], ref.col[2], n[2]};
  out.geometry = Geometry(Size3{ref.columns, ref.rows, static_cast<std::int64_t>(count)},
                          Vec3{ref.col_spacing, ref.row_spacing, spacing}, p0, direction);
  return out;
}

}  // namespace idv::dicom
