#include "idv/importance/BestView.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "idv/core/Errors.h"
#include "idv/importance/Renderer.h"

namespace idv::importance {

std::vector<Vec3> sphereDirections26() {
  std::vector<Vec3> d;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x != 0 || y != 0 || z != 0) {
          d.push_back(normalized(
              Vec3{static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)}));
        }
      }
    }
  }
  return d;
}

Vec3 focusCentre(const Scene& scene) {
  const Geometry& g = scene.geometry();
  const Vec3 mid = g.indexToLps(Vec3{0.5 * static_cast<double>(g.size().x - 1),
                                     0.5 * static_cast<double>(g.size().y - 1),
                                     0.5 * static_cast<double>(g.size().z - 1)});
  Vec3 sum{0, 0, 0};
  int n = 0;
  for (const int f : scene.focusObjects()) {
    const ObjectSource& s = scene.objects[static_cast<std::size_t>(f)].source;
    std::optional<Vec3> c;
    if (s.kind == ObjectSource::Kind::Label && scene.labels) {
      if (s.label != 0) {
        c = scene.labels->centroidLps(s.label);
      } else {
        Vec3 acc{0, 0, 0};
        int k = 0;
        for (const LabelInfo& l : scene.labels->labels()) {
          if (const auto cl = scene.labels->centroidLps(l.id)) {
            acc = acc + *cl;
            ++k;
          }
        }
        if (k > 0) {
          c = (1.0 / k) * acc;
        }
      }
    } else if (s.kind == ObjectSource::Kind::Sphere) {
      c = s.a;
    } else if (s.kind == ObjectSource::Kind::Box || s.kind == ObjectSource::Kind::Cylinder) {
      c = 0.5 * (s.a + s.b);
    }
    sum = sum + c.value_or(mid);
    ++n;
  }
  return n > 0 ? (1.0 / n) * sum : mid;
}

namespace {

Camera cameraFrom(const Camera& base, const Vec3& target, const Vec3& dir) {
  Camera c = base;
  const double dist = norm(base.position - base.focal_point);
  c.focal_point = target;
  c.position = target + dist * dir;
  // Looking along the body axis the usual up (superior) is the view direction: use anterior.
  c.view_up = std::abs(dir[2]) > 0.99 ? Vec3{0.0, -1.0, 0.0} : Vec3{0.0, 0.0, 1.0};
  return c;
}

/// 8 directions at `angle` rad around d.
std::vector<Vec3> ring(const Vec3& d, double angle) {
  const Vec3 a = std::abs(d[2]) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
  const Vec3 u = normalized(cross(d, a));
  const Vec3 v = cross(d, u);
  std::vector<Vec3> out;
  for (int k = 0; k < 8; ++k) {
    const double phi = k * std::numbers::pi / 4.0;
    out.push_back(normalized(std::cos(angle) * d +
                             std::sin(angle) * (std::cos(phi) * u + std::sin(phi) * v)));
  }
  return out;
}

}  // namespace

BestViewResult bestView(Scene scene, const Vec3& target, const BestViewOptions& o) {
  const std::vector<int> focus = scene.focusObjects();
  if (focus.empty()) {
    throw InputError("best view: the scene has no focus object");
  }
  const Camera base = scene.camera;
  scene.effects.visibility = true;
  scene.effects.halo = false;
  Renderer renderer(scene);
  BestViewResult result;
  RenderOptions ro;
  ro.threads = o.threads;
  ro.jitter = false;
  const auto evaluate = [&](const Vec3& dir) {
    Camera c = cameraFrom(base, target, dir);
    const double aspect = static_cast<double>(base.width) / std::max(1, base.height);
    c.height = o.size;
    c.width = std::max(1, static_cast<int>(std::lround(o.size * aspect)));
    RenderStats st;
    renderer.render(&c, &st, ro);
    ViewScore s;
    s.direction = dir;
    double total = 0.0;
    int seen = 0;
    for (std::size_t i = 0; i < st.objects.size(); ++i) {
      total += st.objects[i].visibility;
      seen += st.objects[i].visibility > 0.0 ? 1 : 0;
      if (std::find(focus.begin(), focus.end(), static_cast<int>(i)) != focus.end()) {
        s.focus_visibility += st.objects[i].visibility;
      }
    }
    double h = 0.0;
    for (const auto& ov : st.objects) {
      if (ov.visibility > 0.0 && total > 0.0) {
        const double p = ov.visibility / total;
        h -= p * std::log(p);
      }
    }
    s.entropy = seen > 1 ? h / std::log(static_cast<double>(seen)) : 0.0;
    result.scored.push_back(s);
  };
  const auto rescore = [&]() {
    double vmax = 0.0;
    for (const ViewScore& s : result.scored) {
      vmax = std::max(vmax, s.focus_visibility);
    }
    for (ViewScore& s : result.scored) {
      s.score = 0.7 * (vmax > 0.0 ? s.focus_visibility / vmax : 0.0) + 0.3 * s.entropy;
    }
    return *std::max_element(
        result.scored.begin(), result.scored.end(),
        [](const ViewScore& a, const ViewScore& b) { return a.score < b.score; });
  };
  for (const Vec3& d : sphereDirections26()) {
    evaluate(d);
  }
  ViewScore best = rescore();
  double angle = 15.0 * std::numbers::pi / 180.0;
  for (int r = 0; r < o.refinements; ++r, angle *= 0.5) {
    for (const Vec3& d : ring(best.direction, angle)) {
      evaluate(d);
    }
    best = rescore();
  }
  result.best = best;
  result.camera = cameraFrom(base, target, best.direction);
  return result;
}

}  // namespace idv::importance
