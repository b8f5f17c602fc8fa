// What visibility costs in time: the visibility pass on top of plain DVR, local VPImC against
// image-space AImC, and global VPImC against its epsilon (iterations, time, residual), on the
// thorax phantom with its nodules as focus. Medians of interleaved frames; ratios in one run.
//   idv_bench_vpimc [--quick] --out results.csv
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "BenchScenes.h"
#include "BenchSupport.h"
#include "idv/core/MemoryPolicy.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"
#include "idv/importance/VisibilityBalance.h"

namespace {

using namespace idv;
using namespace idv::importance;

double frameMs(Renderer& r) {
  const auto t0 = std::chrono::steady_clock::now();
  r.render();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  const auto [quick, out] = bench::parseQuickOut(argc, argv, "results-vpimc.csv");
  const Scene base = bench::thoraxNodulesScene(quick, 512, IDV_RESOURCES_DIR);
  std::ofstream csv(out);
  csv << "case,peer,ours_ms,peer_ms,ratio,epsilon,iterations,residual,converged\n";

  // Interleaved pairs: each frame of one is followed by a frame of the other.
  const auto pair = [&](const char* name, Scene a, Scene b, const char* peer) {
    Renderer ra(std::move(a));
    Renderer rb(std::move(b));
    ra.render();
    rb.render();
    std::vector<double> ta;
    std::vector<double> tb;
    for (int k = 0; k < (quick ? 3 : 7); ++k) {
      ta.push_back(frameMs(ra));
      tb.push_back(frameMs(rb));
    }
    const double ma = bench::median(ta);
    const double mb = bench::median(tb);
    std::printf("%-40s %8.1f ms vs %-22s %8.1f ms  ratio %.2f\n", name, ma, peer, mb, ma / mb);
    csv << '"' << name << "\"," << peer << ',' << ma << ',' << mb << ',' << ma / mb << ",,,,\n";
  };
  Scene dvr = base;
  Scene vis = base;
  vis.effects.visibility = true;
  pair("DVR + visibility pass", vis, dvr, "plain DVR");
  Scene aimc = base;
  aimc.compositing = Compositing::AImCImage;
  Scene local = base;
  local.compositing = Compositing::VPImCLocal;
  pair("local VPImC", local, aimc, "AImC image-space");
  pair("local VPImC ", local, dvr, "plain DVR");

  // Global VPImC against epsilon: accuracy costs iterations.
  for (const double eps : {0.1, 0.05, 0.02, 0.01, 0.005, 0.002}) {
    Scene g = base;
    g.compositing = Compositing::VPImCGlobal;
    g.effects.vpimc_epsilon = eps;
    g.effects.vpimc_max_iterations = 60;
    g.effects.vpimc_normalised = true;  // small nodules, large chest: balance per projected pixel
    Renderer r(std::move(g));
    r.render();  // prepare outside the timing
    const BalanceReport rep = balanceVisibility(r);
    std::printf(
        "global VPImC epsilon %-6g: %3d renders (%d scale-ups), %8.1f ms, residual %.4f, %s\n", eps,
        rep.iterations, rep.scale_up_steps, rep.ms, rep.residual, rep.stop_reason.c_str());
    csv << "\"global VPImC epsilon " << eps << "\",," << rep.ms << ",,," << eps << ','
        << rep.iterations << ',' << rep.residual << ',' << (rep.converged ? 1 : 0) << '\n';
  }
  return 0;
}
