#include "idv/detection/BlobCandidates.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "idv/core/Parallel.h"

namespace idv::detection {

namespace {

/// The maxima of level slice k above t (HU), from the responses of slices k - 1, k and k + 1
/// (planes of grid's x * y; grid maps their indices to LPS): strict against earlier neighbours,
/// non-strict against later ones, so one voxel of a plateau is kept.
void slicePeaks(const ScaleLevel& level, const Geometry& grid, int scale, float t, std::int64_t k,
                const std::array<const float*, 3>& r, std::vector<BlobMaximum>& out) {
  const Size3 m = grid.size();
  const auto at = [&](std::int64_t i, std::int64_t j, std::int64_t dk) {
    return r[static_cast<std::size_t>(dk + 1)][i + j * m.x];
  };
  for (std::int64_t j = 1; j < m.y - 1; ++j) {
    for (std::int64_t i = 1; i < m.x - 1; ++i) {
      const float v = at(i, j, 0);
      if (v <= t) {
        continue;
      }
      bool peak = true;
      for (std::int64_t dk = -1; dk <= 1 && peak; ++dk) {
        for (std::int64_t dj = -1; dj <= 1 && peak; ++dj) {
          for (std::int64_t di = -1; di <= 1; ++di) {
            if (di == 0 && dj == 0 && dk == 0) {
              continue;
            }
            const float w = at(i + di, j + dj, dk);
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
      b.center_lps = grid.indexToLps(Index3{i, j, k});
      b.scale = scale;
      b.response = static_cast<double>(v);
      b.eigen = eigenvaluesByMagnitude(hessianAt(level, i, j, k));
      out.push_back(b);
    }
  }
}

/// The slices' maxima, strongest first (ties by position: the same whatever the thread
/// schedule), at most max_count.
std::vector<BlobMaximum> strongest(const std::vector<std::vector<BlobMaximum>>& found,
                                   std::size_t max_count) {
  std::vector<BlobMaximum> all;
  for (const std::vector<BlobMaximum>& v : found) {
    all.insert(all.end(), v.begin(), v.end());
  }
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

}  // namespace

std::vector<BlobMaximum> localMaxima(const ScaleLevel& level, int scale, double threshold,
                                     std::size_t max_count) {
  const FloatVolume& r = level.response;
  const Size3 m = r.size();
  if (m.x < 3 || m.y < 3 || m.z < 3) {
    return {};
  }
  std::vector<std::vector<BlobMaximum>> found(static_cast<std::size_t>(m.z));  // per slice
  const auto plane = static_cast<std::size_t>(m.x * m.y);
  parallelFor(std::int64_t{1}, m.z - 1, [&](std::int64_t k) {
    const float* at = r.data() + static_cast<std::size_t>(k) * plane;
    slicePeaks(level, r.geometry(), scale, static_cast<float>(threshold), k,
               {at - plane, at, at + plane}, found[static_cast<std::size_t>(k)]);
  });
  return strongest(found, max_count);
}

std::vector<BlobMaximum> levelMaxima(const ScaleLevel& level, const Volume<std::uint8_t>& mask,
                                     int scale, double threshold, std::size_t max_count) {
  const Size3 m = level.grid.size();
  if (m.x < 3 || m.y < 3 || m.z < 3) {
    return {};
  }
  // Runs of slices in parallel, each with its three response slices (the run's first maximum
  // slice needs the one below it; every run computes one slice more on each side).
  const auto plane = static_cast<std::size_t>(m.x * m.y);
  const std::int64_t inner = m.z - 2;  // slices 1 .. m.z - 2 can hold maxima
  const std::int64_t runs =
      std::min<std::int64_t>(inner, std::int64_t{4} * std::max(1, parallelThreads()));
  std::vector<std::vector<BlobMaximum>> found(static_cast<std::size_t>(runs));
  parallelFor(std::int64_t{0}, runs, [&](std::int64_t n) {
    const std::int64_t first = 1 + inner * n / runs;
    const std::int64_t last = 1 + inner * (n + 1) / runs;
    ResponseSlices slices(level, mask);
    std::array<std::vector<float>, 3> ring;
    for (std::vector<float>& p : ring) {
      p.resize(plane);
    }
    slices.compute(first - 1, ring[0].data());
    slices.compute(first, ring[1].data());
    for (std::int64_t k = first; k != last; ++k) {
      slices.compute(k + 1, ring[2].data());
      slicePeaks(level, level.grid, scale, static_cast<float>(threshold), k,
                 {ring[0].data(), ring[1].data(), ring[2].data()},
                 found[static_cast<std::size_t>(n)]);
      std::rotate(ring.begin(), ring.begin() + 1, ring.end());
    }
  });
  return strongest(found, max_count);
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
