// Multi-scale Hessian blob response on a CT crop (HU): per scale sigma (mm), Gaussian
// smoothing in physical units (per-axis kernels, so anisotropic spacing is honoured), the
// Hessian (in-plane central differences of the smoothed image, Gaussian derivative kernels
// along the slice axis), and the scale-normalised dot measure
// R = sigma^2 * z_dot (HU; see BlobMeasure.h). A solid sphere of radius r peaks near
// sigma = r / sqrt(3).
// Speed: large scales need not run at native resolution. The fast path samples a scale on a
// grid subsampled so that sigma still spans `min_level_sigma_vox` voxels (smoothing computes
// only the kept samples); 0, the default, keeps every scale at native resolution (measured:
// 95.5% against 93.9% sensitivity at 2 FP/scan on the test phantoms, 1.7x the time). Voxels outside
// the mask, or whose Hessian is not negative definite (Sylvester's test), skip the eigen-solver: R
// = 0.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "idv/core/Volume.h"
#include "idv/detection/SymmetricEigen.h"

namespace idv::detection {

struct ScaleSpaceOptions {
  std::vector<double> sigmas_mm;     ///< empty: defaultSigmas()
  double min_level_sigma_vox = 0.0;  ///< 0: native resolution (default); 1.5: the fast path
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

/// A smoothed level: the image and its first and second derivatives along k (HU, HU/mm,
/// HU/mm^2). The slice axis is the coarse one in CT, where central differences one slice
/// apart underestimate the curvature: when sigma spans at least a slice, Gaussian derivative
/// kernels give these; below, central differences (the kernels would be worse there).
/// In-plane derivatives always use central differences.
struct SmoothedLevel {
  FloatVolume s;
  FloatVolume sz;
  FloatVolume szz;
};

/// One scale: the smoothed image and the response on the level grid (crop grid subsampled by
/// `factor`; level voxel (i, j, k) is crop voxel (i*fx, j*fy, k*fz)).
struct ScaleLevel {
  double sigma_mm = 0.0;
  Index3 factor{1, 1, 1};
  SmoothedLevel smoothed;
  FloatVolume response;  ///< HU, sigma^2 * z_dot; 0 outside the mask and on the border
};

/// Subsampling factors for sigma on grid g (see min_level_sigma_vox).
Index3 levelFactor(const Geometry& g, double sigma_mm, double min_level_sigma_vox);

/// Separable Gaussian (sigma mm per axis, kernel radius 3 sigma, edge replicated) evaluated
/// only at every factor-th voxel, with its k-derivatives.
SmoothedLevel smoothSubsampled(const FloatVolume& image, double sigma_mm, const Index3& factor);

/// Hessian (HU/mm^2) of a level at an interior voxel.
SymMat3 hessianAt(const SmoothedLevel& s, std::int64_t i, std::int64_t j, std::int64_t k);

/// The blob response at one scale. `mask` is on the crop grid (non-zero: searched).
ScaleLevel blobResponse(const FloatVolume& hu, const Volume<std::uint8_t>& mask, double sigma_mm,
                        double min_level_sigma_vox);

}  // namespace idv::detection
