#include "BlockStats.h"

#include <algorithm>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "idv/core/Parallel.h"

namespace idv::importance::detail {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

/// Bit v for every value v of x[a .. b] (values <= 63). A run of one value (most windows: one
/// object owns them) is recognised by two word compares.
std::uint64_t valuesIn(const std::uint8_t* x, std::int64_t a, std::int64_t b) {
  const std::int64_t len = b - a + 1;
  const std::uint8_t f = x[a];
  if (len >= 8) {
    std::uint64_t w0 = 0;
    std::uint64_t w1 = 0;
    std::memcpy(&w0, x + a, 8);
    std::memcpy(&w1, x + b - 7, 8);
    const std::uint64_t same = std::uint64_t{0x0101010101010101} * f;
    if (w0 == same && w1 == same && len <= 16) {
      return std::uint64_t{1} << f;
    }
  } else if (len >= 4) {
    std::uint32_t w0 = 0;
    std::uint32_t w1 = 0;
    std::memcpy(&w0, x + a, 4);
    std::memcpy(&w1, x + b - 3, 4);
    const std::uint32_t same = std::uint32_t{0x01010101} * f;
    if (w0 == same && w1 == same) {
      return std::uint64_t{1} << f;
    }
  }
  std::uint64_t m = 0;
  for (std::int64_t i = a; i <= b; ++i) {
    m |= std::uint64_t{1} << x[i];
  }
  return m;
}

/// The smallest and largest of x[a .. b] (b >= a).
void rangeOf(const std::int16_t* x, std::int64_t a, std::int64_t b, std::int16_t& lo,
             std::int16_t& hi) {
#if defined(__SSE2__)
  // Two (overlapping) loads of eight values, or of four repeated, then the lanes reduced.
  const std::int64_t len = b - a + 1;
  if (len >= 4 && len <= 16) {
    __m128i u;
    __m128i v;
    if (len >= 8) {
      u = _mm_loadu_si128(reinterpret_cast<const __m128i*>(x + a));
      v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(x + b - 7));
    } else {
      u = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(x + a));
      v = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(x + b - 3));
      u = _mm_unpacklo_epi64(u, u);
      v = _mm_unpacklo_epi64(v, v);
    }
    __m128i mn = _mm_min_epi16(u, v);
    __m128i mx = _mm_max_epi16(u, v);
    mn = _mm_min_epi16(mn, _mm_shuffle_epi32(mn, _MM_SHUFFLE(1, 0, 3, 2)));
    mx = _mm_max_epi16(mx, _mm_shuffle_epi32(mx, _MM_SHUFFLE(1, 0, 3, 2)));
    mn = _mm_min_epi16(mn, _mm_shuffle_epi32(mn, _MM_SHUFFLE(2, 3, 0, 1)));
    mx = _mm_max_epi16(mx, _mm_shuffle_epi32(mx, _MM_SHUFFLE(2, 3, 0, 1)));
    mn = _mm_min_epi16(mn, _mm_shufflelo_epi16(mn, _MM_SHUFFLE(2, 3, 0, 1)));
    mx = _mm_max_epi16(mx, _mm_shufflelo_epi16(mx, _MM_SHUFFLE(2, 3, 0, 1)));
    lo = static_cast<std::int16_t>(_mm_extract_epi16(mn, 0));
    hi = static_cast<std::int16_t>(_mm_extract_epi16(mx, 0));
    return;
  }
#endif
  lo = x[a];
  hi = x[a];
  for (std::int64_t i = a + 1; i <= b; ++i) {
    lo = std::min(lo, x[i]);
    hi = std::max(hi, x[i]);
  }
}

}  // namespace

BlockStats blockStats(const std::vector<VolumeView>& views, const Volume<std::uint8_t>& objects,
                      const WindowLattice& lattice) {
  const Size3 n = objects.size();
  const std::size_t nv = views.size();
  const WindowLattice& L = lattice;
  BlockStats s;
  s.lattice = L;
  s.volumes = nv;
  const auto blocks = static_cast<std::size_t>(L.wx * L.wy * L.wz);
  s.lo.assign(blocks * nv, kInf);
  s.hi.assign(blocks * nv, -kInf);
  s.values.assign(blocks, 0);
  // The clipped voxel range of window w along an axis of `size` voxels.
  const auto range = [&L](std::int64_t w, std::int64_t size, std::int64_t& a, std::int64_t& b) {
    a = std::max<std::int64_t>(0, L.step * w + L.offset);
    b = std::min<std::int64_t>(size - 1, L.step * w + L.offset + L.length - 1);
  };
  std::vector<std::int64_t> x0(static_cast<std::size_t>(L.wx));
  std::vector<std::int64_t> x1(static_cast<std::size_t>(L.wx));
  for (std::int64_t w = 0; w < L.wx; ++w) {
    range(w, n.x, x0[static_cast<std::size_t>(w)], x1[static_cast<std::size_t>(w)]);
  }
  const auto wxs = static_cast<std::size_t>(L.wx);
  parallelFor(std::int64_t{0}, L.wz, [&](std::int64_t kw) {
    std::int64_t k0 = 0;
    std::int64_t k1 = -1;
    range(kw, n.z, k0, k1);
    // The slab's windows (wy x wx), accumulated row by row.
    std::vector<float> alo(static_cast<std::size_t>(L.wy) * wxs * nv, kInf);
    std::vector<float> ahi(alo.size(), -kInf);
    std::vector<std::uint64_t> aval(static_cast<std::size_t>(L.wy) * wxs, 0);
    std::vector<float> rlo(wxs * nv);
    std::vector<float> rhi(wxs * nv);
    std::vector<std::uint64_t> rval(wxs);
    for (std::int64_t k = k0; k <= k1; ++k) {
      for (std::int64_t j = 0; j < n.y; ++j) {
        // The windows along y that hold row j.
        const std::int64_t first =
            std::max<std::int64_t>(0, floorDiv(j - L.offset - L.length + 1 + L.step - 1, L.step));
        const std::int64_t last = std::min<std::int64_t>(L.wy - 1, floorDiv(j - L.offset, L.step));
        if (first > last) {
          continue;
        }
        const auto row = static_cast<std::size_t>(n.x * (j + n.y * k));
        const std::uint8_t* obj = objects.data() + row;
        for (std::size_t w = 0; w < wxs; ++w) {
          rval[w] = valuesIn(obj, x0[w], x1[w]);
        }
        for (std::size_t v = 0; v < nv; ++v) {
          if (views[v].i16 != nullptr) {
            const std::int16_t* x = views[v].i16 + row;
            for (std::size_t w = 0; w < wxs; ++w) {
              std::int16_t a = 0;
              std::int16_t b = 0;
              rangeOf(x, x0[w], x1[w], a, b);
              rlo[w * nv + v] = static_cast<float>(a);
              rhi[w * nv + v] = static_cast<float>(b);
            }
          } else {
            const float* x = views[v].f32 + row;
            for (std::size_t w = 0; w < wxs; ++w) {
              float a = kInf;
              float b = -kInf;
              for (std::int64_t i = x0[w]; i <= x1[w]; ++i) {
                a = std::min(a, x[i]);  // NaN voxels leave the range unchanged
                b = std::max(b, x[i]);
              }
              rlo[w * nv + v] = a;
              rhi[w * nv + v] = b;
            }
          }
        }
        for (std::int64_t wy = first; wy <= last; ++wy) {
          const std::size_t base = static_cast<std::size_t>(wy) * wxs;
          for (std::size_t w = 0; w < wxs; ++w) {
            aval[base + w] |= rval[w];
          }
          for (std::size_t e = 0; e < wxs * nv; ++e) {
            alo[base * nv + e] = std::min(alo[base * nv + e], rlo[e]);
            ahi[base * nv + e] = std::max(ahi[base * nv + e], rhi[e]);
          }
        }
      }
    }
    const std::size_t out = s.index(0, 0, kw);
    std::copy(aval.begin(), aval.end(), s.values.begin() + static_cast<std::ptrdiff_t>(out));
    std::copy(alo.begin(), alo.end(), s.lo.begin() + static_cast<std::ptrdiff_t>(out * nv));
    std::copy(ahi.begin(), ahi.end(), s.hi.begin() + static_cast<std::ptrdiff_t>(out * nv));
  });
  return s;
}

}  // namespace idv::importance::detail
