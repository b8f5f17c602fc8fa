#include "idv/importance/FindingImportance.h"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <string>

#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"

namespace idv::importance {

double findingImportance(double p, const FindingImportanceParams& o) {
  if (!(p >= o.min_probability)) {
    return 0.0;
  }
  const double span = 1.0 - o.min_probability;
  const double t = span > 0.0 ? std::clamp((p - o.min_probability) / span, 0.0, 1.0) : 1.0;
  return o.focus_min + t * (o.focus_max - o.focus_min);
}

std::string findingAnnotation(const Finding& f, const std::string& name) {
  // The long axis a reader reports, else the equivalent-sphere diameter marked as such.
  char buf[96];
  if (f.long_axis.length_mm > 0.0) {
    std::snprintf(buf, sizeof buf, "%s  %.1f mm  p %.2f", name.c_str(), f.long_axis.length_mm,
                  f.probability);
  } else {
    std::snprintf(buf, sizeof buf, "%s  ~%.1f mm  p %.2f", name.c_str(), f.diameter_mm,
                  f.probability);
  }
  return buf;
}

FindingObjects importanceFromFindings(const std::vector<Finding>& findings, const Geometry& g,
                                      const FindingImportanceParams& o,
                                      const LabelVolume* regions) {
  if (o.band_importance.size() != o.band_mm.size() + 1) {
    throw InputError(
        "findings importance: band_importance needs one value per band plus one for the rest (" +
        std::to_string(o.band_mm.size() + 1) + ")");
  }
  if (!std::is_sorted(o.band_mm.begin(), o.band_mm.end()) ||
      std::any_of(o.band_mm.begin(), o.band_mm.end(),
                  [](double d) { return !(d > 0.0) || !std::isfinite(d); })) {
    throw InputError("findings importance: band edges must be positive, finite and increasing");
  }
  for (const double v : o.band_importance) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw InputError("findings importance: band importances must be finite and >= 0");
    }
  }
  if (!(o.focus_min >= 0.0) || !(o.focus_max >= o.focus_min) || !std::isfinite(o.focus_max)) {
    throw InputError("findings importance: need 0 <= focus_min <= focus_max");
  }
  if (regions != nullptr && !regions->geometry().sameGrid(g)) {
    throw InputError("findings importance: the finding regions are not on the volume's grid");
  }
  FindingObjects out;
  for (const Finding& f : findings) {
    if (f.probability >= o.min_probability) {
      out.used.push_back(f);
    }
  }
  std::stable_sort(out.used.begin(), out.used.end(), [](const Finding& a, const Finding& b) {
    return a.probability > b.probability;
  });
  auto labels = std::make_shared<LabelVolume>(g);
  auto& lv = labels->voxels();
  const Size3 n = g.size();
  const double far = o.band_mm.empty() ? 0.0 : o.band_mm.back();
  // Pass 1: the findings' own voxels. Pass 2: the band of every other voxel near a finding,
  // from the distance to the finding's sphere (centre, radius = diameter / 2).
  for (std::size_t i = 0; i < out.used.size(); ++i) {
    Finding& f = out.used[i];
    const auto own = static_cast<std::uint16_t>(i + 1);
    const std::uint16_t source = f.label;
    f.label = own;
    const double r = 0.5 * f.diameter_mm;
    const double reach = r + far;
    const Vec3 c = g.lpsToIndex(f.center_lps);
    const Vec3& s = g.spacing();
    const Index3 lo{
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(c[0] - reach / s[0]))),
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(c[1] - reach / s[1]))),
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(c[2] - reach / s[2])))};
    const Index3 hi{std::min(n.x, static_cast<std::int64_t>(std::ceil(c[0] + reach / s[0])) + 1),
                    std::min(n.y, static_cast<std::int64_t>(std::ceil(c[1] + reach / s[1])) + 1),
                    std::min(n.z, static_cast<std::int64_t>(std::ceil(c[2] + reach / s[2])) + 1)};
    parallelFor(lo.k, std::max(lo.k, hi.k), [&](std::int64_t k) {
      for (std::int64_t j = lo.j; j < hi.j; ++j) {
        for (std::int64_t ii = lo.i; ii < hi.i; ++ii) {
          std::uint16_t& l = lv.at(ii, j, k);
          const double d = norm(g.indexToLps(Index3{ii, j, k}) - f.center_lps) - r;
          const bool inside = regions != nullptr && source != 0
                                  ? regions->voxels().at(ii, j, k) == source
                                  : d <= 0.0;
          if (inside) {
            if (l == 0 || l >= kBandLabel0) {
              l = own;
            }
            continue;
          }
          if (l != 0 && l < kBandLabel0) {
            continue;  // another finding's voxel
          }
          const auto band = static_cast<std::uint16_t>(
              std::upper_bound(o.band_mm.begin(), o.band_mm.end(), std::max(0.0, d)) -
              o.band_mm.begin());
          if (band < o.band_mm.size()) {
            const auto bl = static_cast<std::uint16_t>(kBandLabel0 + band);
            if (l == 0 || bl < l) {
              l = bl;
            }
          }
        }
      }
    });
    labels->setLabel({own, f.id.empty() ? "finding " + std::to_string(own) : f.id, {230, 40, 40}});
    SceneObject obj;
    obj.name = f.id.empty() ? "finding " + std::to_string(own) : f.id;
    obj.annotation = findingAnnotation(f, obj.name);
    obj.source.kind = ObjectSource::Kind::Label;
    obj.source.label = own;
    obj.importance = findingImportance(f.probability, o);
    obj.focus = true;
    obj.tf = o.focus_tf;
    obj.shaded = o.shaded;
    out.objects.push_back(std::move(obj));
  }
  for (std::size_t b = 0; b <= o.band_mm.size(); ++b) {
    SceneObject obj;
    obj.tf = o.context_tf;
    obj.shaded = o.shaded;
    obj.importance = o.band_importance[b];
    if (b < o.band_mm.size()) {
      const auto bl = static_cast<std::uint16_t>(kBandLabel0 + b);
      obj.name = "context within " + std::to_string(static_cast<int>(o.band_mm[b])) + " mm";
      obj.source.kind = ObjectSource::Kind::Label;
      obj.source.label = bl;
      labels->setLabel({bl, obj.name, {200, 200, 200}});
    } else {
      obj.name = "context";
      obj.source.kind = ObjectSource::Kind::Everything;
    }
    out.objects.push_back(std::move(obj));
  }
  out.labels = std::move(labels);
  return out;
}

}  // namespace idv::importance
