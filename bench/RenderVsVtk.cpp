// Our plain DVR against VTK 9.1's vtkFixedPointVolumeRayCastMapper on the same volume, transfer
// function, camera, sample distance and image size, in one run; plus our importance modes and
// the preview frame. Medians over repeated frames; ratio = ours / VTK; PSNR between the images.
// Run under xvfb-run (VTK needs a render window): bench/run-render-bench.sh. --quick: the
// 256x256x99 phantom at 256x256 pixels, 3 frames (the smoke run of `idv bench --quick`).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include "BenchRealCt.h"
#include "BenchSupport.h"
#include "idv/core/MemoryPolicy.h"
#include "idv/core/VtkView.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/phantoms/ThoraxPhantom.h"

using namespace idv;
using namespace idv::importance;
namespace fs = std::filesystem;

namespace {

double psnr(const RgbaImage& a, const RgbaImage& b) {
  double se = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d[3] = {a.pixels[i].r - b.pixels[i].r, a.pixels[i].g - b.pixels[i].g,
                         a.pixels[i].b - b.pixels[i].b};
    se += d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  }
  const double mse = se / (3.0 * static_cast<double>(a.pixels.size()));
  return mse <= 0.0 ? 99.0 : 10.0 * std::log10(1.0 / mse);
}

/// Our image composited over black and quantised to 8 bits, as VTK's window shows it.

RgbaImage opaque8(const RgbaImage& in) {
  RgbaImage out = in;
  for (Rgba& p : out.pixels) {
    p = {std::round(std::clamp(p.r, 0.0f, 1.0f) * 255.0f) / 255.0f,
         std::round(std::clamp(p.g, 0.0f, 1.0f) * 255.0f) / 255.0f,
         std::round(std::clamp(p.b, 0.0f, 1.0f) * 255.0f) / 255.0f, 1.0f};
  }
  return out;
}

/// VTK's pipeline for one case, kept alive so its frames can interleave with ours.
class VtkPeer {
 public:
  VtkPeer(CtVolume& volume, const TransferFunction& tf, const Camera& cam, double step, bool shaded)
      : data_(asVtkImage(volume)) {
    for (const TfPoint& p : tf.points()) {
      const double v = std::clamp(p.value, -32768.0, 32767.0);
      colour_->AddRGBPoint(v, p.r, p.g, p.b);
      opacity_->AddPoint(v, p.opacity);
    }
    property_->SetColor(colour_);
    property_->SetScalarOpacity(opacity_);
    property_->SetScalarOpacityUnitDistance(tf.referenceMm());
    property_->SetInterpolationTypeToLinear();
    property_->SetShade(shaded ? 1 : 0);
    property_->SetAmbient(0.3);
    property_->SetDiffuse(0.7);
    property_->SetSpecular(0.2);
    property_->SetSpecularPower(20.0);
    mapper_->SetInputData(data_);
    mapper_->SetSampleDistance(step);
    mapper_->SetInteractiveSampleDistance(step);
    mapper_->SetImageSampleDistance(1.0);
    mapper_->SetMinimumImageSampleDistance(1.0);
    mapper_->SetMaximumImageSampleDistance(1.0);
    mapper_->SetAutoAdjustSampleDistances(0);
    mapper_->SetLockSampleDistanceToInputSpacing(0);
    mapper_->SetNumberOfThreads(2);
    actor_->SetMapper(mapper_);
    actor_->SetProperty(property_);
    renderer_->AddVolume(actor_);
    renderer_->SetBackground(0, 0, 0);
    vtkCamera* vc = renderer_->GetActiveCamera();
    vc->SetPosition(cam.position.data());
    vc->SetFocalPoint(cam.focal_point.data());
    vc->SetViewUp(cam.view_up.data());
    vc->SetViewAngle(cam.view_angle_deg);
    window_->SetOffScreenRendering(1);
    window_->SetSize(cam.width, cam.height);
    window_->AddRenderer(renderer_);
    renderer_->ResetCameraClippingRange();
    window_->Render();  // warm-up
  }
  double frame() {
    actor_->Modified();
    const auto t0 = std::chrono::steady_clock::now();
    window_->Render();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  RgbaImage image() {
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window_);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkImageData* img = grab->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    RgbaImage out(dims[0], dims[1]);
    const auto* px = static_cast<const unsigned char*>(img->GetScalarPointer());
    for (int y = 0; y < dims[1]; ++y) {
      for (int x = 0; x < dims[0]; ++x) {
        const unsigned char* q = px + 3 * (x + dims[0] * (dims[1] - 1 - y));
        out.at(x, y) = {q[0] / 255.0f, q[1] / 255.0f, q[2] / 255.0f, 1.0f};
      }
    }
    return out;
  }

 private:
  vtkSmartPointer<vtkImageData> data_;
  vtkNew<vtkColorTransferFunction> colour_;
  vtkNew<vtkPiecewiseFunction> opacity_;
  vtkNew<vtkVolumeProperty> property_;
  vtkNew<vtkFixedPointVolumeRayCastMapper> mapper_;
  vtkNew<vtkVolume> actor_;
  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkRenderWindow> window_;
};

double renderOurs(Renderer& r, const Camera& cam, int frames, RgbaImage* out,
                  RenderOptions options = {}) {
  RenderStats st;
  *out = r.render(&cam, &st, options);  // warm-up (prepares the scene once)
  std::vector<double> times;
  for (int f = 0; f < frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    *out = r.render(&cam, &st, options);
    times.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return bench::median(times);
}

struct Row {
  std::string name, peer;
  double ours = 0, peer_ms = 0, psnr = 0;
};

}  // namespace

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  bool quick = false;
  bool plainOnly = false;
  int framesArg = 0;
  std::string csv = "render-vs-vtk.csv";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    if (a == "--plain-only")
      plainOnly = true;  // just the plain-DVR comparisons with VTK (quick iteration)
    if (a == "--frames" && i + 1 < argc)
      framesArg = std::stoi(argv[++i]);
  }
  const int frames = framesArg > 0 ? framesArg : (quick ? 3 : 7);
  const fs::path resources = IDV_RESOURCES_DIR;
  std::vector<Row> rows;

  struct Case {
    std::string name;
    std::shared_ptr<CtVolume> volume;
    std::shared_ptr<LabelVolume> labels;
    std::string tf;
  };
  std::vector<Case> cases;
  {
    phantoms::ThoraxSpec spec;
    spec.size = quick ? Size3{256, 256, 99} : Size3{512, 512, 198};
    spec.spacing_mm = quick ? Vec3{1.36, 1.36, 4.0} : Vec3{0.68, 0.68, 2.0};
    spec.effects = phantoms::EffectSpec::parse("noise");
    auto p = phantoms::makeThorax(spec);
    cases.push_back({"thorax phantom " + std::to_string(spec.size.x) + "x" +
                         std::to_string(spec.size.y) + "x" + std::to_string(spec.size.z) +
                         ", opaque body",
                     std::make_shared<CtVolume>(std::move(p.hu)),
                     std::make_shared<LabelVolume>(std::move(p.nodules)), "ct-body"});
  }
  const fs::path lidc = fs::path(IDV_SHARED_DATA_DIR) / "lidc-idri-0001";
  if (!quick && fs::exists(lidc)) {
    auto l = dicom::loadPath(lidc);
    cases.push_back({"LIDC-IDRI-0001 512x512x133, lung transfer function",
                     std::make_shared<CtVolume>(std::move(l.int16_phases.front())), nullptr,
                     "ct-lung"});
  }
  const int size = quick ? 256 : 512;
  const double step = 0.68;
  for (Case& c : cases) {
    const TransferFunction tf =
        transferFunctionFromJson(nlohmann::json{{"preset", c.tf}}, resources, "bench");
    const Camera cam = Camera::framing(c.volume->geometry(), {0, -1, 0.15}, {0, 0, 1}, size, size);
    for (int variant = 0; variant < 3; ++variant) {
      const bool shaded = variant > 0;
      const bool cell = variant == 2;  // fast_gradients: the trilinear cell's derivative
      Scene s;
      s.volumes.emplace_back(std::shared_ptr<const CtVolume>(c.volume));
      SceneObject o;
      o.name = "all";
      o.tf = tf;
      o.shaded = shaded;
      s.objects.push_back(o);
      s.camera = cam;
      s.sample_distance_mm = step;
      s.effects.fast_gradients = cell;
      Renderer ours(std::move(s));
      RgbaImage mine = ours.render(&cam);  // warm-up: prepares the scene once
      VtkPeer vtk(*c.volume, tf, cam, step, shaded);
      // Frames alternate between the two renderers so both see the same machine state.
      std::vector<double> oursTimes;
      std::vector<double> vtkTimes;
      for (int f = 0; f < frames; ++f) {
        vtkTimes.push_back(vtk.frame());
        const auto t0 = std::chrono::steady_clock::now();
        mine = ours.render(&cam);
        oursTimes.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
      {
        RenderStats st;
        (void)ours.render(&cam, &st);
        std::printf(
            "  %s: %.1f samples/ray, %.0f%% rays terminated early, %llu bricks skipped, %.1f cell "
            "samples skipped/ray\n",
            shaded ? "shaded" : "unshaded",
            static_cast<double>(st.samples) /
                static_cast<double>(std::max<std::uint64_t>(st.rays, 1)),
            100.0 * static_cast<double>(st.rays_terminated_early) /
                static_cast<double>(std::max<std::uint64_t>(st.rays, 1)),
            static_cast<unsigned long long>(st.bricks_skipped),
            static_cast<double>(st.cells_skipped) /
                static_cast<double>(std::max<std::uint64_t>(st.rays, 1)));
      }
      const RgbaImage vtkImage = vtk.image();
      rows.push_back(
          {c.name + (shaded ? (cell ? ", shaded (cell gradients)" : ", shaded") : ", unshaded") +
               ": plain DVR",
           "vtkFixedPointVolumeRayCastMapper", bench::median(oursTimes), bench::median(vtkTimes),
           psnr(opaque8(mine), vtkImage)});
      // The images go next to the CSV (idv bench runs this from the user's folder).
      const fs::path images = fs::path(csv).parent_path();
      writePng(mine, (images / ("bench-ours-" + std::to_string(rows.size()) + ".png")).string());
      writePng(vtkImage, (images / ("bench-vtk-" + std::to_string(rows.size()) + ".png")).string());
    }
    if (c.labels && !plainOnly) {
      // Accuracy against time: sampling distance 0.25-4 voxels, ours and VTK's fixed-point
      // mapper, each image's RMSE (8-bit RGB) against our 1/8-voxel reference.
      Scene rs;
      rs.volumes.emplace_back(std::shared_ptr<const CtVolume>(c.volume));
      SceneObject ro;
      ro.name = "all";
      ro.tf = tf;
      rs.objects.push_back(ro);
      rs.camera = cam;
      const double voxel =
          std::min({c.volume->geometry().spacing()[0], c.volume->geometry().spacing()[1],
                    c.volume->geometry().spacing()[2]});
      rs.sample_distance_mm = voxel / 8.0;
      RenderOptions fixed;
      fixed.jitter = false;
      const RgbaImage reference = opaque8(Renderer(rs).render(&cam, nullptr, fixed));
      std::ofstream acc(fs::path(csv).parent_path() / "sampling-vs-vtk.csv");
      acc << "renderer,sample_distance_voxels,ms,rmse\n";
      for (const double d : {0.25, 0.5, 1.0, 2.0, 4.0}) {
        Scene sd = rs;
        sd.sample_distance_mm = d * voxel;
        Renderer r(sd);
        RgbaImage img;
        const double ms = renderOurs(r, cam, frames, &img, fixed);
        VtkPeer peer(*c.volume, tf, cam, d * voxel, false);
        std::vector<double> vt;
        for (int f = 0; f < frames; ++f) {
          vt.push_back(peer.frame());
        }
        acc << "idv," << d << ',' << ms << ',' << rmse8(opaque8(img), reference) << '\n';
        acc << "vtkFixedPointVolumeRayCastMapper," << d << ',' << bench::median(vt) << ','
            << rmse8(peer.image(), reference) << '\n';
        std::printf("sampling %.2f voxels: idv %.1f ms RMSE %.2f, VTK %.1f ms RMSE %.2f\n", d, ms,
                    rmse8(opaque8(img), reference), bench::median(vt),
                    rmse8(peer.image(), reference));
      }
      // Importance modes against our own plain DVR (same frame), and the 256^2 preview.
      auto labels = std::shared_ptr<const LabelVolume>(c.labels);
      auto scene = [&](Compositing mode) {
        Scene s;
        s.volumes.emplace_back(std::shared_ptr<const CtVolume>(c.volume));
        s.labels = labels;
        SceneObject ctx;
        ctx.name = "chest";
        ctx.importance = 0.1;
        ctx.tf =
            transferFunctionFromJson(nlohmann::json{{"preset", "ct-lung"}}, resources, "bench");
        SceneObject focus;
        focus.name = "nodules";
        focus.source.kind = ObjectSource::Kind::Label;
        focus.source.label = 0;
        focus.importance = 1.0;
        focus.tf =
            transferFunctionFromJson(nlohmann::json{{"preset", "nodule-red"}}, resources, "bench");
        s.objects = {ctx, focus};
        s.compositing = mode;
        s.camera = cam;
        s.sample_distance_mm = step;
        return s;
      };
      // Frames of the mode and of plain DVR alternate, as with VTK above.
      RgbaImage img;
      Renderer dvr(scene(Compositing::None));
      (void)dvr.render(&cam);  // warm-up: prepares the scene once
      for (auto [mode, label] : {std::pair{Compositing::MImPConical, "MImP conical"},
                                 std::pair{Compositing::AImCImage, "AImC image-space"},
                                 std::pair{Compositing::AImCObject, "AImC object-space"}}) {
        Renderer r(scene(mode));
        (void)r.render(&cam);
        std::vector<double> modeTimes;
        std::vector<double> baseTimes;
        for (int f = 0; f < 2 * frames + 1; ++f) {
          auto t0 = std::chrono::steady_clock::now();
          img = dvr.render(&cam);
          baseTimes.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
          t0 = std::chrono::steady_clock::now();
          img = r.render(&cam);
          modeTimes.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
        }
        rows.push_back({c.name + ": " + label, "idv plain DVR (same frames)",
                        bench::median(modeTimes), bench::median(baseTimes), 0.0});
      }
      Renderer preview(scene(Compositing::MImPConical));
      Camera small = cam;
      small.width = small.height = 256;
      rows.push_back({c.name + ": 256x256 preview, MImP conical", "(target 60 ms)",
                      renderOurs(preview, small, frames, &img), 60.0, 0.0});
    }
  }
  // The LIDC scene as the workstation shows it -- detected findings as focus in two context
  // bands, lung transfer function, shaded -- every mode a fresh renderer over an 8-view orbit
  // (BenchRealCt.h, as `idv bench --real-ct`): steady frames against plain DVR's, and
  // real-ct.csv beside the csv with the first frames and sample counts.
  if (!quick && !plainOnly && fs::exists(lidc)) {
    std::ostringstream md;
    const std::vector<idv::cli::RealCtRow> orbit =
        idv::cli::benchRealCt(lidc, 8, fs::path(csv).parent_path(), md);
    for (const idv::cli::RealCtRow& r : orbit) {
      rows.push_back({"LIDC-IDRI-0001, detected findings in context bands, 8-view orbit: " + r.name,
                      "idv plain DVR (same orbit, steady)", r.steady_ms, orbit.front().steady_ms,
                      0.0});
    }
  }
  std::ofstream out(csv);
  out << "case,peer,ours_ms,peer_ms,ratio,psnr_db\n";
  std::printf("%-78s %9s %9s %7s %7s\n", "case", "ours ms", "peer ms", "ratio", "PSNR");
  for (const Row& r : rows) {
    out << '"' << r.name << "\",\"" << r.peer << "\"," << r.ours << ',' << r.peer_ms << ','
        << r.ours / r.peer_ms << ',' << r.psnr << "\n";
    std::printf("%-78s %9.1f %9.1f %7.2f %7.1f\n", r.name.c_str(), r.ours, r.peer_ms,
                r.ours / r.peer_ms, r.psnr);
  }
  std::cout << "wrote " << csv << "\n";
  return 0;
}
