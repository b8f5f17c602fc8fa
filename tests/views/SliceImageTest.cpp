// Slice pictures: the resliced values equal the volume at each pixel's LPS point (a linear
// field, which trilinear interpolation reproduces exactly) on an oblique anisotropic grid;
// window presets and percentiles; label overlays.
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>

#include "idv/views/SliceImage.h"

namespace idv::views {
namespace {

Geometry oblique() {
  const double a = 20.0 * 3.14159265358979323846 / 180.0;
  const Mat3 r{std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0};
  return {{64, 48, 20}, {0.8, 1.1, 2.5}, {-20.0, -15.0, -25.0}, r};
}

TEST(SliceImage, ResliceFollowsLpsOnAnObliqueGrid) {
  const Geometry g = oblique();
  Volume<float> v(g);
  const auto field = [](const Vec3& p) { return 2.0 * p[0] - 1.0 * p[1] + 3.0 * p[2] + 100.0; };
  for (std::int64_t k = 0; k < 20; ++k)
    for (std::int64_t j = 0; j < 48; ++j)
      for (std::int64_t i = 0; i < 64; ++i)
        v.at(i, j, k) = static_cast<float>(field(g.indexToLps(Index3{i, j, k})));
  const SliceCursor c(g);
  for (const SliceOrientation o :
       {SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal}) {
    const SliceFrame f = c.frame(o, 0.7);
    const std::vector<float> values = resliceValues(v, f, -9999.0F);
    ASSERT_EQ(values.size(),
              static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height));
    int inside = 0;
    for (int y = 0; y < f.height; y += 3) {
      for (int x = 0; x < f.width; x += 3) {
        const Vec3 p = SliceCursor::pixelToLps(f, x, y);
        const Vec3 ijk = g.lpsToIndex(p);
        const bool in = ijk[0] >= 0 && ijk[1] >= 0 && ijk[2] >= 0 && ijk[0] <= 63 && ijk[1] <= 47 &&
                        ijk[2] <= 19;
        const float got = values[static_cast<std::size_t>(x + f.width * y)];
        if (in && got != -9999.0F) {
          ++inside;
          EXPECT_NEAR(got, field(p), 1e-2)
              << "view " << static_cast<int>(o) << " pixel " << x << "," << y;
        }
      }
    }
    EXPECT_GT(inside, 50);
  }
}

TEST(SliceImage, WindowPresetsPercentilesAndOverlay) {
  const auto p = ctWindowPresets();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "Lung");
  EXPECT_DOUBLE_EQ(p[0].width, 1500.0);
  EXPECT_DOUBLE_EQ(p[0].center, -600.0);
  EXPECT_DOUBLE_EQ(p[2].center, 400.0);
  // Lung window: -1350 HU and below black, 150 and above white, -600 mid grey.
  const auto rgb = paintSlice({-2000.0F, -600.0F, 500.0F, std::nanf("")}, p[0]);
  EXPECT_EQ(rgb[0], 0);
  EXPECT_EQ(rgb[3], 128);
  EXPECT_EQ(rgb[6], 255);
  EXPECT_EQ(rgb[9], 0);  // NaN paints black, never garbage
  Volume<float> mr(Geometry({10, 10, 1}, {1, 1, 1}, {0, 0, 0}));
  for (std::size_t i = 0; i < 100; ++i) {
    mr.data()[i] = static_cast<float>(i);  // 1..99 non-zero
  }
  const WindowLevel w = percentileWindow(mr, 0.0, 100.0);
  EXPECT_NEAR(w.center - 0.5 * w.width, 1.0, 1e-9);
  EXPECT_NEAR(w.center + 0.5 * w.width, 99.0, 1e-9);
  LabelVolume info(Geometry({1, 1, 1}, {1, 1, 1}, {0, 0, 0}));
  info.setLabel({3, "nodule", {0, 255, 0}});
  const std::vector<std::uint16_t> labels{0, 3};
  const auto o = paintSlice({-600.0F, -600.0F}, p[0], &labels, &info, 0.5);
  EXPECT_EQ(o[3 + 1],
            static_cast<std::uint8_t>(std::lround(0.5 * 127.5 + 0.5 * 255)));  // green channel
  EXPECT_EQ(o[1], 128);
}

// Thin slabs. On the oblique anisotropic grid a linear field's mean over a slab centred on the
// plane is the plane's value (the samples are symmetric), its MIP and MinIP the values half a
// thickness either side along the normal (the field is linear along it).
TEST(SliceImage, SlabMeanMipAndMinIpOfALinearFieldOnAnObliqueGrid) {
  const Geometry g = oblique();
  Volume<float> v(g);
  const auto field = [](const Vec3& p) { return 2.0 * p[0] - 1.0 * p[1] + 3.0 * p[2] + 100.0; };
  for (std::int64_t k = 0; k < 20; ++k)
    for (std::int64_t j = 0; j < 48; ++j)
      for (std::int64_t i = 0; i < 64; ++i)
        v.at(i, j, k) = static_cast<float>(field(g.indexToLps(Index3{i, j, k})));
  const SliceCursor c(g);
  const double t = 10.0;
  for (const SliceOrientation o :
       {SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal}) {
    const SliceFrame f = c.frame(o, 0.7);
    // Samples at most a voxel apart: axial crosses 2.5 mm slices (10 mm: 4 voxels, 5 samples);
    // coronal and sagittal cross the 0.8 and 1.1 mm rows of the rotated grid.
    const int n = slabSamples(g, f, {t, SlabMode::Mip});
    const Vec3 step = g.lpsToIndex(f.origin + f.normal) - g.lpsToIndex(f.origin);
    const double perMm = std::max({std::abs(step[0]), std::abs(step[1]), std::abs(step[2])});
    EXPECT_LE(t * perMm / (n - 1), 1.0 + 1e-9) << "samples further apart than a voxel";
    EXPECT_GE(n, 3);
    const auto mean = resliceValues(v, f, -9999.0F, {t, SlabMode::Mean});
    const auto mip = resliceValues(v, f, -9999.0F, {t, SlabMode::Mip});
    const auto minip = resliceValues(v, f, -9999.0F, {t, SlabMode::MinIp});
    const double slope = std::abs(2.0 * f.normal[0] - 1.0 * f.normal[1] + 3.0 * f.normal[2]);
    int inside = 0;
    for (int y = 0; y < f.height; y += 3) {
      for (int x = 0; x < f.width; x += 3) {
        const Vec3 p = SliceCursor::pixelToLps(f, x, y);
        bool in = true;
        for (const double s : {-0.5 * t, 0.0, 0.5 * t}) {
          const Vec3 q = g.lpsToIndex(p + s * f.normal);
          in = in && q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[0] <= 63 && q[1] <= 47 && q[2] <= 19;
        }
        const auto at = static_cast<std::size_t>(x + f.width * y);
        if (!in || mean[at] == -9999.0F) {
          continue;
        }
        ++inside;
        EXPECT_NEAR(mean[at], field(p), 2e-2) << "view " << static_cast<int>(o);
        EXPECT_NEAR(mip[at], field(p) + 0.5 * t * slope, 2e-2) << "view " << static_cast<int>(o);
        EXPECT_NEAR(minip[at], field(p) - 0.5 * t * slope, 2e-2) << "view " << static_cast<int>(o);
      }
    }
    EXPECT_GT(inside, 20) << "view " << static_cast<int>(o);
  }
}

// A MIP slab finds a bright voxel 3.75 mm off the plane that the plain slice misses, on an
// anisotropic grid (1.25 mm slices); a 0 mm slab is the plain slice.
TEST(SliceImage, MipSlabShowsANoduleOffThePlane) {
  const Geometry g({40, 40, 24}, {0.7, 0.7, 1.25}, {0.0, 0.0, 0.0});
  Volume<float> v(g, -850.0F);
  v.at(20, 20, 15) = 40.0F;  // z = 18.75 mm; the plane at k = 12 (15 mm)
  SliceCursor c(g);
  c.setPosition(g.indexToLps(Index3{20, 20, 12}));
  const SliceFrame f = c.frame(SliceOrientation::Axial, 0.7);
  const auto plain = resliceValues(v, f, -1024.0F);
  EXPECT_EQ(plain, resliceValues(v, f, -1024.0F, {0.0, SlabMode::Mip}));
  EXPECT_EQ(*std::max_element(plain.begin(), plain.end()), -850.0F);
  const auto thin = resliceValues(v, f, -1024.0F, {4.0, SlabMode::Mip});
  EXPECT_EQ(*std::max_element(thin.begin(), thin.end()), -850.0F) << "2 mm either side: not yet";
  const auto slab = resliceValues(v, f, -1024.0F, {10.0, SlabMode::Mip});
  EXPECT_NEAR(*std::max_element(slab.begin(), slab.end()), 40.0F, 0.5F);
  EXPECT_EQ(slabModeFromString("minip"), SlabMode::MinIp);
  EXPECT_FALSE(slabModeFromString("max").has_value());
}

// Patient-aligned views of a patient-aligned grid take the fast slab path (one pass over the
// slab's voxel planes, then one reslice); a grid turned by a microradian takes the general one
// (a reslice per sample). On a smooth field (a 6 mm Gaussian blob off the plane, 1.25 mm
// slices, on a ramp of 4 HU/mm) both give the same mean to 0.05 HU and MIP and MinIP to the
// ramp's change over one voxel, axial and coronal,
// and a slab reaching beyond the volume's last slice leaves the missing samples out in both.
TEST(SliceImage, AxisAlignedSlabsAgreeWithTheGeneralPath) {
  // Turned about x, then y: no view normal stays on an index axis.
  const double c = std::cos(1e-6);
  const double sn = std::sin(1e-6);
  const Mat3 tilt{c, 0.0, sn, sn * sn, c, -sn * c, -c * sn, sn, c * c};
  const Geometry aligned({64, 56, 40}, {0.7, 0.7, 1.25}, {-20.0, -18.0, -25.0});
  const Geometry tilted(aligned.size(), aligned.spacing(), aligned.origin(), tilt);
  const Vec3 blob = aligned.indexToLps(Vec3{30.3, 27.6, 22.4});
  const auto fill = [&](Volume<float>& v) {
    for (std::int64_t k = 0; k < 40; ++k) {
      for (std::int64_t j = 0; j < 56; ++j) {
        for (std::int64_t i = 0; i < 64; ++i) {
          const Vec3 x = v.geometry().indexToLps(Index3{i, j, k});
          const double d = norm(x - blob);
          // A ramp along P and S too, so samples wrongly kept beyond the volume would show.
          v.at(i, j, k) = static_cast<float>(-850.0 + 900.0 * std::exp(-d * d / (2.0 * 36.0)) +
                                             4.0 * (x[1] + x[2]));
        }
      }
    }
  };
  Volume<float> va(aligned);
  Volume<float> vt(tilted);
  fill(va);
  fill(vt);
  for (const SliceOrientation o : {SliceOrientation::Axial, SliceOrientation::Coronal}) {
    for (const double offMm : {3.0, 18.0}) {  // 18 mm: the slab runs out of the volume
      SliceCursor ca(aligned);
      const Vec3 at = blob + Vec3{0.0, o == SliceOrientation::Coronal ? offMm : 0.0,
                                  o == SliceOrientation::Axial ? offMm : 0.0};
      ca.setPosition(at);
      const SliceFrame fa = ca.frame(o, 0.7);
      const SliceFrame& ft = fa;  // the same pixels in LPS, through the turned grid
      for (const SlabMode m : {SlabMode::Mip, SlabMode::MinIp, SlabMode::Mean}) {
        const auto fast = resliceValues(va, fa, -2000.0F, {10.0, m});
        const auto general = resliceValues(vt, ft, -2000.0F, {10.0, m});
        ASSERT_EQ(fast.size(), general.size());
        double worst = 0.0;
        int outsideInOne = 0;
        for (std::size_t i = 0; i < fast.size(); ++i) {
          if (fast[i] == -2000.0F || general[i] == -2000.0F) {
            outsideInOne += fast[i] != general[i] ? 1 : 0;
            continue;
          }
          worst = std::max(worst, static_cast<double>(std::abs(fast[i] - general[i])));
        }
        std::printf("%s %s %4.1f mm: largest difference %.3f HU\n",
                    o == SliceOrientation::Axial ? "axial  " : "coronal", toString(m).data(), offMm,
                    worst);
        // The mean is linear, so it commutes with the in-plane interpolation; a maximum or
        // minimum differs by at most what the field changes over one voxel (1.25 mm of the
        // ramp: 5 HU) where the view's pixels fall between voxel centres (coronal rows).
        EXPECT_LT(worst, m == SlabMode::Mean ? 0.05 : 5.0) << toString(m) << " at " << offMm;
        EXPECT_EQ(outsideInOne, 0);
      }
      // The MIP sees the blob's peak region from 3 mm away; the plain slice at 14 mm does not.
      const auto mip = resliceValues(va, fa, -2000.0F, {10.0, SlabMode::Mip});
      const double peak = static_cast<double>(*std::max_element(mip.begin(), mip.end()));
      if (offMm == 3.0) {
        EXPECT_GT(peak, -850.0 + 0.95 * 900.0);
      }
    }
  }
}

}  // namespace
}  // namespace idv::views
