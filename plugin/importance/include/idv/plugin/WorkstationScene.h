// The importance-driven plugin's scene, built from what the user chose (Qt-free, so tests drive
// it): the dataset's current phase as context, the selected findings (CT: focus from their
// probability, context in distance bands, thesis Sec. 6.1) or the tumour mask (MR) as focus,
// and the rendering panel's settings (compositing, cut-out slope, levels of sparseness, style of
// the context, halo, transfer-function preset). No focus: plain DVR of the context. A breast
// DCE study's context may be its early subtraction instead of the phase, or the subtraction
// coloured by the kinetic map (DceContext).
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "idv/breast/DceSeries.h"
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
  bool labels = false;  ///< each focus object labelled in the 3D view (id, long axis, probability)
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

/// A breast DCE study's context in the 3D view (the DCE dock's choice): the shown phase, the early
/// subtraction (phase 1 - phase 0: unenhanced tissue clear, enhancement bright), or the phase
/// with its enhancing voxels in kinetic colours (the kinetic map's persistent blue, plateau
/// yellow, washout red, their opacity from the early subtraction; each class an object of the
/// breast's importance: a higher one made the scattered classified voxels cut the breast away
/// in front of them everywhere, under MImP's importance tiers).
enum class DceContextKind { Phase, Subtraction, KineticMap };

/// The images a DCE context other than the phase needs, computed once per study (a host job).
struct DceImages {
  std::shared_ptr<const FloatVolume> subtraction;  ///< early subtraction, scanner units
  std::shared_ptr<const LabelVolume> kinetic_map;  ///< breast/KineticMap.h; null for < 3 phases
  double enhancement_lo = 0.0;  ///< subtraction value at which the context becomes visible: 3
                                ///< sigma of the noise (from the positive values' median)
  double enhancement_hi = 1.0;  ///< ... and most opaque: the 99.9th percentile of those values
};

/// The early subtraction, its enhancement range and (3 phases or more) the kinetic map of `dce`.
/// Throws InputError for a study of fewer than 2 phases.
DceImages dceImages(const breast::DceSeries& dce);

struct DceContext {
  DceContextKind kind = DceContextKind::Phase;
  std::shared_ptr<const DceImages> images;  ///< needed for Subtraction and KineticMap
};

struct FocusChoice {
  std::vector<Finding> findings;         ///< the selected findings (CT)
  const LabelVolume* regions = nullptr;  ///< their voxels (label = Finding::label), optional
  bool mask = false;                     ///< the dataset's mask as focus (MR tumour)
};

/// The scene for phase `phase` of `dataset` seen by `camera`; presets are read from
/// `resources`/tf. `dce` (MR only; null: the phase) chooses the context of a DCE study. Throws
/// InputError for an unknown preset, a phase out of range, or a DCE context without its images.
importance::Scene buildWorkstationScene(const Dataset& dataset, std::size_t phase,
                                        const RenderSettings& settings, const FocusChoice& focus,
                                        const std::filesystem::path& resources,
                                        const importance::Camera& camera,
                                        const DceContext* dce = nullptr);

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
