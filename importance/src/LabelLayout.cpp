#include "idv/importance/LabelLayout.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace idv::importance {
namespace {

using P2 = std::array<double, 2>;

double cross(const P2& o, const P2& a, const P2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/// Stacks a column's boxes in `order` as close to their anchors as the image allows: top down
/// without overlap, then bottom up into the image.
void stack(std::vector<PlacedLabel>& labels, const std::vector<std::size_t>& order, double height,
           double gap) {
  double bottom = -std::numeric_limits<double>::infinity();
  for (const std::size_t i : order) {
    PlacedLabel& l = labels[i];
    l.box_y = std::max({l.anchor_y - 0.5 * l.box_h, bottom + gap, 2.0});
    bottom = l.box_y + l.box_h;
  }
  double top = height - 2.0 + gap;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    PlacedLabel& l = labels[*it];
    l.box_y = std::min(l.box_y, top - gap - l.box_h);
    top = l.box_y;
  }
  for (const std::size_t i : order) {
    PlacedLabel& l = labels[i];
    l.leader_y = l.box_y + 0.5 * l.box_h;
  }
}

}  // namespace

bool segmentsCross(const P2& a0, const P2& a1, const P2& b0, const P2& b1) {
  const double d1 = cross(a0, a1, b0);
  const double d2 = cross(a0, a1, b1);
  const double d3 = cross(b0, b1, a0);
  const double d4 = cross(b0, b1, a1);
  return ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
         ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0));
}

PixelBox projectedBox(const Camera& camera, const Geometry& g) {
  const double inf = std::numeric_limits<double>::infinity();
  PixelBox r{inf, inf, -inf, -inf};
  const Size3 n = g.size();
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner = g.indexToLps(Vec3{(c & 1) != 0 ? static_cast<double>(n.x) - 0.5 : -0.5,
                                          (c & 2) != 0 ? static_cast<double>(n.y) - 0.5 : -0.5,
                                          (c & 4) != 0 ? static_cast<double>(n.z) - 0.5 : -0.5});
    if (const auto p = camera.project(corner)) {
      r = {std::min(r[0], (*p)[0]), std::min(r[1], (*p)[1]), std::max(r[2], (*p)[0]),
           std::max(r[3], (*p)[1])};
    }
  }
  if (r[0] > r[2]) {
    return {0.0, 0.0, static_cast<double>(camera.width), static_cast<double>(camera.height)};
  }
  return {std::max(r[0], 0.0), std::max(r[1], 0.0),
          std::min(r[2], static_cast<double>(camera.width)),
          std::min(r[3], static_cast<double>(camera.height))};
}

std::optional<PixelBox> contentBox(const RgbaImage& image, float min_alpha) {
  int x0 = image.width;
  int y0 = image.height;
  int x1 = -1;
  int y1 = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.at(x, y).a >= min_alpha) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) {
    return std::nullopt;
  }
  return PixelBox{static_cast<double>(x0), static_cast<double>(y0), static_cast<double>(x1 + 1),
                  static_cast<double>(y1 + 1)};
}

std::vector<PlacedLabel> layoutLabels(const std::vector<LabelRequest>& requests,
                                      const Camera& camera, const PixelBox& box,
                                      const TextSize& size, double margin_px) {
  const auto W = static_cast<double>(camera.width);
  const auto H = static_cast<double>(camera.height);
  const double centre = 0.5 * (box[0] + box[2]);
  std::vector<PlacedLabel> out;
  for (const LabelRequest& r : requests) {
    const auto p = camera.project(r.anchor_lps);
    if (!p || (*p)[0] < 0.0 || (*p)[1] < 0.0 || (*p)[0] > W - 1.0 || (*p)[1] > H - 1.0) {
      continue;  // behind the eye or outside the picture: no leader to draw
    }
    PlacedLabel l;
    l.text = r.text;
    l.anchor_x = (*p)[0];
    l.anchor_y = (*p)[1];
    const std::array<double, 2> s = size(r.text);
    l.box_w = s[0];
    l.box_h = s[1];
    l.left = l.anchor_x < centre;
    // Right-aligned left of the volume, left-aligned right of it; at the image's edge when the
    // volume leaves no room.
    l.box_x = l.left ? std::max(2.0, box[0] - margin_px - l.box_w)
                     : std::min(W - 2.0 - l.box_w, box[2] + margin_px);
    l.leader_x = l.left ? l.box_x + l.box_w : l.box_x;
    out.push_back(std::move(l));
  }
  const double gap = 4.0;
  for (const bool left : {true, false}) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (out[i].left == left) {
        order.push_back(i);
      }
    }
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return out[a].anchor_y < out[b].anchor_y; });
    stack(out, order, H, gap);
    // Anchors at different depths from the column can make leaders in anchor order cross:
    // swap a crossing pair's places and stack again, until none crosses (each swap shortens
    // the leaders; bounded for safety).
    for (std::size_t pass = 0; pass < order.size() * order.size() + 4; ++pass) {
      bool swapped = false;
      for (std::size_t a = 0; a + 1 < order.size() && !swapped; ++a) {
        for (std::size_t b = a + 1; b < order.size() && !swapped; ++b) {
          const PlacedLabel& p = out[order[a]];
          const PlacedLabel& q = out[order[b]];
          if (segmentsCross({p.anchor_x, p.anchor_y}, {p.leader_x, p.leader_y},
                            {q.anchor_x, q.anchor_y}, {q.leader_x, q.leader_y})) {
            std::swap(order[a], order[b]);
            stack(out, order, H, gap);
            swapped = true;
          }
        }
      }
      if (!swapped) {
        break;
      }
    }
  }
  return out;
}

std::vector<LabelRequest> focusLabels(const Scene& scene) {
  const Geometry& g = scene.geometry();
  const Size3 n = g.size();
  const Vec3 middle =
      g.indexToLps(Vec3{0.5 * static_cast<double>(n.x - 1), 0.5 * static_cast<double>(n.y - 1),
                        0.5 * static_cast<double>(n.z - 1)});
  const std::vector<int> focus = scene.focusObjects();
  // Label objects' centres: the voxel centroids of their labels (0: of every labelled voxel),
  // all in one pass over the label volume.
  std::vector<std::uint16_t> wanted;
  for (const int i : focus) {
    const SceneObject& o = scene.objects[static_cast<std::size_t>(i)];
    if (o.source.kind == ObjectSource::Kind::Label) {
      wanted.push_back(o.source.label);
    }
  }
  std::vector<Vec3> sum(wanted.size(), Vec3{});
  std::vector<double> count(wanted.size(), 0.0);
  if (!wanted.empty() && scene.labels) {
    const auto& v = scene.labels->voxels();
    for (std::int64_t k = 0; k < n.z; ++k) {
      for (std::int64_t j = 0; j < n.y; ++j) {
        for (std::int64_t x = 0; x < n.x; ++x) {
          const std::uint16_t l = v.at(x, j, k);
          if (l == 0) {
            continue;
          }
          for (std::size_t w = 0; w < wanted.size(); ++w) {
            if (wanted[w] == 0 || wanted[w] == l) {
              sum[w] = sum[w] +
                       Vec3{static_cast<double>(x), static_cast<double>(j), static_cast<double>(k)};
              count[w] += 1.0;
            }
          }
        }
      }
    }
  }
  std::vector<LabelRequest> out;
  std::size_t w = 0;
  for (const int i : focus) {
    const SceneObject& o = scene.objects[static_cast<std::size_t>(i)];
    Vec3 at = middle;
    switch (o.source.kind) {
      case ObjectSource::Kind::Label:
        if (count[w] > 0.0) {
          at = g.indexToLps((1.0 / count[w]) * sum[w]);
        }
        ++w;
        break;
      case ObjectSource::Kind::Sphere:
        at = o.source.a;
        break;
      case ObjectSource::Kind::Cylinder:
      case ObjectSource::Kind::Box:
        at = 0.5 * (o.source.a + o.source.b);
        break;
      case ObjectSource::Kind::Everything:
      case ObjectSource::Kind::IntensityRange:
        break;
    }
    out.push_back({o.annotation.empty() ? o.name : o.annotation, at});
  }
  return out;
}

}  // namespace idv::importance
