// The best viewpoint for the focus (thesis Sec. 3.5): candidate directions on a sphere around a
// target point (LPS mm) -- the 26 of the cube (faces, edges, corners) -- each rendered small
// with visibility evaluation and scored by
//   score = 0.7 * V_f / max(V_f) + 0.3 * H / log(n)
// V_f: the focus objects' visibility (Sec. 5.1), relative to the best candidate; H: viewpoint
// entropy of the objects' visibility shares, -sum p_o log p_o, over the n objects seen. The
// best direction is refined by 8 directions around it at 15 and then 7.5 degrees.
#pragma once

#include <vector>

#include "idv/importance/Camera.h"
#include "idv/importance/Scene.h"

namespace idv::importance {

struct ViewScore {
  Vec3 direction{};  ///< from the target towards the eye (unit, LPS)
  double focus_visibility = 0.0;
  double entropy = 0.0;  ///< normalised to [0, 1]
  double score = 0.0;
};

struct BestViewOptions {
  int size = 96;        ///< image size of the scoring renders (pixels)
  int refinements = 2;  ///< rings of 8 directions around the best, halving the angle
  int threads = 2;
};

struct BestViewResult {
  Camera camera;  ///< the scene's camera moved to the best direction, looking at the target
  ViewScore best;
  std::vector<ViewScore> scored;  ///< every candidate, in the order tried
};

/// The 26 unit directions of the cube's faces, edges and corners.
std::vector<Vec3> sphereDirections26();

/// Throws InputError when the scene has no focus object.
BestViewResult bestView(Scene scene, const Vec3& target_lps, const BestViewOptions& options = {});

/// Centre of the focus objects (label voxels, sphere centres, box centres; the volume's centre
/// for other sources), LPS mm.
Vec3 focusCentre(const Scene& scene);

}  // namespace idv::importance
