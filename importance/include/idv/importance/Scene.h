// What to render, as plain data: the volumes (same grid), the objects with their importance,
// transfer function, rendering style and levels-of-sparseness scheme, the importance
// compositing mode, the effects and the camera. Built by SceneJson from a file, or directly
// by tests and the workstation. Positions in LPS mm, values in the volume's units (HU for CT).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/importance/Camera.h"
#include "idv/importance/TransferFunction.h"

namespace idv::importance {

using VolumeRef =
    std::variant<std::shared_ptr<const Volume<std::int16_t>>, std::shared_ptr<const Volume<float>>>;

/// Local compositing of an object's ray segment (two-level rendering, thesis Sec. 3.3).
enum class Style {
  DVR,        ///< emission-absorption, Eq. 3.3
  Contour,    ///< DVR with opacity modulated by gradient magnitude, Eq. 3.4
  MIP,        ///< maximum intensity along the segment
  Summation,  ///< X-ray-like: the normalised integral of the value along the segment
  LocalMIP,   ///< first local maximum above a threshold (closest vessel projection)
};

/// Importance compositing (thesis Sec. 4.2).
enum class Compositing {
  None,             ///< plain DVR
  MImPCylindrical,  ///< cut away context in front of the focus, inside its footprint
  MImPConical,      ///< ... widened into a cone by the slope s_c (Eq. 4.2)
  AImCImage,        ///< levels of sparseness S_o = I_o / sum I (Eq. 4.1) per pixel
  AImCObject,       ///< the same, only for context samples in front of the focus
  VPImCLocal,       ///< context in front of the focus rescaled to an average opacity S_o (Eq. 5.1)
  VPImCGlobal,      ///< opacity scales per object until visibility follows importance (Eq. 5.2)
};

/// How a level of sparseness S in [0, 1] (1 = dense) changes a sample (thesis Sec. 4.3).
enum class Sparseness {
  Opacity,            ///< alpha * S
  OpacitySaturation,  ///< alpha * S and colour desaturated towards grey by S
  ScreenDoor,         ///< keep the voxels of a 3D wire lattice; the fraction kept is S
  Style,              ///< the sparse style blends in as S falls from 0.7 to 0.3 (then alone)
  Thinning,           ///< keep the fraction S of voxels with the strongest gradient, then curvature
};

struct ObjectSource {
  enum class Kind { Everything, Label, IntensityRange, Sphere, Cylinder, Box };
  Kind kind = Kind::Everything;
  std::uint16_t label = 0;    ///< Label: value in the scene's label volume (0: any label)
  double lo = 0.0, hi = 0.0;  ///< IntensityRange (volume units)
  Vec3 a{}, b{};           ///< Sphere: centre a; Cylinder: axis a -> b; Box: corners a, b (LPS mm)
  double radius_mm = 0.0;  ///< Sphere, Cylinder
};

struct SceneObject {
  std::string name;
  std::string annotation;  ///< its label's text in the image (Effects::labels); empty: the name
  ObjectSource source;
  double importance = 1.0;  ///< >= 0
  bool focus = false;       ///< true: a focus object (default: the objects of highest importance)
  int volume = 0;           ///< index into Scene::volumes that this object samples
  TransferFunction tf;
  Style style = Style::DVR;
  Style sparse_style = Style::Contour;  ///< used by Sparseness::Style
  Sparseness sparseness = Sparseness::Opacity;
  bool shaded = false;
  double opacity_scale = 1.0;  ///< multiplies the transfer function's opacity (global VPImC)
  // Style parameters.
  double contour_kgc = 0.2, contour_kgs = 1.0,
         contour_kge = 1.0;  ///< Eq. 3.4 (gradient normalised)
  double local_mip_threshold = 0.0;
  /// Summation (Sec. 3.2): the value mapped to [0, 1] over [summation_lo, summation_hi] (NaN:
  /// the volume's value range), integrated along the segment in mm and divided by
  /// summation_length_mm (0: the volume's largest extent); shown grey, or through the transfer
  /// function's colours (the colour at the value the integral maps back to) when not grey.
  double summation_lo = std::numeric_limits<double>::quiet_NaN();
  double summation_hi = std::numeric_limits<double>::quiet_NaN();
  double summation_length_mm = 0.0;
  bool summation_grey = true;
};

struct Effects {
  double cutout_slope = 1.0;         ///< s_c of Eq. 4.2 (conical MImP, object-space AImC)
  double footprint_dilation_px = 8;  ///< image-space AImC transition zone
  double halo_width_px = 6.0;
  std::array<double, 3> halo_rgb{0.2, 1.0, 0.3};
  double wall_layer_mm = 2.0;  ///< normals blended from wall to gradient over this depth
  /// Where the light is: turned from the camera by the azimuth (positive: to the right) and
  /// the elevation (positive: above), both about the point looked at (0, 0: a headlight).
  double light_azimuth_deg = 0.0;
  double light_elevation_deg = 0.0;
  bool fast_cutout = false;  ///< cut-out from the focus bricks' boxes, smoothed
  /// MImP's lower importance tiers from rays (exact) instead of their bricks' boxes (smoothed).
  bool exact_tier_footprints = false;
  /// MImP's importance tiers, the most important ones (1: the focus's cut alone; at most 4).
  int max_cut_tiers = 2;
  bool halo = false;
  bool tone_shading = false;  ///< cool-to-warm instead of Phong, over the full N.L range
  bool labels = false;  ///< each focus object labelled, with a leader to its centre (LabelLayout.h)
  bool fast_gradients = false;    ///< gradient of the trilinear cell (no extra lookups, faceted)
                                  ///< instead of central differences one voxel apart
  bool visibility = false;        ///< evaluate per-object visibility (Sec. 5.1) into the stats
  bool vpimc_normalised = false;  ///< global VPImC: balance visibility per projected pixel
  // Global VPImC (Eq. 5.2).
  double vpimc_epsilon = 0.01;    ///< permitted deviation of each visibility share
  int vpimc_max_iterations = 40;  ///< balancing iterations (then a scale-up phase)
  int vpimc_downsample = 2;       ///< iterations render at this fraction of the image size
};

struct Scene {
  std::vector<VolumeRef> volumes;             ///< all on one grid
  std::shared_ptr<const LabelVolume> labels;  ///< for Label objects
  std::vector<SceneObject> objects;  ///< a voxel belongs to the most important object claiming it
  Compositing compositing = Compositing::None;
  Effects effects;
  Camera camera;
  double sample_distance_mm = 0.5;
  std::array<double, 3> background{0.0, 0.0, 0.0};

  [[nodiscard]] const Geometry& geometry() const;
  /// Checks volumes share one grid, indices are in range, importances finite and >= 0, ...;
  /// throws InputError naming the object and the problem.
  void validate() const;
  /// Indices of the focus objects (flagged, or else those of the highest importance > the rest).
  [[nodiscard]] std::vector<int> focusObjects() const;
};

}  // namespace idv::importance
