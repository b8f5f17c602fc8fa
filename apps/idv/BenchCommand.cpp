// `idv bench [--quick] --out DIR`: the end-to-end report of what accuracy costs in time, on
// the thorax phantom and the analytic nested spheres: effect costs against plain DVR (and that
// unused effects cost nothing), sampling distance and preview resolution against RMSE to a fine
// reference, scaling with volume size, image size and threads, peak memory per stage, and --
// when the bench programs are built beside idv -- global VPImC against epsilon and the detection
// knobs. Writes CSV files, report.md and PNG plots (idv-plot, Qt Charts offscreen).
// Frames are interleaved and medians reported; ratios are measured in the same run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "BenchRealCt.h"
#include "BenchScenes.h"
#include "BenchSupport.h"
#include "Commands.h"
#include "RssSampler.h"
#include "SceneResolver.h"
#include "idv/core/Errors.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/importance/VisibilityBalance.h"

namespace idv::cli {

namespace fs = std::filesystem;
using importance::Compositing;
using importance::Renderer;
using importance::RenderOptions;
using importance::Scene;

namespace {

struct BenchArgs {
  std::string out = "idv-bench";
  bool quick = false;
  std::string real_ct;  ///< a chest CT folder for the real-CT rows (none: skipped)
};

double frameMs(Renderer& r, const RenderOptions& o = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  r.render(nullptr, nullptr, o);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Nearest upsampling of a preview to w x h.
importance::RgbaImage upsample(const importance::RgbaImage& p, int w, int h) {
  importance::RgbaImage out(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int sx = std::min(p.width - 1, x * p.width / w);
      const int sy = std::min(p.height - 1, y * p.height / h);
      out.pixels[static_cast<std::size_t>(x + w * y)] =
          p.pixels[static_cast<std::size_t>(sx + p.width * sy)];
    }
  }
  return out;
}

struct Report {
  fs::path dir;
  std::ostringstream md;
  std::string plotter;
  void plot(const std::string& csv, const std::string& x, const std::string& y,
            const std::string& series, const std::string& title, const std::string& png,
            bool logx) {
    if (plotter.empty()) {
      md << "\n(plot " << png << " not drawn: idv-plot was not built)\n";
      return;
    }
    std::string cmd = "\"" + plotter + "\" --csv \"" + (dir / csv).string() + "\" --x " + x +
                      " --y " + y + (series.empty() ? "" : " --series " + series) + " --title \"" +
                      title + "\" --out \"" + (dir / png).string() + "\"" +
                      (logx ? " --logx" : "") + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) {
      md << "\n![" << title << "](" << png << ")\n";
    } else {
      md << "\n(plot " << png << " failed)\n";
    }
  }
};

void runBench(const BenchArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir(a.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(a.out + ": cannot create the output folder: " + ec.message());
  }
  Report rep;
  rep.dir = dir;
  const fs::path self = fs::canonical("/proc/self/exe").parent_path();
  if (fs::exists(self / "idv-plot")) {
    rep.plotter = (self / "idv-plot").string();
  }
  const int frames = a.quick ? 3 : 7;
  const int image = a.quick ? 256 : 512;
  rep.md << "# idv benchmark report" << (a.quick ? " (--quick)" : "") << "\n\nMedians of " << frames
         << " interleaved frames; ratios from the same run. Thorax phantom "
         << (a.quick ? "256x256x80 (1.4 x 1.4 x 4 mm)" : "512x512x160 (0.7 x 0.7 x 2 mm)") << ", "
         << image << "x" << image << " image, 2 threads.\n";
  std::vector<std::pair<std::string, double>> memory;

  // ---- effect costs ------------------------------------------------------------------------
  const Scene base = bench::thoraxNodulesScene(a.quick, image, resourceDir());
  memory.emplace_back("phantom", bench::peakRssMb());
  std::vector<std::pair<std::string, Scene>> variants;
  variants.emplace_back("plain DVR", base);
  {
    Scene s = base;
    s.effects.halo_width_px = 9;  // parameters of effects that are off
    s.effects.cutout_slope = 2.0;
    s.objects[0].sparse_style = importance::Style::MIP;
    s.objects[1].importance = s.objects[0].importance;  // no focus: MImP has nothing to cut for
    s.compositing = Compositing::MImPConical;
    variants.emplace_back("plain DVR, unused effects configured but off", s);
  }
  const auto with = [&](const char* name, const std::function<void(Scene&)>& f) {
    Scene s = base;
    f(s);
    variants.emplace_back(name, std::move(s));
  };
  with("+ shading", [](Scene& s) { s.objects[0].shaded = s.objects[1].shaded = true; });
  with("+ MImP cylindrical", [](Scene& s) { s.compositing = Compositing::MImPCylindrical; });
  with("+ MImP conical", [](Scene& s) { s.compositing = Compositing::MImPConical; });
  with("+ AImC image-space", [](Scene& s) { s.compositing = Compositing::AImCImage; });
  with("+ AImC object-space", [](Scene& s) { s.compositing = Compositing::AImCObject; });
  with("+ local VPImC", [](Scene& s) { s.compositing = Compositing::VPImCLocal; });
  with("+ halo", [](Scene& s) {
    s.compositing = Compositing::MImPConical;
    s.effects.halo = true;
  });
  with("+ contours (context)", [](Scene& s) { s.objects[0].style = importance::Style::Contour; });
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (auto& [name, s] : variants) {
    renderers.push_back(std::make_unique<Renderer>(s));
    renderers.back()->render();  // prepare outside the timing
  }
  std::vector<std::vector<double>> times(variants.size());
  for (int f = 0; f < frames; ++f) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      times[v].push_back(frameMs(*renderers[v]));
    }
  }
  const double plain = bench::median(times[0]);
  {
    std::ofstream csv(dir / "effects.csv");
    csv << "case,ours_ms,plain_dvr_ms,ratio\n";
    rep.md << "\n## Effect costs\n\n| case | ms | x plain DVR |\n|---|---:|---:|\n";
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const double m = bench::median(times[v]);
      csv << '"' << variants[v].first << "\"," << m << ',' << plain << ',' << m / plain << '\n';
      char row[160];
      std::snprintf(row, sizeof row, "| %s | %.1f | %.2f |\n", variants[v].first.c_str(), m,
                    m / plain);
      rep.md << row;
    }
    // Global VPImC: one balance (normalised) and the frame after it.
    Scene g = base;
    g.compositing = Compositing::VPImCGlobal;
    g.effects.vpimc_normalised = true;
    Renderer rg(g);
    rg.render();
    const importance::BalanceReport br = importance::balanceVisibility(rg);
    const double m = br.ms + frameMs(rg);
    csv << "\"+ global VPImC (balance + frame)\"," << m << ',' << plain << ',' << m / plain << '\n';
    char row[200];
    std::snprintf(row, sizeof row,
                  "| + global VPImC (balance of %d renders + frame, %s) | %.1f | %.2f |\n",
                  br.iterations, br.stop_reason.c_str(), m, m / plain);
    rep.md << row;
  }
  renderers.clear();
  memory.emplace_back("effect costs", bench::peakRssMb());

  // ---- the same modes on a real chest CT, over an orbit --------------------------------------
  if (!a.real_ct.empty()) {
    benchRealCt(a.real_ct, 8, dir, rep.md);
    memory.emplace_back("real CT", bench::peakRssMb());
  }

  // ---- sampling distance against RMSE --------------------------------------------------------
  {
    const double voxel = std::min(
        {base.geometry().spacing()[0], base.geometry().spacing()[1], base.geometry().spacing()[2]});
    RenderOptions fixed;
    fixed.jitter = false;
    Scene ref = base;
    ref.sample_distance_mm = 0.125 * voxel;
    Renderer rr(ref);
    const importance::RgbaImage reference = rr.render(nullptr, nullptr, fixed);
    std::ofstream csv(dir / "sampling.csv");
    csv << "sample_distance_voxels,ms,rmse\n";
    rep.md
        << "\n## Sampling distance against error\n\nReference: 1/8 voxel. RMSE in 8-bit units.\n\n"
           "| distance (voxels) | ms | RMSE |\n|---:|---:|---:|\n";
    for (const double d : {0.25, 0.5, 1.0, 2.0, 4.0}) {
      Scene s = base;
      s.sample_distance_mm = d * voxel;
      Renderer r(s);
      const importance::RgbaImage img = r.render(nullptr, nullptr, fixed);
      std::vector<double> t;
      for (int f = 0; f < frames; ++f) {
        t.push_back(frameMs(r, fixed));
      }
      const double e = importance::rmse8(img, reference);
      csv << d << ',' << bench::median(t) << ',' << e << '\n';
      char row[96];
      std::snprintf(row, sizeof row, "| %.2f | %.1f | %.2f |\n", d, bench::median(t), e);
      rep.md << row;
    }
    rep.md << "\nVTK's fixed-point mapper at the same settings: `bench/run-render-bench.sh` (PSNR "
              "per case).\n";
    csv.close();  // flushed before the plotter reads it
    rep.plot("sampling.csv", "ms", "rmse", "", "RMSE against time, sampling 0.25-4 voxels",
             "sampling.png", false);

    // ---- preview resolution ----------------------------------------------------------------
    Renderer full(base);
    const importance::RgbaImage fullImg = full.render(nullptr, nullptr, fixed);
    std::ofstream pcsv(dir / "preview.csv");
    pcsv << "downsample,ms,rmse\n";
    rep.md << "\n## Preview resolution\n\n| downsample | ms | RMSE vs full |\n|---:|---:|---:|\n";
    for (const int ds : {1, 2, 4, 8}) {
      RenderOptions o = fixed;
      o.downsample = ds;
      const importance::RgbaImage img = full.render(nullptr, nullptr, o);
      std::vector<double> t;
      for (int f = 0; f < frames; ++f) {
        t.push_back(frameMs(full, o));
      }
      const double e = importance::rmse8(upsample(img, fullImg.width, fullImg.height), fullImg);
      pcsv << ds << ',' << bench::median(t) << ',' << e << '\n';
      char row[96];
      std::snprintf(row, sizeof row, "| %d | %.1f | %.2f |\n", ds, bench::median(t), e);
      rep.md << row;
    }
    pcsv.close();  // flushed before the plotter reads it
    rep.plot("preview.csv", "ms", "rmse", "", "Preview: RMSE against time (downsample 8, 4, 2, 1)",
             "preview.png", false);
  }
  memory.emplace_back("accuracy", bench::peakRssMb());

  // ---- scaling ----------------------------------------------------------------------------------
  {
    std::ofstream csv(dir / "scaling.csv");
    csv << "kind,size,threads,ms\n";
    rep.md << "\n## Scaling\n\n| kind | size | 1 thread ms | 2 threads ms | speed-up "
              "|\n|---|---:|---:|---:|---:|\n";
    const auto measure = [&](const char* kind, int size, Renderer& r,
                             const importance::Camera& cam) {
      double ms[2] = {0.0, 0.0};
      for (const int threads : {1, 2}) {
        RenderOptions o;
        o.threads = threads;
        r.render(&cam, nullptr, o);
        std::vector<double> t;
        for (int f = 0; f < frames; ++f) {
          const auto t0 = std::chrono::steady_clock::now();
          r.render(&cam, nullptr, o);
          t.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
        }
        ms[threads - 1] = bench::median(t);
        csv << kind << ',' << size << ',' << threads << ',' << ms[threads - 1] << '\n';
      }
      char row[128];
      std::snprintf(row, sizeof row, "| %s | %d | %.1f | %.1f | %.2f |\n", kind, size, ms[0], ms[1],
                    ms[0] / ms[1]);
      rep.md << row;
    };
    const std::vector<int> volumes =
        a.quick ? std::vector<int>{128, 192, 256} : std::vector<int>{128, 256, 384, 512};
    for (const int n : volumes) {
      const std::string spec =
          "{\"volumes\": [{\"analytic\": \"nested-spheres\", \"size\": " + std::to_string(n) +
          "}], \"labels\": {\"truth\": true}, \"objects\": [{\"source\": {\"label\": \"any\"}, "
          "\"tf\": {\"preset\": \"analytic-shell\"}}], \"image\": {\"width\": 256, \"height\": "
          "256}, "
          "\"camera\": {\"from\": \"anterior\"}, \"sample_distance_mm\": 0.5}";
      Scene s = resolveScene(importance::parseScene(spec, "bench", resourceDir()), ".");
      Renderer r(s);
      measure("volume n^3 (256^2 image)", n, r, r.scene().camera);
    }
    Renderer r(base);
    for (const int px :
         a.quick ? std::vector<int>{128, 256, 512} : std::vector<int>{128, 256, 512, 1024}) {
      importance::Camera cam = base.camera;
      cam.width = cam.height = px;
      measure("image px^2 (thorax)", px, r, cam);
    }
    csv.close();  // flushed before the plotter reads it
    rep.plot("scaling.csv", "size", "ms", "kind", "Time against volume size and image size",
             "scaling.png", false);
  }
  memory.emplace_back("scaling", bench::peakRssMb());

  // ---- the bench programs, when built
  // ------------------------------------------------------------
  const auto sibling = [&](const char* name, const std::string& args, const char* csv) {
    const fs::path exe = self / name;
    if (!fs::exists(exe)) {
      rep.md << "\n(" << name << " not built: configure with IDV_BUILD_BENCH=ON)\n";
      return false;
    }
    const std::string cmd = "\"" + exe.string() + "\" " + args + " --out \"" +
                            (dir / csv).string() + "\" > \"" +
                            (dir / (std::string(csv) + ".log")).string() + "\" 2>&1";
    return std::system(cmd.c_str()) == 0;
  };
  const std::string quick = a.quick ? "--quick" : "";
  if (sibling("idv_bench_vpimc", quick, "vpimc.csv")) {
    rep.md << "\n## Visibility and VPImC\n\nSee `vpimc.csv`: visibility pass and local VPImC "
              "against plain DVR "
              "and AImC; global VPImC renders and time against epsilon.\n";
    rep.plot("vpimc.csv", "epsilon", "iterations", "", "Global VPImC: renders against epsilon",
             "vpimc-epsilon.png", true);
  }
  if (sibling("idv_bench_detection_knobs", quick, "detection-knobs.csv")) {
    rep.md << "\n## Detection: accuracy against time\n\nSee `detection-knobs.csv` (scales, working "
              "resolution; "
              "sensitivity at <= 2 FP/scan, median diameter error, time per scan).\n";
    rep.plot("detection-knobs.csv", "ms", "sensitivity_2fp", "config",
             "Detection sensitivity against time", "detection-knobs.png", false);
  }
  if (sibling("idv_bench_detection_slices", quick, "detection-slices.csv")) {
    rep.md
        << "\n## Detection by slice thickness\n\nOne chest at each thickness, its candidates "
           "searched on working grids of 2 and 1.25 mm (the default) and on the native slices "
           "(`detection-slices.csv`; peak: the process's resident memory during detection, added: "
           "what detection added to what the process held before it, input: the CT "
           "itself):\n\n| slices (mm) | search | s | peak MB | added MB | input MB | solid >= 4 "
           "mm | all nodules |\n|---:|---|---:|---:|---:|---:|---:|---:|\n";
    std::ifstream in(dir / "detection-slices.csv");
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::vector<std::string> c;
      std::string cell;
      std::stringstream ss(line);
      while (std::getline(ss, cell, ',')) {
        c.push_back(cell);
      }
      if (c.size() < 10) {
        continue;
      }
      c[2].erase(std::remove(c[2].begin(), c[2].end(), '"'), c[2].end());
      rep.md << "| " << c[0] << " | " << c[2] << " | " << std::stod(c[3]) / 1000.0 << " | "
             << std::lround(std::stod(c[4])) << " | " << std::lround(std::stod(c[5])) << " | "
             << std::lround(std::stod(c[6])) << " | " << c[7] << " | " << c[8] << " |\n";
    }
  }
  // ---- peers in the same run: VTK's fixed-point ray caster (under a virtual display) and
  // ITK's Hessian objectness, on the same inputs; then the micro-benchmarks.
  const auto run = [&](const std::string& cmd, const std::string& log) {
    return std::system((cmd + " > \"" + (dir / log).string() + "\" 2>&1").c_str()) == 0;
  };
  std::vector<std::vector<std::string>> peerRows;  // peer, case, ours_ms, peer_ms, ratio
  const auto readCsv = [](const fs::path& f) {
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(f);
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::string cell;
      bool quoted = false;
      for (const char ch : line) {
        if (ch == '"') {
          quoted = !quoted;
        } else if (ch == ',' && !quoted) {
          cells.push_back(cell);
          cell.clear();
        } else {
          cell += ch;
        }
      }
      cells.push_back(cell);
      rows.push_back(cells);
    }
    return rows;
  };
  if (sibling("idv_bench_dce", quick, "dce.csv")) {
    rep.md << "\n## Breast DCE-MRI: motion correction on and off\n\nThe analysis of `idv dce` on "
              "the breast phantom ("
           << (a.quick ? "128 x 128 x 32" : "256 x 256 x 64")
           << " x 6, noise, partial volume, motion; `dce.csv`), "
              "against its truth:\n\n| seed | motion correction | s | peak MB | residual (voxels) "
              "| kinetics right | volume error % | distance error mm | tumour voxels typed right % "
              "|\n|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& c : readCsv(dir / "dce.csv")) {
      if (c.size() < 10 || c[0] == "seed") {
        continue;
      }
      rep.md << "| " << c[0] << " | " << c[1] << " | " << std::stod(c[2]) / 1000.0 << " | "
             << std::lround(std::stod(c[3])) << " | " << c[4] << " | " << c[5] << "/" << c[6]
             << " | " << c[7] << " | " << c[8] << " | " << c[9] << " |\n";
    }
  }
  const bool xvfb = std::system("command -v xvfb-run > /dev/null 2>&1") == 0;
  if (fs::exists(self / "idv_bench_render") && xvfb) {
    const fs::path csv = dir / "peer-render-vs-vtk.csv";
    if (run("xvfb-run -a -s '-screen 0 1024x768x24' \"" + (self / "idv_bench_render").string() +
                "\" " + quick + " --csv \"" + csv.string() + "\"",
            "peer-render-vs-vtk.log")) {
      for (const auto& r : readCsv(csv)) {
        if (r.size() >= 5 && r[1] == "vtkFixedPointVolumeRayCastMapper") {
          peerRows.push_back({"VTK " + r[1], r[0], r[2], r[3], r[4]});
        }
      }
    }
  } else {
    rep.md << "\n(VTK peer skipped: idv_bench_render not built or xvfb-run missing)\n";
  }
  memory.emplace_back("VTK peer (child process)", bench::peakRssMb());
  if (fs::exists(self / "idv_bench_detection")) {
    // One scan in --quick (256x256x100), two otherwise (512x512x198), seeds not used to fit.
    const int scans = a.quick ? 1 : 2;
    std::string files;
    bool ok = true;
    for (int n = 1; n <= scans && ok; ++n) {
      const std::string seed = std::to_string(200 + n);
      const fs::path ct = dir / ("peer-thorax-" + seed);
      ok = run("\"" + (self / "idv").string() + "\" phantom thorax --seed " + seed +
                   (a.quick ? " --size 256x256x100 --spacing 1.36,1.36,4.0"
                            : " --size 512x512x198 --spacing 0.68,0.68,2.0") +
                   " --effects noise,pve --out \"" + ct.string() + "\"",
               "peer-phantom.log");
      for (const char* method : {"ours", "itk"}) {
        const fs::path out = dir / ("peer-" + std::string(method) + "-" + seed + ".json");
        ok = ok && run("\"" + (self / "idv_bench_detection").string() + "\" run --method " +
                           method + " --ct \"" + (ct / "CT").string() + "\" --truth \"" +
                           (ct / "truth.json").string() + "\" --out \"" + out.string() + "\"",
                       std::string("peer-detection-") + method + ".log");
        files += " \"" + out.string() + "\"";
      }
      fs::remove_all(ct, ec);
    }
    const fs::path csv = dir / "peer-detection-vs-itk.csv";
    if (ok && run("\"" + (self / "idv_bench_detection").string() + "\" summarise --out \"" +
                      csv.string() + "\"" + files,
                  "peer-detection-summary.log")) {
      const auto stages = readCsv(dir / "peer-detection-vs-itk-stages.csv");
      if (stages.size() > 1) {
        rep.md << "\n## Detection stages (ours): time and peak resident memory\n\n| stage | ms | "
                  "peak MB |\n|---|---:|---:|\n";
        for (std::size_t i = 1; i < stages.size(); ++i) {
          if (stages[i].size() >= 3) {
            rep.md << "| " << stages[i][0] << " | " << stages[i][1] << " | " << stages[i][2]
                   << " |\n";
          }
        }
      }
      for (const auto& r : readCsv(csv)) {
        if (r.size() >= 10 && r[1] == "itk") {
          peerRows.push_back(
              {"ITK Hessian objectness", "detection, " + r[2] + " scan(s)", r[3], r[4], r[5]});
          rep.md << "\nDetection against ITK (" << r[2] << " scan(s)): peak memory " << r[6]
                 << " MB (ours) against " << r[7] << " MB (ITK); sensitivity at <= 2 FP/scan "
                 << r[8] << " against " << r[9] << ".\n";
        }
      }
    }
  }
  rep.md << "\n## Peers (same input and settings, same run)\n\n| peer | case | ours ms | peer ms | "
            "ratio |\n|---|---|---:|---:|---:|\n";
  {
    std::ofstream csv(dir / "peers.csv");
    csv << "peer,case,ours_ms,peer_ms,ratio\n";
    for (const auto& r : peerRows) {
      rep.md << "| " << r[0] << " | " << r[1] << " | " << r[2] << " | " << r[3] << " | " << r[4]
             << " |\n";
      csv << '"' << r[0] << "\",\"" << r[1] << "\"," << r[2] << ',' << r[3] << ',' << r[4] << '\n';
    }
  }
  if (fs::exists(self / "idv_micro_bench")) {
    const fs::path csv = dir / "micro.csv";
    if (run("\"" + (self / "idv_micro_bench").string() + "\" --benchmark_format=csv" +
                (a.quick ? " --benchmark_min_time=0.05" : "") + " --benchmark_out_format=csv" +
                " --benchmark_out=\"" + csv.string() + "\"",
            "micro.log")) {
      rep.md << "\n## Micro-benchmarks (Google Benchmark, `micro.csv`)\n\n| benchmark | time | "
                "unit |\n|---|---:|---|\n";
      for (const auto& r : readCsv(csv)) {
        if (r.size() >= 5 && r[0] != "name" && !r[0].empty() &&
            r[0].find(' ') == std::string::npos) {
          rep.md << "| " << r[0] << " | " << r[2] << " | " << r[4] << " |\n";
        }
      }
    }
  }

  rep.md << "\n## Peak memory (process high-water mark after each stage)\n\n| stage | MB "
            "|\n|---|---:|\n";
  for (const auto& [stage, mb] : memory) {
    char row[96];
    std::snprintf(row, sizeof row, "| %s | %.0f |\n", stage.c_str(), mb);
    rep.md << row;
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rep.md << "\nTotal " << std::lround(total) << " s.\n";
  std::ofstream(dir / "report.md") << rep.md.str();
  std::cout << rep.md.str() << "\nwrote " << (dir / "report.md").string() << "\n";
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench",
                                     "Measure what accuracy costs in time: effects, sampling, "
                                     "preview, scaling (CSV, report.md, plots)");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_flag("--quick", args->quick, "A small phantom and image, fewer frames (a few minutes)");
  cmd->add_option("--real-ct", args->real_ct,
                  "Also render every mode over an orbit of this chest CT (DICOM folder, e.g. "
                  "../shared/data/lidc-idri-0001) with its detected findings as focus");
  cmd->callback([args] { runBench(*args); });
}

}  // namespace idv::cli
