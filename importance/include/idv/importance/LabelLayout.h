// Labels of the focus objects in a 3D view, placed as VolumeShop annotates (Bruckner and
// Groeller 2005): each label's text box outside the picture's content (or the volume's
// projection), in a column left or right of it (the side its object lies on), joined to the
// object's centre by a straight leader.
// Boxes never overlap and leaders never cross (crossing pairs swap places); placed again for
// every camera. Pixels of the camera's image (x right, y down); anchors in LPS mm.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/Volume.h"
#include "idv/importance/Camera.h"
#include "idv/importance/Image.h"
#include "idv/importance/Scene.h"

namespace idv::importance {

struct LabelRequest {
  std::string text;  ///< e.g. "F01  12.4 mm  p 0.97"
  Vec3 anchor_lps{};
};

struct PlacedLabel {
  std::string text;
  double anchor_x = 0.0, anchor_y = 0.0;  ///< the object's centre in the image
  double box_x = 0.0, box_y = 0.0;        ///< the text box's top left corner
  double box_w = 0.0, box_h = 0.0;
  double leader_x = 0.0, leader_y = 0.0;  ///< where the leader meets the box (its inner edge)
  bool left = false;                      ///< in the left column
};

/// The text's box (width, height) in pixels, as the caller's font draws it.
using TextSize = std::function<std::array<double, 2>(const std::string&)>;

/// A rectangle of the image, x0, y0, x1, y1 (pixels).
using PixelBox = std::array<double, 4>;

/// Where the volume's box projects, clipped to the image (the whole image when it is behind).
PixelBox projectedBox(const Camera& camera, const Geometry& volume);

/// The picture's content: the box of the pixels at least `min_alpha` opaque; nullopt for an
/// empty picture.
std::optional<PixelBox> contentBox(const RgbaImage& image, float min_alpha = 0.05f);

/// Lays out the labels whose anchors project into the image (the others are left out) around
/// `avoid` (the picture's content, or the volume's projection), `margin_px` from it where the
/// image leaves room, else at the image's edge.
std::vector<PlacedLabel> layoutLabels(const std::vector<LabelRequest>& labels, const Camera& camera,
                                      const PixelBox& avoid, const TextSize& size,
                                      double margin_px = 12.0);

/// One request per focus object of `scene`: its annotation (or name) at its centre (a label's
/// voxel centroid, a shape's centre).
std::vector<LabelRequest> focusLabels(const Scene& scene);

/// True when segments a0-a1 and b0-b1 cross (touching at an end point does not count).
bool segmentsCross(const std::array<double, 2>& a0, const std::array<double, 2>& a1,
                   const std::array<double, 2>& b0, const std::array<double, 2>& b1);

}  // namespace idv::importance
