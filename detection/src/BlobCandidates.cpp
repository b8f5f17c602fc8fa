#include "idv/detection/BlobCandidates.h"

#include <algorithm>
#include <cmath>

#include "idv/core/Parallel.h"

namespace idv::detection {

std::vector<BlobMaximum> localMaxima(const ScaleLevel& level, int scale, double threshold,
                                     std::size_t max_count) {
  const FloatVolume& r = level.response;
  const Size3 m = r.size();
  std::vector<std::vector<BlobMaximum>> found(
      static_cast<std::size_t>(std::max<std::int64_t>(m.z, 0)));  // per slice
  const auto t = static_cast<float>(threshold);
  if (m.x < 3 || m.y < 3 || m.z < 3) {
    return {};
  }
  parallelFor(std::int64_t{1}, m.z - 1, [&](std::int64_t k) {
    auto& local = found[static_cast<std::size_t>(k)];
    for (std::int64_t j = 1; j < m.y - 1; ++j) {
      for (std::int64_t i = 1; i < m.x - 1; ++i) {
        const float v = r.at(i, j, k);
        if (v <= t) {
          continue;
        }
        // Strict against earlier neighbours, non-strict against later ones: one voxel of a
        // plateau is kept.
        bool peak = true;
        for (std::int64_t dk = -1; dk <= 1 && peak; ++dk) {
          for (std::int64_t dj = -1; dj <= 1 && peak; ++dj) {
            for (std::int64_t di = -1; di <= 1; ++di) {
              if (di == 0 && dj == 0 && dk == 0) {
                continue;
              }
              const float w = r.at(i + di, j + dj, k + dk);
              const bool earlier = dk < 0 || (dk == 0 && (dj < 0 || (dj == 0 && di < 0)));
              if (earlier ? w >= v : w > v) {
                peak = false;
                break;
              }
            }
          }
        }
        if (!peak) {
          continue;
        }
        BlobMaximum b;
        b.center_lps = r.geometry().indexToLps(Index3{i, j, k});
        b.scale = scale;
        b.response = static_cast<double>(v);
        b.eigen = eigenvaluesByMagnitude(hessianAt(level, i, j, k));
        local.push_back(b);
      }
    }
  });
  std::vector<BlobMaximum> all;
  for (const std::vector<BlobMaximum>& v : found) {
    all.insert(all.end(), v.begin(), v.end());
  }
  // Deterministic whatever the thread schedule: by response, then position.
  std::sort(all.begin(), all.end(), [](const BlobMaximum& a, const BlobMaximum& b) {
    if (a.response != b.response) {
      return a.response > b.response;
    }
    return a.center_lps < b.center_lps;
  });
  if (all.size() > max_count) {
    all.resize(max_count);
  }
  return all;
}

std::vector<BlobCandidate> mergeAcrossScales(std::vector<BlobMaximum> maxima,
                                             const std::vector<double>& sigmas_mm,
                                             std::size_t max_count) {
  std::sort(maxima.begin(), maxima.end(), [](const BlobMaximum& a, const BlobMaximum& b) {
    if (a.response != b.response) {
      return a.response > b.response;
    }
    if (a.scale != b.scale) {
      return a.scale < b.scale;
    }
    return a.center_lps < b.center_lps;
  });
  const double root3 = std::sqrt(3.0);
  std::vector<BlobCandidate> out;
  std::size_t plainCount = 0;
  std::size_t subsolidCount = 0;
  for (const BlobMaximum& m : maxima) {
    bool merged = false;
    for (BlobCandidate& c : out) {
      const double rc = root3 * sigmas_mm[static_cast<std::size_t>(c.scale)];
      const Vec3 d = m.center_lps - c.center_lps;
      if (dot(d, d) < rc * rc) {
        if (c.subsolid == m.subsolid) {
          double& best = c.scale_response[static_cast<std::size_t>(m.scale)];
          best = std::max(best, m.response);
        }
        merged = true;
        break;
      }
    }
    if (merged) {
      continue;
    }
    std::size_t& count = m.subsolid ? subsolidCount : plainCount;
    if (count >= max_count) {
      continue;
    }
    ++count;
    BlobCandidate c;
    c.center_lps = m.center_lps;
    c.scale = m.scale;
    c.response = m.response;
    c.eigen = m.eigen;
    c.subsolid = m.subsolid;
    c.scale_response.assign(sigmas_mm.size(), 0.0);
    c.scale_response[static_cast<std::size_t>(m.scale)] = m.response;
    out.push_back(c);
  }
  // Scale refinement: a parabola in log sigma through the neighbouring scales.
  for (BlobCandidate& c : out) {
    const auto s = static_cast<std::size_t>(c.scale);
    c.sigma_mm = sigmas_mm[s];
    if (s == 0 || s + 1 >= sigmas_mm.size()) {
      continue;
    }
    const double a = c.scale_response[s - 1];
    const double b = c.scale_response[s];
    const double d = c.scale_response[s + 1];
    const double denom = a - 2.0 * b + d;
    if (a <= 0.0 || d <= 0.0 || denom >= 0.0) {
      continue;
    }
    const double delta = std::clamp(0.5 * (a - d) / denom, -0.5, 0.5);
    const double la = std::log(sigmas_mm[s]);
    const double step =
        delta >= 0.0 ? std::log(sigmas_mm[s + 1]) - la : la - std::log(sigmas_mm[s - 1]);
    c.sigma_mm = std::exp(la + delta * step);
  }
  return out;
}

}  // namespace idv::detection
