#include "idv/importance/VisibilityBalance.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace idv::importance {
namespace {

struct Measured {
  std::vector<double> v;  ///< visibility per object (normalised when asked)
  std::vector<std::int64_t> area;
};

/// Visibilities; normalised by each object's own projected area (seen alone), which does not
/// change as the others become more or less transparent.
Measured measure(Renderer& r, const Camera* camera, const RenderOptions& opt,
                 const std::vector<std::int64_t>* aloneArea) {
  RenderStats st;
  r.render(camera, &st, opt);
  Measured m;
  for (std::size_t o = 0; o < st.objects.size(); ++o) {
    const ObjectVisibility& ov = st.objects[o];
    const std::int64_t a = aloneArea != nullptr ? (*aloneArea)[o] : 0;
    m.v.push_back(aloneArea != nullptr ? (a > 0 ? ov.visibility / static_cast<double>(a) : 0.0)
                                       : ov.visibility);
    m.area.push_back(ov.projected_area);
  }
  return m;
}

double residualOf(const Measured& m, const std::vector<double>& target,
                  const std::vector<bool>& active, std::vector<double>& shares) {
  double sum = 0.0;
  for (std::size_t o = 0; o < m.v.size(); ++o) {
    sum += active[o] ? m.v[o] : 0.0;
  }
  shares.assign(m.v.size(), 0.0);
  double res = 0.0;
  for (std::size_t o = 0; o < m.v.size(); ++o) {
    if (!active[o]) {
      continue;
    }
    shares[o] = sum > 0.0 ? m.v[o] / sum : 0.0;
    res = std::max(res, std::abs(shares[o] - target[o]));
  }
  return res;
}

}  // namespace

BalanceReport balanceVisibility(Renderer& renderer, const Camera* camera, int threads,
                                const BalanceReport* previous) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scene& scene = renderer.scene();
  const Effects& e = scene.effects;
  const std::size_t n = scene.objects.size();
  const bool warm = previous != nullptr && previous->scales.size() == n &&
                    previous->targets.size() == n && !previous->stop_reason.empty();
  BalanceReport rep;
  rep.epsilon = e.vpimc_epsilon;
  rep.scales.assign(n, 1.0);
  for (std::size_t o = 0; o < n; ++o) {
    rep.scales[o] = std::max(warm ? previous->scales[o] : scene.objects[o].opacity_scale, 1e-3);
  }
  renderer.setOpacityScales(rep.scales);
  RenderOptions opt;
  opt.threads = threads;
  opt.downsample = e.vpimc_downsample;
  opt.jitter = false;  // the same samples every iteration: the balance sees only the scales
  const auto finish = [&](const std::string& reason) {
    rep.stop_reason = reason;
    rep.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return rep;
  };

  double importanceSum = 0.0;
  for (const SceneObject& o : scene.objects) {
    importanceSum += o.importance;
  }
  if (!(importanceSum > 0.0)) {
    rep.targets.assign(n, 0.0);
    rep.shares.assign(n, 0.0);
    return finish("all importances are zero: no target distribution");
  }

  // Each object alone: its projected area without occluders. None means it cannot be seen at
  // all (off screen, no samples): unreachable, whatever the others do. An object hidden behind
  // others does have an area here, and the balance thins its occluders. A warm start takes the
  // reachable objects of the last balance (the areas only when visibility is normalised).
  std::vector<std::int64_t> alone(n, 0);
  for (std::size_t o = 0; o < n && warm && !e.vpimc_normalised; ++o) {
    alone[o] = previous->targets[o] > 0.0 ? 1 : 0;
  }
  for (std::size_t o = 0; o < n && !(warm && !e.vpimc_normalised); ++o) {
    std::vector<double> only(n, 0.0);
    only[o] = rep.scales[o];
    renderer.setOpacityScales(only);
    alone[o] = measure(renderer, camera, opt, nullptr).area[o];
  }
  renderer.setOpacityScales(rep.scales);
  const std::vector<std::int64_t>* norm = e.vpimc_normalised ? &alone : nullptr;
  Measured m = measure(renderer, camera, opt, norm);
  ++rep.iterations;
  std::vector<bool> active(n, true);
  double activeImportance = 0.0;
  for (std::size_t o = 0; o < n; ++o) {
    if (alone[o] == 0) {
      active[o] = false;
      rep.unreachable.push_back(scene.objects[o].name);
    } else {
      activeImportance += scene.objects[o].importance;
    }
  }
  rep.targets.assign(n, 0.0);
  for (std::size_t o = 0; o < n; ++o) {
    rep.targets[o] =
        active[o] && activeImportance > 0.0 ? scene.objects[o].importance / activeImportance : 0.0;
  }
  if (!(activeImportance > 0.0)) {
    rep.residual = residualOf(m, rep.targets, active, rep.shares);
    return finish("no visible object carries importance");
  }
  rep.residual = residualOf(m, rep.targets, active, rep.shares);
  // Multiplicative updates towards the target shares, damped; an object hidden behind others
  // (share 0) is raised by the largest step. Returns whether the shares hold.
  const auto sumOf = [&](const Measured& mm) {
    double sum = 0.0;
    for (std::size_t o = 0; o < n; ++o) {
      sum += active[o] ? mm.v[o] : 0.0;
    }
    return sum;
  };
  // Returns 0 when the shares hold, 1 at the iteration budget, 2 when the residual stopped
  // improving for 8 renders (the target is out of reach of the opacity scales).
  const auto balance = [&](std::vector<double>& scales, Measured& mm, std::vector<double>& shares,
                           double& residual, int budget) {
    double best = residual;
    int sinceBest = 0;
    for (int it = 0; residual > rep.epsilon; ++it) {
      if (it >= budget) {
        return 1;
      }
      if (sinceBest >= 8) {
        return 2;
      }
      for (std::size_t o = 0; o < n; ++o) {
        if (!active[o]) {
          continue;
        }
        const double ratio = shares[o] > 0.0 ? rep.targets[o] / shares[o] : 4.0;
        const double step = std::pow(std::clamp(ratio, 0.25, 4.0), 0.8);
        scales[o] = std::clamp(scales[o] * step, 1e-4, 1e4);
      }
      renderer.setOpacityScales(scales);
      mm = measure(renderer, camera, opt, norm);
      ++rep.iterations;
      residual = residualOf(mm, rep.targets, active, shares);
      if (residual < best - 1e-4) {
        best = residual;
        sinceBest = 0;
      } else {
        ++sinceBest;
      }
    }
    return 0;
  };
  const int held = balance(rep.scales, m, rep.shares, rep.residual, e.vpimc_max_iterations - 1);
  rep.absolute_sum_balanced = rep.absolute_sum = sumOf(m);
  if (warm) {
    rep.warm_start = true;
    if (held == 0) {
      // The scale level of the last balance is kept: no scale-up.
      rep.converged = true;
      return finish("converged");
    }
    if (!previous->converged) {
      // Out of reach before as well: a cold start would end the same way.
      return finish(held == 1 ? "iteration cap"
                              : "no progress: the target shares are out of reach of the "
                                "opacity scales");
    }
    // The shares moved out of reach of the last scales: a cold start, its renders counted too.
    BalanceReport cold = balanceVisibility(renderer, camera, threads, nullptr);
    cold.iterations += rep.iterations;
    cold.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return cold;
  }
  if (held == 1) {
    return finish("iteration cap");
  }
  if (held == 2) {
    return finish("no progress: the target shares are out of reach of the opacity scales");
  }
  rep.converged = true;
  // Scale-up: all scales by 1.5, re-balanced; kept while the shares hold again and the total
  // visibility grows (thesis: among the balanced settings, prefer a denser one).
  for (int k = 0; k < 8; ++k) {
    std::vector<double> up = rep.scales;
    for (double& x : up) {
      x = std::min(x * 1.5, 1e4);
    }
    renderer.setOpacityScales(up);
    Measured mu = measure(renderer, camera, opt, norm);
    ++rep.iterations;
    std::vector<double> shares;
    double res = residualOf(mu, rep.targets, active, shares);
    const bool ok = balance(up, mu, shares, res, 10) == 0;
    const double su = sumOf(mu);
    if (std::getenv("IDV_VPIMC_DEBUG") != nullptr) {
      std::fprintf(stderr,
                   "scale-up %d: ok %d residual %.4f sum %.1f (was %.1f) scales %.3f %.3f %.3f\n",
                   k, ok ? 1 : 0, res, su, rep.absolute_sum, up[0], up.size() > 1 ? up[1] : 0.0,
                   up.size() > 2 ? up[2] : 0.0);
    }
    if (!ok || su <= rep.absolute_sum * (1.0 + 1e-3)) {
      renderer.setOpacityScales(rep.scales);
      break;
    }
    rep.scales = up;
    rep.shares = shares;
    rep.residual = res;
    rep.absolute_sum = su;
    ++rep.scale_up_steps;
  }
  return finish("converged");
}

}  // namespace idv::importance
