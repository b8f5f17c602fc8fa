// Google Benchmark micro-benchmarks of the inner loops: trilinear interpolation (int16 and
// float), front-to-back compositing, the cut-out's nearest-seed distance transform, the 3x3
// eigen-solver, and one Hessian scale (native and fast path).
//   build/release/bin/idv_micro_bench [--benchmark_format=csv]
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "../../importance/src/VolumeView.h"
#include "idv/detection/HessianScaleSpace.h"
#include "idv/detection/SymmetricEigen.h"
#include "idv/importance/Compositing.h"
#include "idv/importance/CutoutBuffer.h"

namespace {

using namespace idv;

template <typename T>
void BM_Trilinear(benchmark::State& state) {
  const std::int64_t n = 128;
  std::vector<T> data(static_cast<std::size_t>(n * n * n));
  std::mt19937 rng(1);
  for (auto& v : data) {
    v = static_cast<T>(rng() % 2000);
  }
  importance::detail::VolumeView view;
  if constexpr (std::is_same_v<T, std::int16_t>) {
    view.i16 = data.data();
  } else {
    view.f32 = data.data();
  }
  view.nx = view.ny = view.nz = n;
  std::vector<float> pos(3 * 4096);
  std::uniform_real_distribution<float> u(0.0f, static_cast<float>(n - 2));
  for (auto& p : pos) {
    p = u(rng);
  }
  float sum = 0.0f;
  for (auto _ : state) {
    for (std::size_t i = 0; i < pos.size(); i += 3) {
      sum += view.sample(pos[i], pos[i + 1], pos[i + 2]);
    }
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations() * 4096);
}
BENCHMARK(BM_Trilinear<std::int16_t>);
BENCHMARK(BM_Trilinear<float>);

void BM_CompositeBehind(benchmark::State& state) {
  std::vector<importance::Rgba> samples(4096);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const float a = 0.001f * static_cast<float>(i % 50);
    samples[i] = {0.5f * a, 0.4f * a, 0.3f * a, a};
  }
  for (auto _ : state) {
    importance::Rgba acc{};
    for (const auto& s : samples) {
      importance::compositeBehind(acc, s);
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * 4096);
}
BENCHMARK(BM_CompositeBehind);

void BM_NearestSeedTransform(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0));
  std::vector<bool> seed(static_cast<std::size_t>(w) * static_cast<std::size_t>(w), false);
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      const int dx = x - w / 2;
      const int dy = y - w / 3;
      seed[static_cast<std::size_t>(x + w * y)] = dx * dx + dy * dy < (w / 10) * (w / 10);
    }
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(importance::nearestSeed(w, w, seed));
  }
  state.SetItemsProcessed(state.iterations() * w * w);
}
BENCHMARK(BM_NearestSeedTransform)->Arg(256)->Arg(512)->Arg(1024);

void BM_EigenSolver(benchmark::State& state) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<detection::SymMat3> m(1024);
  for (auto& x : m) {
    x = {u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
  }
  for (auto _ : state) {
    for (const auto& x : m) {
      benchmark::DoNotOptimize(detection::eigenvaluesByMagnitude(x));
    }
  }
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BM_EigenSolver);

void BM_HessianScale(benchmark::State& state) {
  const double sigma = static_cast<double>(state.range(0)) / 10.0;
  const double minLevel = static_cast<double>(state.range(1)) / 10.0;
  const Geometry g({160, 160, 64}, {0.7, 0.7, 2.0}, {0.0, 0.0, 0.0});
  FloatVolume hu(g, -850.0F);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 20.0f);
  for (auto& v : hu.voxels()) {
    v += noise(rng);
  }
  const Volume<std::uint8_t> mask(g, 1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(detection::blobResponse(hu, mask, sigma, minLevel));
  }
  state.SetItemsProcessed(state.iterations() * g.voxelCount());
}
// sigma (mm x 10), working resolution (voxels per sigma x 10; 0 = native)
BENCHMARK(BM_HessianScale)
    ->Args({10, 0})
    ->Args({30, 0})
    ->Args({30, 15})
    ->Args({87, 0})
    ->Args({87, 15})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
