// Multi-scale Hessian blob response on a CT crop (HU): per scale sigma (mm), Gaussian
// smoothing in physical units (per-axis kernels, so anisotropic spacing is honoured), the
// Hessian (in-plane central differences of the smoothed image, Gaussian derivative kernels
// along the slice axis), and the scale-normalised dot measure
// R = sigma^2 * z_dot (HU; see BlobMeasure.h). A solid sphere of radius r peaks near
// sigma = r / sqrt(3).
// Speed: large scales need not run at native resolution. Each scale is sampled on a grid
// subsampled so that sigma still spans `min_level_sigma_vox` voxels (smoothing computes only the
// kept samples; default 1.5); 0 keeps every scale at native resolution. Measured with a model
// fitted each way (test phantoms, noise, 2 FP/scan): the same sensitivity per class (solid 42/44,
// part-solid 21/24, ground-glass 32/36), 2.1 instead of 2.8 s per scan; LIDC-IDRI-0002 3.7-4.2
// instead of 6.2-6.6 s. Voxels outside
// the mask, or whose Hessian is not negative definite (Sylvester's test), skip the eigen-solver: R
// = 0.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "idv/core/Volume.h"
#include "idv/detection/SymmetricEigen.h"

namespace idv::detection {

struct ScaleSpaceOptions {
  std::vector<double> sigmas_mm;     ///< empty: defaultSigmas()
  double min_level_sigma_vox = 1.5;  ///< voxels per sigma of a level's grid; 0: native resolution
};

/// Smallest usable sigma on a grid: half the coarsest spacing (mm); below it a scale cannot
/// be resolved along that axis.
double minimumSigmaMm(const Geometry& g);

/// `count` logarithmic scales for nodule radii r_min..r_max mm (sigma = r / sqrt(3)), starting
/// no lower than minimumSigmaMm(g).
std::vector<double> defaultSigmas(const Geometry& g, int count = 7, double r_min_mm = 1.5,
                                  double r_max_mm = 15.0);

/// Sorts, removes duplicates and clamps sigmas below minimumSigmaMm(g), with a warning per
/// clamped value. Throws InputError for non-finite or non-positive sigmas.
std::vector<double> clampSigmas(std::vector<double> sigmas, const Geometry& g,
                                std::vector<std::string>& warnings);

/// The kernels along k of one level: Gaussian smoothing and its first and second derivatives
/// (HU, HU/mm, HU/mm^2 per tap), as correlations over crop slices. The slice axis is the
/// coarse one in CT, where central differences one slice apart underestimate the curvature:
/// when sigma spans at least a slice the derivative kernels are used; below (`derivative`
/// false) the k-derivatives are central differences of the smoothed image on the level grid.
/// In-plane derivatives always use central differences.
struct SliceKernels {
  std::vector<float> smooth;
  std::vector<float> d1;
  std::vector<float> d2;
  bool derivative = false;
};

/// One scale: the response on the level grid (crop grid subsampled by `factor`; level voxel
/// (i, j, k) is crop voxel (i*fx, j*fy, k*fz)). The fully smoothed image is never stored:
/// `xy` holds the crop smoothed along x and y only, at the level's (i, j) on every crop slice,
/// and the k-pass is applied a plane at a time (for the response) or at a point (hessianAt).
struct ScaleLevel {
  double sigma_mm = 0.0;
  Index3 factor{1, 1, 1};
  Geometry grid;   ///< the level's grid (LPS)
  FloatVolume xy;  ///< HU, (level x, level y, crop slices)
  SliceKernels z;
  FloatVolume response;  ///< HU, sigma^2 * z_dot; 0 outside the mask and on the border (empty
                         ///< for a smoothedLevel: its slices come from ResponseSlices)
};

/// Reusable buffers for the levels of one scale space computed in turn: the first (largest)
/// level's allocation serves the others, so a level costs no page faults or zero-filling
/// (measured: 15% of detection time on a 512x512x261 chest). A level computed into these
/// buffers views them and is valid until the next level is computed into them.
class ScaleSpaceBuffers {
 public:
  /// A view of buffer `which` (0 or 1) on grid g, grown when g needs more voxels.
  FloatVolume take(int which, const Geometry& g);

 private:
  VoxelBuffer<float> buffer_[2];
};

/// Subsampling factors for sigma on grid g (see min_level_sigma_vox).
Index3 levelFactor(const Geometry& g, double sigma_mm, double min_level_sigma_vox);

/// Hessian (HU/mm^2) of a level at an interior level voxel, from `xy` by the k-pass at the
/// point: the same numbers the response was computed from.
SymMat3 hessianAt(const ScaleLevel& level, std::int64_t i, std::int64_t j, std::int64_t k);

/// The blob response at one scale: separable Gaussian (sigma mm per axis, kernel radius 3
/// sigma, edge replicated) evaluated only at every factor-th voxel. `mask` is on the crop grid
/// (non-zero: searched). With `buffers` the level views them; without, it owns its volumes.
ScaleLevel blobResponse(const FloatVolume& hu, const Volume<std::uint8_t>& mask, double sigma_mm,
                        double min_level_sigma_vox, ScaleSpaceBuffers* buffers = nullptr);

/// A level smoothed along x and y (its `xy`, in buffer 0 of `buffers` if given) without its
/// response volume: the k-pass then runs a slice at a time (ResponseSlices), so a consumer that
/// needs a few slices at once (levelMaxima) holds those instead of the level's volume.
ScaleLevel smoothedLevel(const FloatVolume& hu, double sigma_mm, double min_level_sigma_vox,
                         ScaleSpaceBuffers* buffers = nullptr);

/// The response of a level's slices (the numbers blobResponse stores), one slice per call, with
/// the scratch planes of one thread; it refers to `level` and `mask`, which must outlive it.
/// Consecutive slices in increasing order share their smoothed planes; any order gives the same
/// numbers.
class ResponseSlices {
 public:
  ResponseSlices(const ScaleLevel& level, const Volume<std::uint8_t>& mask);
  /// Level slice k's response (HU) into `out`, level.grid's x * y floats.
  void compute(std::int64_t k, float* out);

 private:
  const ScaleLevel& level_;
  const Volume<std::uint8_t>& mask_;
  std::vector<float> s_, sz_, szz_, below_, above_;
  std::int64_t last_ = -2;  ///< the slice computed last (below_/s_/above_ hold its neighbours)
};

}  // namespace idv::detection
