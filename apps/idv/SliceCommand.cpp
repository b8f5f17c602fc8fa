#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "Commands.h"
#include "NumberList.h"
#include "TerminalProgress.h"
#include "idv/core/Errors.h"
#include "idv/core/ItkImageIo.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/importance/Image.h"
#include "idv/views/SliceCursor.h"
#include "idv/views/SliceImage.h"

namespace idv::cli {

namespace {

struct SliceArgs {
  std::string path;
  std::string series;
  std::string plane = "axial";
  std::string at;
  double slab_mm = 0.0;
  std::string mode = "mip";
  std::string window = "lung";
  double pixel_mm = 0.0;
  std::string out;
};

views::WindowLevel windowOf(const std::string& name) {
  for (const views::WindowLevel& w : views::ctWindowPresets()) {
    std::string lower = w.name;
    for (char& c : lower) {
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    if (lower == name || (name == "soft" && lower == "soft tissue")) {
      return w;
    }
  }
  const std::vector<double> wl =
      parseNumberList(name, "--window (lung, mediastinum, bone, soft or W,L)", 2);
  if (!(wl[0] > 0.0)) {
    throw InputError("--window: the width must be positive");
  }
  return {"W " + std::to_string(std::lround(wl[0])) + " L " + std::to_string(std::lround(wl[1])),
          wl[1], wl[0]};
}

void runSlice(const SliceArgs& a) {
  const auto orientation = a.plane == "axial"      ? views::SliceOrientation::Axial
                           : a.plane == "coronal"  ? views::SliceOrientation::Coronal
                           : a.plane == "sagittal" ? views::SliceOrientation::Sagittal
                                                   : throw InputError("--plane: '" + a.plane +
                                                                      "' is not axial, coronal or "
                                                                      "sagittal");
  const auto mode = views::slabModeFromString(a.mode);
  if (!mode) {
    throw InputError("--mode: '" + a.mode + "' is not mip, minip or mean");
  }
  if (!std::isfinite(a.slab_mm) || a.slab_mm < 0.0 || a.slab_mm > 200.0) {
    throw InputError("--slab: the thickness must lie in 0..200 mm");
  }
  const views::WindowLevel window = windowOf(a.window);
  Volume<float> volume;
  if (isVolumeFile(a.path)) {
    volume = readVolumeFile(a.path);
  } else {
    TerminalProgress progress;
    const dicom::LoadedSeries s = dicom::loadPath(a.path, a.series, {}, &progress);
    volume = s.floatCopy(0);
  }
  const Geometry& g = volume.geometry();
  views::SliceCursor cursor(g);
  if (!a.at.empty()) {
    const std::vector<double> p = parseNumberList(a.at, "--at (x,y,z in LPS mm)", 3);
    cursor.setPosition({p[0], p[1], p[2]});
  }
  const double pixel =
      a.pixel_mm > 0.0 ? a.pixel_mm : std::min({g.spacing()[0], g.spacing()[1], g.spacing()[2]});
  const views::SliceFrame f = cursor.frame(orientation, pixel);
  const views::Slab slab{a.slab_mm, *mode};
  const std::vector<std::uint8_t> rgb =
      views::paintSlice(views::resliceValues(volume, f, -1024.0F, slab), window);
  importance::RgbaImage img = importance::fromRgb8(rgb, f.width, f.height);
  importance::writePng(img, a.out);
  const Vec3& c = cursor.position();
  std::printf("wrote %s: %s %dx%d, %.2f mm pixels, through (%.1f, %.1f, %.1f) mm LPS, %s",
              a.out.c_str(), a.plane.c_str(), f.width, f.height, pixel, c[0], c[1], c[2],
              window.name.c_str());
  if (a.slab_mm > 0.0) {
    std::printf(", %s slab %.1f mm (%d samples)", std::string(views::toString(*mode)).c_str(),
                a.slab_mm, views::slabSamples(g, f, slab));
  }
  std::printf("\n");
}

}  // namespace

void addSliceCommand(CLI::App& app) {
  auto args = std::make_shared<SliceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "slice", "Write an axial, coronal or sagittal slice or thick slab (MIP, MinIP, mean) as PNG");
  cmd->add_option("path", args->path, "DICOM folder, DICOMDIR or volume file")->required();
  cmd->add_option("--series", args->series, "SeriesInstanceUID (default: the largest series)");
  cmd->add_option("--plane", args->plane, "axial, coronal or sagittal (default axial)");
  cmd->add_option("--at", args->at,
                  "a point the slice passes through, x,y,z in LPS mm "
                  "(default: the volume's centre)");
  cmd->add_option("--slab", args->slab_mm, "slab thickness in mm (default 0: the plain slice)");
  cmd->add_option("--mode", args->mode, "slab mode: mip, minip or mean (default mip)");
  cmd->add_option("--window", args->window,
                  "lung, mediastinum, bone, soft or W,L in HU (default lung)");
  cmd->add_option("--pixel", args->pixel_mm, "pixel size in mm (default: the finest spacing)");
  cmd->add_option("--out", args->out, "PNG to write")->required();
  cmd->callback([args] { runSlice(*args); });
}

}  // namespace idv::cli
