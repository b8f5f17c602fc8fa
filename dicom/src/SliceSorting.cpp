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

  double spacing = ref.row_spacing;  // one slice: thickness unknown, use the in-plane spacing
  if (depth.size() > 1) {
    std::vector<double> gaps;
    for (std::size_t s = 1; s < depth.size(); ++s) {
      gaps.push_back(depth[s] - depth[s - 1]);
    }
    std::vector<double> sorted = gaps;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    spacing = sorted[sorted.size() / 2];
    for (std::size_t s = 0; s < gaps.size(); ++s) {
      const double tol = std::max(0.01, 0.01 * spacing);
      if (std::abs(gaps[s] - spacing) <= tol) {
        continue;
      }
      const double ratio = gaps[s] / spacing;
      const long m = std::lround(ratio);
      if (m >= 2 && std::abs(ratio - static_cast<double>(m)) < 0.05) {
        out.warnings.push_back(std::to_string(m - 1) + " missing slice(s) between " + mm(depth[s]) +
                               " and " + mm(depth[s + 1]) + " mm (spacing " + mm(spacing) +
                               " mm); interpolated");
      } else {
        out.warnings.push_back("irregular slice spacing: " + mm(gaps[s]) +
                               " mm between positions " + mm(depth[s]) + " and " +
                               mm(depth[s + 1]) + " mm (median " + mm(spacing) +
                               " mm); resampled to the median");
      }
    }
  }

  // In-plane offsets of each slice relative to the first: non-zero means gantry tilt.
  const Vec3 p0 = frames[out.order.front()].position;
  std::vector<double> du(out.order.size());
  std::vector<double> dv(out.order.size());
  double maxShift = 0.0;
  for (std::size_t s = 0; s < out.order.size(); ++s) {
    const Vec3 d = frames[out.order[s]].position - p0;
    const Vec3 inPlane = d - dot(d, n) * n;
    // The source pixel that lands on output pixel (i, j) is (i - du, j - dv).
    du[s] = dot(inPlane, ref.row) / ref.col_spacing;
    dv[s] = dot(inPlane, ref.col) / ref.row_spacing;
    if (s > 0) {
      maxShift = std::max(maxShift, norm(inPlane) / static_cast<double>(s));
    }
  }
  if (maxShift <= 0.01) {
    // Rounding of the DS strings, not a tilt: no shear.
    std::fill(du.begin(), du.end(), 0.0);
    std::fill(dv.begin(), dv.end(), 0.0);
  } else {
    const double along = (depth.back() - depth.front()) /
                         static_cast<double>(std::max<std::size_t>(1, depth.size() - 1));
    out.tilt_deg = std::atan2(maxShift, along) * 180.0 / std::numbers::pi;
    out.warnings.push_back("gantry tilt of " + mm(out.tilt_deg) +
                           " degrees detected; slices sheared onto an orthogonal grid");
  }

  const auto count =
      depth.size() == 1
          ? std::size_t{1}
          : static_cast<std::size_t>(std::llround((depth.back() - depth.front()) / spacing)) + 1;
  std::size_t s = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double target = depth.front() + static_cast<double>(k) * spacing;
    while (s + 1 < depth.size() && depth[s + 1] < target - kSamePosition) {
      ++s;
    }
    SliceRecipe r;
    r.a = out.order[s];
    r.du_a = du[s];
    r.dv_a = dv[s];
    if (std::abs(depth[s] - target) <= kSamePosition || s + 1 == depth.size()) {
      r.b = r.a;
      r.weight = 0.0;
    } else if (std::abs(depth[s + 1] - target) <= kSamePosition) {
      r.a = r.b = out.order[s + 1];
      r.du_a = r.du_b = du[s + 1];
      r.dv_a = r.dv_b = dv[s + 1];
      r.weight = 0.0;
    } else {
      r.b = out.order[s + 1];
      r.weight = (target - depth[s]) / (depth[s + 1] - depth[s]);
      r.du_b = du[s + 1];
      r.dv_b = dv[s + 1];
    }
    if (r.a == r.b) {
      r.du_b = r.du_a;
      r.dv_b = r.dv_a;
    }
    out.resampled = out.resampled || r.weight != 0.0 || r.du_a != 0.0 || r.dv_a != 0.0;
    out.recipes.push_back(r);
  }
  const Mat3 direction{ref.row[0], ref.col[0], n[0],       ref.row[1], ref.col[1],
                       n[1],       ref.row[2], ref.col[2], n[2]};
  out.geometry = Geometry(Size3{ref.columns, ref.rows, static_cast<std::int64_t>(count)},
                          Vec3{ref.col_spacing, ref.row_spacing, spacing}, p0, direction);
  return out;
}

}  // namespace idv::dicom
