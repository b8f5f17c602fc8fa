// The importance-driven plugin's scene, built from what the user chose (Qt-free, so tests drive
// it): the dataset's current phase as context, the selected findings (CT: focus from their
// probability, context in distance bands, thesis Sec. 6.1) or the tumour mask (MR) as focus,
// and the rendering panel's settings (compositing, cut-out slope, levels of sparseness, style of
// the context, halo, transfer-function preset). No focus: plain DVR of the context.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/importance/Scene.h"
#include "idv/plugin/Dataset.h"

namespace idv::plugin {

struct RenderSettings {
  importance::Compositing compositing = importance::Compositing::MImPConical;
  double cutout_slope = 1.0;  ///< s_c of Eq. 4.2
  importance::Sparseness sparseness = importance::Sparseness::Opacity;
  importance::Style context_style = importance::Style::DVR;
  bool halo = true;
  std::string context_preset;  ///< empty: ct-lung for CT, mr-breast for MR
  bool shaded = true;
  double sample_distance_mm = 1.0;  ///< the 3D view's quality: smaller is finer and slower
  // Importance (thesis Sec. 4.1): what the compositing ranks.
  double focus_importance_scale = 1.0;  ///< times the focus's importance (findings 1-4 by
                                        ///< probability, the MR mask 1)
  std::array<double, 3> band_importance{0.5, 0.25, 0.1};  ///< CT context within 10 mm and
                                                          ///< 30 mm of a finding, the rest
  double context_importance = 0.2;  ///< the one context object without findings (MR, no focus)
  double halo_width_px = 5.0;
  std::array<double, 3> halo_rgb{0.2, 1.0, 0.3};
  double contour_kgc = 0.2, contour_kgs = 1.0, contour_kge = 1.0;  ///< context contours, Eq. 3.4
  double local_mip_threshold = 0.0;  ///< context local MIP (HU for CT)
};

struct FocusChoice {
  std::vector<Finding> findings;         ///< the selected findings (CT)
  const LabelVolume* regions = nullptr;  ///< their voxels (label = Finding::label), optional
  bool mask = false;                     ///< the dataset's mask as focus (MR tumour)
};

/// The scene for phase `phase` of `dataset` seen by `camera`; presets are read from
/// `resources`/tf. Throws InputError for an unknown preset or a phase out of range.
importance::Scene buildWorkstationScene(const Dataset& dataset, std::size_t phase,
                                        const RenderSettings& settings, const FocusChoice& focus,
                                        const std::filesystem::path& resources,
                                        const importance::Camera& camera);

/// `indices` sorted, without duplicates and without those outside [0, count).
std::vector<int> validFindingIndices(const std::vector<int>& indices, std::size_t count);
/// The findings at `indices` (valid ones only), in index order, with their labels.
std::vector<Finding> selectFindings(const std::vector<Finding>& findings,
                                    const std::vector<int>& indices);

/// The starting camera: CT from anterior (10 degrees up), MR (prone breast) from inferior.
importance::Camera defaultCamera(const Dataset& dataset, int width, int height);

/// Names of the modes, sparseness schemes and styles the panel offers, with their values.
const std::vector<std::pair<std::string, importance::Compositing>>& compositingChoices();
const std::vector<std::pair<std::string, importance::Sparseness>>& sparsenessChoices();
const std::vector<std::pair<std::string, importance::Style>>& styleChoices();

}  // namespace idv::plugin
