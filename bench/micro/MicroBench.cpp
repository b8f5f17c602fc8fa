// Google Benchmark micro-benchmarks of the inner loops: trilinear interpolation (int16 and
// float), front-to-back compositing, the cut-out's nearest-seed distance transform, the 3x3
// eigen-solver, one Hessian scale (native and fast path), and a slice viewer's frame: a
// 512x512 axial or coronal reslice, plain or as a 10 mm slab, scrolled a slice per frame.
//   build/release/bin/idv_micro_bench [--benchmark_format=csv]
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "../../importance/src/VolumeView.h"
#include "idv/detection/HessianScaleSpace.h"
#include "idv/detection/SymmetricEigen.h"
#include "idv/importance/Compositing.h"
#include "idv/importance/CutoutBuffer.h"
#include "idv/views/SliceCursor.h"
#include "idv/views/SliceImage.h"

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

// A thin-slice chest CT's grid (512 x 512 x 261 at 0.68 x 0.68 x 1.25 mm, as LIDC-IDRI-0002);
// args: plane (0 axial, 1 coronal, 2 sagittal), slab thickness (mm), mode (0 MIP, 1 mean). Each
// frame scrolls one slice, as a reader paging through does, so no frame repeats the last.
void BM_SliceSlab(benchmark::State& state) {
  static const CtVolume ct = [] {
    CtVolume v(Geometry({512, 512, 261}, {0.68, 0.68, 1.25}, {-174.0, -174.0, -330.0}));
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> hu(-1000, 400);
    for (auto& x : v.voxels()) {
      x = static_cast<std::int16_t>(hu(rng));
    }
    return v;
  }();
  const auto plane = state.range(0) == 0   ? views::SliceOrientation::Axial
                     : state.range(0) == 1 ? views::SliceOrientation::Coronal
                                           : views::SliceOrientation::Sagittal;
  const views::Slab slab{static_cast<double>(state.range(1)),
                         state.range(2) == 0 ? views::SlabMode::Mip : views::SlabMode::Mean};
  views::SliceCursor cursor(ct.geometry());
  const Vec3 start = cursor.position();
  int step = 0;
  for (auto _ : state) {
    const Vec3 move = plane == views::SliceOrientation::Axial     ? Vec3{0.0, 0.0, 1.25}
                      : plane == views::SliceOrientation::Coronal ? Vec3{0.0, 0.68, 0.0}
                                                                  : Vec3{0.68, 0.0, 0.0};
    cursor.setPosition(start + static_cast<double>(step++ % 40 - 20) * move);
    const views::SliceFrame f = cursor.frame(plane, 0.68);
    benchmark::DoNotOptimize(views::resliceValues(ct, f, -1024.0F, slab));
  }
  // A label, not a counter: the CSV reporter wants every counter in every benchmark.
  state.SetLabel(
      std::to_string(views::slabSamples(ct.geometry(), cursor.frame(plane, 0.68), slab)) +
      " samples");
}
BENCHMARK(BM_SliceSlab)
    ->ArgNames({"plane", "slab_mm", "mean"})
    ->Args({0, 0, 0})
    ->Args({0, 10, 0})
    ->Args({0, 10, 1})
    ->Args({1, 0, 0})
    ->Args({1, 10, 0})
    ->Args({2, 0, 0})
    ->Args({2, 10, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
