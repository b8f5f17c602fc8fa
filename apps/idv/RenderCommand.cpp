#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>

#include "Commands.h"
#include "SceneResolver.h"
#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"
#include "idv/importance/Renderer.h"

namespace idv::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct RenderArgs {
  std::string scene;
  std::string out;
  std::string stats;
  int orbit = 0;
  int width = 0;
  int height = 0;
};

json statsJson(const importance::RenderStats& s) {
  json plan = json::array();
  for (const auto& p : s.plan) {
    plan.push_back({{"pass", p.pass}, {"ms", p.ms}});
  }
  return {{"plan", plan},
          {"samples", s.samples},
          {"rays", s.rays},
          {"rays_terminated_early", s.rays_terminated_early},
          {"bricks_skipped", s.bricks_skipped},
          {"gradient_evaluations", s.gradient_evaluations},
          {"samples_cut", s.samples_cut},
          {"segments", s.segments}};
}

fs::path frameName(const fs::path& out, int frame, int frames) {
  if (frames <= 1) {
    return out;
  }
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "-%03d", frame);
  return out.parent_path() / (out.stem().string() + suffix + out.extension().string());
}

void runRender(const RenderArgs& a) {
  const fs::path scenePath(a.scene);
  importance::SceneFile file = importance::readSceneFile(scenePath, resourceDir());
  if (a.width > 0) {
    file.scene.camera.width = a.width;
  }
  if (a.height > 0) {
    file.scene.camera.height = a.height;
  }
  importance::Scene scene = resolveScene(std::move(file), scenePath.parent_path());
  importance::Renderer renderer(std::move(scene));
  const int frames = std::max(1, a.orbit);
  json statsOut = json::array();
  for (int f = 0; f < frames; ++f) {
    importance::Camera cam = renderer.scene().camera;
    if (frames > 1) {
      const double angle = 2.0 * std::numbers::pi * f / frames;
      const Vec3 up = normalized(cam.view_up);
      const Vec3 v = cam.position - cam.focal_point;
      const Vec3 rotated = std::cos(angle) * v + std::sin(angle) * cross(up, v) +
                           (dot(up, v) * (1 - std::cos(angle))) * up;
      cam.position = cam.focal_point + rotated;
    }
    importance::RenderStats stats;
    const importance::RgbaImage image = renderer.render(&cam, &stats);
    const fs::path out = frameName(a.out, f, frames);
    importance::writePng(image, out, renderer.scene().background);
    json s = statsJson(stats);
    s["image"] = out.string();
    statsOut.push_back(s);
    double total = 0.0;
    for (const auto& p : stats.plan) {
      total += p.ms;
    }
    std::cout << "wrote " << out.string() << " (" << image.width << "x" << image.height << ", "
              << total << " ms: ";
    for (std::size_t i = 0; i < stats.plan.size(); ++i) {
      std::cout << (i ? ", " : "") << stats.plan[i].pass << " " << std::lround(stats.plan[i].ms);
    }
    std::cout << ")\n";
  }
  if (!a.stats.empty()) {
    StagedPath staged(a.stats);
    std::ofstream(staged.temp()) << (frames == 1 ? statsOut[0] : json{{"frames", statsOut}}).dump(2)
                                 << "\n";
    staged.commit();
  }
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a scene file (importance-driven volume rendering) to PNG");
  cmd->add_option("scene", args->scene, "Scene JSON (see docs/scene-format.md)")->required();
  cmd->add_option("--out", args->out, "Output PNG (with --orbit: name-000.png, ...)")->required();
  cmd->add_option("--stats", args->stats,
                  "Write the render plan with pass times and counters as JSON");
  cmd->add_option("--orbit", args->orbit, "Render N views around the camera's up axis");
  cmd->add_option("--width", args->width, "Override the image width");
  cmd->add_option("--height", args->height, "Override the image height");
  cmd->callback([args] { runRender(*args); });
}

}  // namespace idv::cli
