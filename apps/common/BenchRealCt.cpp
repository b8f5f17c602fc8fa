#include "BenchRealCt.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "BenchSupport.h"
#include "SceneResolver.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"

namespace idv::cli {

namespace fs = std::filesystem;
using importance::Compositing;
using importance::Scene;

namespace {

struct Mode {
  std::string name;
  std::function<void(Scene&)> set;
  /// Set: a change of the scene in the workstation -- a renderer of this setting draws the
  /// first view, and the mode's renderer takes over its gradient bricks (reuseGradients).
  std::function<void(Scene&)> switched_from;
};

}  // namespace

std::vector<RealCtRow> benchRealCt(const fs::path& ct, int views, const fs::path& dir,
                                   std::ostream& md) {
  // The workstation's scene for a detected chest CT, with this series as its volume.
  std::ifstream in(resourceDir() / "scenes" / "thorax-detected.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["volumes"] = nlohmann::json::array({{{"dicom", fs::absolute(ct).string()}}});
  j["effects"]["halo"] = false;
  const auto t0 = std::chrono::steady_clock::now();
  const Scene base = resolveScene(importance::parseScene(j.dump(), ct.string(), resourceDir()),
                                  fs::absolute(ct).parent_path());
  const double loadS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto conicalWithHalo = [](Scene& s) {
    s.compositing = Compositing::MImPConical;
    s.effects.halo = true;
  };
  const std::vector<Mode> modes = {
      {"plain DVR", [](Scene& s) { s.compositing = Compositing::None; }, {}},
      {"MImP cylindrical", [](Scene& s) { s.compositing = Compositing::MImPCylindrical; }, {}},
      {"MImP conical", [](Scene& s) { s.compositing = Compositing::MImPConical; }, {}},
      {"AImC image-space", [](Scene& s) { s.compositing = Compositing::AImCImage; }, {}},
      {"AImC object-space", [](Scene& s) { s.compositing = Compositing::AImCObject; }, {}},
      {"local VPImC", [](Scene& s) { s.compositing = Compositing::VPImCLocal; }, {}},
      {"MImP conical + halo", conicalWithHalo, {}},
      {"MImP conical, halo turned off", [](Scene& s) { s.compositing = Compositing::MImPConical; },
       conicalWithHalo},
  };
  std::vector<RealCtRow> rows;
  for (const Mode& m : modes) {
    Scene s = base;
    m.set(s);
    importance::Renderer r(std::move(s));
    if (m.switched_from) {
      Scene before = base;
      m.switched_from(before);
      importance::Renderer previous(std::move(before));
      (void)previous.render();  // the first view, in the setting the reader changes
      r.reuseGradients(previous);
    }
    RealCtRow row;
    row.name = m.name;
    std::vector<double> steady;
    std::vector<double> samples;
    std::vector<double> cut;
    for (int v = 0; v < views; ++v) {
      const importance::Camera cam = r.scene().camera.orbited(2.0 * std::numbers::pi * v / views);
      importance::RenderStats st;
      const auto f0 = std::chrono::steady_clock::now();
      (void)r.render(&cam, &st);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count();
      if (v == 0) {
        row.first_ms = ms;
      } else {
        steady.push_back(ms);
        samples.push_back(static_cast<double>(st.samples));
        cut.push_back(static_cast<double>(st.samples_cut));
      }
    }
    row.steady_ms = bench::median(steady);
    row.samples = bench::median(samples);
    row.samples_cut = bench::median(cut);
    rows.push_back(row);
    std::printf("real CT, %-22s first %7.1f ms, steady %6.1f ms, %.2f M samples (%.2f M cut)\n",
                m.name.c_str(), row.first_ms, row.steady_ms, row.samples / 1e6,
                row.samples_cut / 1e6);
  }
  const RealCtRow& plain = rows.front();
  std::ofstream csv(dir / "real-ct.csv");
  csv << "mode,first_ms,steady_ms,steady_over_plain,first_over_steady,samples,samples_cut,"
         "samples_over_plain\n";
  md << "\n## Real CT: " << ct.filename().string() << "\n\nThe series with its "
     << base.objects.size() << " scene objects (detected findings as focus in two context "
     << "bands, lung transfer function, shaded), " << base.camera.width << "x" << base.camera.height
     << ", " << base.sample_distance_mm << " mm steps; each mode a fresh "
     << "renderer over " << views << " orbit views: first = prepare + the first view, steady = "
     << "median of the other " << views - 1 << " (new views, not a repeated one); in the last "
     << "row the first view was drawn with the halo before it was turned off, and the new "
     << "scene's renderer took over the gradient bricks (as the workstation does). Loading and "
     << "detection took " << std::lround(loadS) << " s (not in the frames).\n\n"
     << "| mode | first ms | steady ms | x plain (steady) | first / steady | samples (M) | cut "
        "(M) | samples x plain |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const RealCtRow& r : rows) {
    csv << '"' << r.name << "\"," << r.first_ms << ',' << r.steady_ms << ','
        << r.steady_ms / plain.steady_ms << ',' << r.first_ms / r.steady_ms << ',' << r.samples
        << ',' << r.samples_cut << ',' << r.samples / plain.samples << '\n';
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %.0f | %.1f | %.2f | %.1f | %.2f | %.2f | %.2f |\n",
                  r.name.c_str(), r.first_ms, r.steady_ms, r.steady_ms / plain.steady_ms,
                  r.first_ms / r.steady_ms, r.samples / 1e6, r.samples_cut / 1e6,
                  r.samples / plain.samples);
    md << line;
  }
  return rows;
}

}  // namespace idv::cli
