// `idv dce PATH [--mask FILE] [--no-motion-correction] [--nipple X,Y,Z ...] --out DIR`: the breast
// DCE-MRI reading a surgeon plans from (breast/DceAnalysis.h), written into a folder that appears
// whole or not at all.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "NumberList.h"
#include "TerminalProgress.h"
#include "idv/breast/DceAnalysis.h"
#include "idv/breast/KineticMap.h"
#include "idv/breast/Subtraction.h"
#include "idv/breast/SurfaceExport.h"
#include "idv/core/Errors.h"
#include "idv/core/ItkImageIo.h"
#include "idv/core/StagedPath.h"
#include "idv/dicom/MaskReader.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/importance/Image.h"
#include "idv/views/SliceCursor.h"
#include "idv/views/SliceImage.h"

namespace idv::cli {

namespace fs = std::filesystem;

namespace {

struct DceArgs {
  std::string path;
  std::string mask;
  std::string out;
  bool no_motion_correction = false;
  std::vector<std::string> nipples;  ///< "x,y,z" in LPS mm: the reader's nipple marks
};

/// The study at `path`: its DCE phases stored as separate series when there are such, else the
/// image series with most frames (phases split by the loader).
dicom::LoadedSeries loadStudy(const dicom::ScanResult& scan, ProgressDelegate* progress) {
  const auto groups = dicom::findPhaseSeriesGroups(scan);
  if (!groups.empty()) {
    return dicom::loadPhaseSeries(groups.front(), {}, progress);
  }
  const dicom::SeriesInfo* s = scan.largestImageSeries();
  if (s == nullptr) {
    throw InputError(scan.root.string() + ": no image series found (" +
                     std::to_string(scan.dicom_files) + " DICOM files)");
  }
  return dicom::loadSeries(*s, 0, {}, progress);
}

breast::DceSeries toSeries(dicom::LoadedSeries& s, const std::string& path) {
  if (s.modality != "MR") {
    throw InputError(path + ": DCE analysis needs an MR series; series " + s.series_uid + " is " +
                     (s.modality.empty() ? "of unknown modality" : s.modality));
  }
  breast::DceSeries d;
  d.times_s = s.phase_times_s;
  const std::size_t n = s.isFloat() ? s.float_phases.size() : s.int16_phases.size();
  for (std::size_t p = 0; p < n; ++p) {
    if (s.isFloat()) {
      const Volume<float>& f = s.float_phases[p];
      auto v = std::make_shared<CtVolume>(f.geometry());
      for (std::size_t k = 0; k < f.voxelCount(); ++k) {
        v->data()[k] =
            static_cast<std::int16_t>(std::clamp(std::lround(f.data()[k]), -32768L, 32767L));
      }
      d.phases.push_back(std::move(v));
    } else {
      d.phases.push_back(std::make_shared<const CtVolume>(std::move(s.int16_phases[p])));
    }
  }
  if (d.phases.size() < 3) {
    throw InputError(path + ": series " + s.series_uid + " has " + std::to_string(d.phases.size()) +
                     " phase(s); a DCE study needs a pre-contrast and at least two later phases");
  }
  return d;
}

LabelVolume readMask(const std::string& file, const Geometry& grid, const std::string& series_uid) {
  if (isVolumeFile(file)) {
    LabelVolume m = readLabelFile(file);
    if (!m.geometry().sameGrid(grid)) {
      throw InputError(file + ": the mask is not on the study's grid");
    }
    return m;
  }
  const dicom::ScanResult scan = dicom::scan(file);
  std::vector<std::string> warnings;
  std::optional<dicom::LoadedMask> m = dicom::findMaskFor(scan, grid, {series_uid}, warnings);
  if (!m) {
    throw InputError(file + ": no SEG or RTSTRUCT referencing series " + series_uid +
                     (warnings.empty() ? std::string() : " (" + warnings.front() + ")"));
  }
  return std::move(m->labels);
}

void writePng(const std::vector<std::uint8_t>& rgb, const views::SliceFrame& f,
              const fs::path& file) {
  importance::writePng(importance::fromRgb8(rgb, f.width, f.height), file);
}

void runDce(const DceArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  if (fs::exists(a.out) && !(fs::is_directory(a.out) && fs::is_empty(a.out, ec))) {
    throw InputError(a.out + ": the output folder exists and is not empty");
  }
  TerminalProgress progress;
  const dicom::ScanResult scan = dicom::scan(a.path, {}, &progress);
  dicom::LoadedSeries loaded = loadStudy(scan, &progress);
  for (const auto& w : loaded.warnings) {
    std::cerr << "warning: " << w << "\n";
  }
  const std::string uid = loaded.series_uid;
  const breast::DceSeries dce = toSeries(loaded, a.path);
  const Geometry& g = dce.geometry();
  std::optional<LabelVolume> mask;
  if (!a.mask.empty()) {
    mask = readMask(a.mask, g, uid);
  } else {
    std::vector<std::string> warnings;
    if (auto found = dicom::findMaskFor(scan, g, {uid}, warnings)) {
      mask = std::move(found->labels);
      std::cout << "tumour mask: the " << found->modality << " in " << a.path << "\n";
    }
    for (const auto& w : warnings) {
      std::cerr << "warning: " << w << "\n";
    }
  }

  std::vector<Vec3> marks;
  for (const std::string& n : a.nipples) {
    const std::vector<double> x = parseNumberList(n, "--nipple", 3);
    marks.push_back({x[0], x[1], x[2]});
  }
  breast::DceOptions o;
  o.motion_correction = !a.no_motion_correction;
  breast::DceAnalysis r = breast::analyseDce(dce, mask ? &*mask : nullptr, o, &progress);
  for (const Vec3& m : marks) {
    const BodySide side = breast::markNipple(r, m);
    const Vec3& n = side == BodySide::Left ? *r.anatomy.nipple_left : *r.anatomy.nipple_right;
    std::printf("nipple of the %s breast marked at (%.1f, %.1f, %.1f) mm LPS\n",
                side == BodySide::Left ? "left" : "right", n[0], n[1], n[2]);
  }
  for (const auto& w : r.warnings) {
    std::cerr << "warning: " << w << "\n";
  }

  StagedPath staged(a.out);
  const fs::path dir = staged.temp();
  fs::create_directories(dir);
  nlohmann::json j = breast::lesionsJson(r);
  j["series_uid"] = uid;
  j["phases"] = dce.phases.size();
  j["times_s"] = dce.times_s;
  std::ofstream(dir / "lesions.json") << j.dump(2) << "\n";
  // The early subtraction is kept for the key images below.
  FloatVolume early;
  for (std::size_t p = 1; p < r.dce.phases.size(); ++p) {
    FloatVolume sub = breast::subtraction(r.dce, p);
    writeVolumeFile(sub, dir / ("subtraction-" + std::to_string(p) + ".nrrd"));
    if (p == 1) {
      early = std::move(sub);
    }
  }
  const LabelVolume kinetics = breast::kineticMap(r.dce);
  writeVolumeFile(kinetics.voxels(), dir / "kinetic-map.nrrd");
  writeVolumeFile(r.lesion_labels.voxels(), dir / "lesions.nrrd");
  for (const breast::LesionReport& l : r.lesions) {
    breast::exportSurfaceStl(r.lesion_labels, l.lesion.id,
                             dir / ("lesion-" + std::to_string(l.lesion.id) + ".stl"));
  }
  // Key images: the early subtraction's axial MIP, and the kinetic map over the early
  // subtraction on the axial slice through the first lesion (or the study's centre).
  views::SliceCursor cursor(g);
  if (!r.lesions.empty()) {
    cursor.setPosition(r.lesions.front().measures.center_lps);
  }
  const double pixel = std::min(g.spacing()[0], g.spacing()[1]);
  const views::SliceFrame axial = cursor.frame(views::SliceOrientation::Axial, pixel);
  const views::WindowLevel window = views::percentileWindow(early, 1.0, 99.5);
  const double thickness = static_cast<double>(g.size().z) * g.spacing()[2];
  views::SliceCursor centre(g);
  const views::SliceFrame whole = centre.frame(views::SliceOrientation::Axial, pixel);
  writePng(
      views::paintSlice(views::resliceValues(early, whole, 0.0F,
                                             {std::min(thickness, 200.0), views::SlabMode::Mip}),
                        window),
      whole, dir / "mip-subtraction-1.png");
  const std::vector<std::uint16_t> labels = views::resliceLabels(kinetics, axial);
  writePng(
      views::paintSlice(views::resliceValues(early, axial, 0.0F), window, &labels, &kinetics, 0.55),
      axial, dir / "kinetic-map.png");
  staged.commit();

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %s: %zu lesions, %zu phases, motion correction %s, %.1f s\n", a.out.c_str(),
              r.lesions.size(), dce.phases.size(), r.motion.empty() ? "off" : "on", seconds);
  for (const breast::PhaseAlignment& al : r.motion) {
    std::printf("  phase %zu moved (%.2f, %.2f, %.2f) mm, rotated %.2f deg; MI %.3f -> %.3f\n",
                al.phase, al.translation_mm[0], al.translation_mm[1], al.translation_mm[2],
                norm(al.rotation_deg), al.metric_before, al.metric_after);
  }
  const auto mm = [](const std::optional<double>& d) { return d ? *d : -1.0; };
  for (const breast::LesionReport& l : r.lesions) {
    const breast::LesionMeasures& m = l.measures;
    std::printf(
        "  L%u %-18s %-5s %7.0f mm3  largest %5.1f mm  %-10s %-6s  skin %5.1f  chest wall %5.1f  "
        "nipple %5.1f mm  (%.1f, %.1f, %.1f) mm LPS\n",
        static_cast<unsigned>(l.lesion.id), l.lesion.name.c_str(),
        m.side == BodySide::Left ? "left" : "right", m.volume_mm3, m.largest_diameter_mm,
        l.curve.kinetics ? std::string(breast::toString(l.curve.kinetics->type)).c_str() : "-",
        l.curve.kinetics ? std::string(breast::toString(l.curve.kinetics->initial)).c_str() : "-",
        mm(m.distance_to_skin_mm), mm(m.distance_to_chest_wall_mm), mm(m.distance_to_nipple_mm),
        m.center_lps[0], m.center_lps[1], m.center_lps[2]);
  }
}

}  // namespace

void addDceCommand(CLI::App& app) {
  auto args = std::make_shared<DceArgs>();
  auto* cmd = app.add_subcommand(
      "dce", "Breast DCE-MRI: lesions with measurements and kinetics, subtraction, kinetic map");
  cmd->add_option("path", args->path, "DICOM folder of the DCE study")->required();
  cmd->add_option("--mask", args->mask,
                  "Tumour mask: a DICOM SEG or RTSTRUCT file, or a label volume (.nrrd, ...); "
                  "default: the SEG or RTSTRUCT in PATH that references the study");
  cmd->add_flag("--no-motion-correction", args->no_motion_correction,
                "Analyse the phases as acquired (no rigid registration to the pre-contrast phase)");
  cmd->add_option("--nipple", args->nipples,
                  "A nipple marked by the reader, X,Y,Z in LPS mm (snapped to the nearest skin "
                  "point of that breast, within 10 mm); once per breast. Default: each breast's "
                  "most anterior skin point");
  cmd->add_option("--out", args->out, "Output folder (must not exist or be empty)")->required();
  cmd->callback([args] { runDce(*args); });
}

}  // namespace idv::cli
