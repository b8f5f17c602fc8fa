#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>

#include "Commands.h"
#include "SceneResolver.h"
#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"
#include "idv/importance/BestView.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/VisibilityBalance.h"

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
  bool best_view = false;
  bool visibility = false;
  std::string overlay;
};

/// The focus objects' per-pixel visibility as a grey image (white = fully visible), the
/// other objects' in blue beneath.
importance::RgbaImage visibilityOverlay(const importance::RenderBuffers& b,
                                        const std::vector<int>& focus, int w, int h) {
  importance::RgbaImage img(w, h);
  const auto n = static_cast<std::size_t>(b.objects);
  for (std::size_t p = 0; p < img.pixels.size(); ++p) {
    float f = 0.0f;
    float other = 0.0f;
    for (std::size_t o = 0; o < n; ++o) {
      const float v = b.visibility[p * n + o];
      (std::find(focus.begin(), focus.end(), static_cast<int>(o)) != focus.end() ? f : other) += v;
    }
    f = std::min(f, 1.0f);
    img.pixels[p] = {f, f, std::min(1.0f, f + 0.6f * other), 1.0f};
  }
  return img;
}

json statsJson(const importance::RenderStats& s) {
  json plan = json::array();
  for (const auto& p : s.plan) {
    plan.push_back({{"pass", importance::passName(p.pass)}, {"ms", p.ms}});
  }
  json tiers = json::array();
  for (const importance::CutTier& t : s.cut_tiers) {
    tiers.push_back({{"importance", t.importance}, {"footprint_pixels", t.footprint_pixels}});
  }
  return {{"plan", plan},
          {"cut_tiers", tiers},
          {"samples", s.samples},
          {"rays", s.rays},
          {"rays_terminated_early", s.rays_terminated_early},
          {"bricks_skipped", s.bricks_skipped},
          {"cells_skipped", s.cells_skipped},
          {"gradient_evaluations", s.gradient_evaluations},
          {"gradient_bricks_built", s.gradient_bricks_built},
          {"samples_cut", s.samples_cut},
          {"segments", s.segments},
          {"labels", s.labels}};
}

json objectsJson(const importance::RenderStats& s) {
  json objects = json::array();
  for (const auto& o : s.objects) {
    objects.push_back({{"name", o.name},
                       {"importance", o.importance},
                       {"visibility", o.visibility},
                       {"projected_area", o.projected_area},
                       {"normalised_visibility", o.normalised_visibility}});
  }
  return objects;
}

json balanceJson(const importance::BalanceReport& r, const importance::Scene& scene) {
  json objects = json::array();
  for (std::size_t o = 0; o < r.scales.size(); ++o) {
    objects.push_back({{"name", scene.objects[o].name},
                       {"opacity_scale", r.scales[o]},
                       {"target_share", r.targets.empty() ? 0.0 : r.targets[o]},
                       {"share", r.shares.empty() ? 0.0 : r.shares[o]}});
  }
  return {{"converged", r.converged},
          {"stop_reason", r.stop_reason},
          {"iterations", r.iterations},
          {"scale_up_steps", r.scale_up_steps},
          {"residual", r.residual},
          {"epsilon", r.epsilon},
          {"absolute_sum_balanced", r.absolute_sum_balanced},
          {"absolute_sum", r.absolute_sum},
          {"unreachable", r.unreachable},
          {"warm_start", r.warm_start},
          {"ms", r.ms},
          {"objects", objects}};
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
  if (a.visibility || !a.overlay.empty()) {
    scene.effects.visibility = true;
  }
  json extra = json::object();
  if (a.best_view) {
    const Vec3 target = importance::focusCentre(scene);
    const importance::BestViewResult bv = importance::bestView(scene, target);
    scene.camera = bv.camera;
    extra["best_view"] = {
        {"direction", bv.best.direction}, {"focus_visibility", bv.best.focus_visibility},
        {"entropy", bv.best.entropy},     {"score", bv.best.score},
        {"candidates", bv.scored.size()}, {"target_lps", target}};
    std::cout << "best view: from (" << bv.best.direction[0] << ", " << bv.best.direction[1] << ", "
              << bv.best.direction[2] << ") of " << bv.scored.size() << " candidates, score "
              << bv.best.score << "\n";
  }
  importance::Renderer renderer(std::move(scene));
  const bool global = renderer.scene().compositing == importance::Compositing::VPImCGlobal;
  importance::BalanceReport balance;
  if (global) {
    balance = importance::balanceVisibility(renderer);
    const importance::BalanceReport& r = balance;
    extra["vpimc"] = balanceJson(r, renderer.scene());
    std::cout << "global VPImC: " << r.stop_reason << " after " << r.iterations
              << " renders, residual " << r.residual << " (epsilon " << r.epsilon << ")";
    if (!r.unreachable.empty()) {
      std::cout << "; unreachable:";
      for (const auto& u : r.unreachable) {
        std::cout << " " << u;
      }
    }
    std::cout << "\n";
  }
  const int frames = std::max(1, a.orbit);
  json statsOut = json::array();
  for (int f = 0; f < frames; ++f) {
    const importance::Camera cam =
        renderer.scene().camera.orbited(2.0 * std::numbers::pi * f / frames);
    if (global && f > 0) {
      // Visibility depends on the view: each orbit frame is balanced again, warm-started.
      balance = importance::balanceVisibility(renderer, &cam, 2, &balance);
      extra["vpimc"] = balanceJson(balance, renderer.scene());
      std::cout << "global VPImC, view " << f << ": " << balance.stop_reason << " after "
                << balance.iterations << " renders" << (balance.warm_start ? " (warm)" : "")
                << ", residual " << balance.residual << "\n";
    }
    importance::RenderStats stats;
    importance::RenderBuffers buffers;
    const importance::RgbaImage image = renderer.render(&cam, &stats, {}, &buffers);
    if (!a.overlay.empty() && !buffers.visibility.empty()) {
      const fs::path o = frameName(a.overlay, f, frames);
      importance::writePng(
          visibilityOverlay(buffers, renderer.plan().focus, image.width, image.height), o);
      std::cout << "wrote " << o.string() << " (visibility: focus grey, context blue)\n";
    }
    const fs::path out = frameName(a.out, f, frames);
    importance::writePng(image, out, renderer.scene().background);
    json s = statsJson(stats);
    s["image"] = out.string();
    if (!stats.objects.empty()) {
      s["objects"] = objectsJson(stats);
    }
    if (renderer.plan().has(importance::Pass::VpimcLocal)) {
      s["vpimc_local"] = {{"alpha_avg", stats.local_vpimc.alpha_avg},
                          {"target", stats.local_vpimc.target},
                          {"scale", stats.local_vpimc.scale},
                          {"footprint_pixels", stats.local_vpimc.footprint_pixels}};
    }
    s.update(extra);
    statsOut.push_back(s);
    double total = 0.0;
    for (const auto& p : stats.plan) {
      total += p.ms;
    }
    std::cout << "wrote " << out.string() << " (" << image.width << "x" << image.height << ", "
              << total << " ms: ";
    for (std::size_t i = 0; i < stats.plan.size(); ++i) {
      std::cout << (i ? ", " : "") << importance::passName(stats.plan[i].pass) << " "
                << std::lround(stats.plan[i].ms);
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
  cmd->add_flag(
      "--visibility", args->visibility,
      "Evaluate per-object visibility into the stats (objects: visibility, projected_area, ...)");
  cmd->add_option("--visibility-overlay", args->overlay,
                  "Also write the per-pixel visibility as a PNG (focus grey, context blue); "
                  "implies --visibility");
  cmd->add_flag("--best-view", args->best_view,
                "Move the camera to the best view of the focus (26 directions, refined) first");
  cmd->callback([args] { runRender(*args); });
}

}  // namespace idv::cli
