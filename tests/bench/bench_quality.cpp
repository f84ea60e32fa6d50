// Cost of the per-stage checks on meshes of 10^5 to 10^6 cells: quality metrics, the validity
// checker, the crossing-edge count, and PNG pictures (whole mesh and a zoomed, culled window).
//   build-*/tests/bench_quality --benchmark_filter=...
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "hymesh/plot.hpp"
#include "hymesh/quality.hpp"
#include "hymesh/validity.hpp"

namespace {

using namespace hymesh;

// n x n quads on the unit square, graded toward y = 0 (first height 1e-5, like a viscous stack),
// interior nodes jittered by 20% of the local size.
Mesh graded_grid(int n) {
  Mesh m;
  std::vector<double> ys{0.0};
  double h = 1e-5;
  const double ratio = std::pow(1.0 / 1e-5, 1.0 / n) * 1.0;
  for (int j = 0; j < n; ++j) {
    ys.push_back(ys.back() + h);
    h *= ratio;
  }
  for (double& y : ys) y /= ys.back();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Vec2 p{double(i) / n, ys[j]};
      if (i > 0 && i < n && j > 0 && j < n) {
        p.x += u(rng) / n;
        p.y += u(rng) * std::min(ys[j] - ys[j - 1], ys[j + 1] - ys[j]);
      }
      m.add_point(p);
    }
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)},
                 j < n / 4 ? Region::viscous : Region::background);
  mark_open_edges(m, "wall");
  return m;
}

const Mesh& mesh_of(int n) {
  static std::vector<std::pair<int, Mesh>> cache;
  for (const auto& [k, m] : cache)
    if (k == n) return m;
  cache.emplace_back(n, graded_grid(n));
  return cache.back().second;
}

void BM_ComputeQuality(benchmark::State& state) {
  const Mesh& m = mesh_of(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(compute_quality(m));
  state.SetItemsProcessed(state.iterations() * m.num_cells());
}
BENCHMARK(BM_ComputeQuality)->Arg(316)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_SummarizeQuality(benchmark::State& state) {
  const Mesh& m = mesh_of(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(summarize_quality(m));
  state.SetItemsProcessed(state.iterations() * m.num_cells());
}
BENCHMARK(BM_SummarizeQuality)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_CheckMesh(benchmark::State& state) {
  const Mesh& m = mesh_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const auto r = check_mesh(m);
    if (!r.ok()) state.SkipWithError("mesh not valid");
  }
  state.SetItemsProcessed(state.iterations() * m.num_cells());
}
BENCHMARK(BM_CheckMesh)->Arg(316)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_CountCrossingEdges(benchmark::State& state) {
  const Mesh& m = mesh_of(static_cast<int>(state.range(0)));
  for (auto _ : state)
    if (count_crossing_edges(m) != 0) state.SkipWithError("crossings in a valid mesh");
  state.SetItemsProcessed(state.iterations() * m.num_cells());
}
BENCHMARK(BM_CountCrossingEdges)->Arg(316)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_PlotWhole(benchmark::State& state) {
  const Mesh& m = mesh_of(static_cast<int>(state.range(0)));
  const auto out = std::filesystem::temp_directory_path() / "hymesh_bench_plot_whole.png";
  PlotOptions opt;
  opt.width = 1600;
  opt.edges = state.range(1) != 0;
  for (auto _ : state) write_mesh_png(out, m, opt);
  std::filesystem::remove(out);
  state.SetItemsProcessed(state.iterations() * m.num_cells());
}
BENCHMARK(BM_PlotWhole)->Args({1000, 1})->Args({1000, 0})->Unit(benchmark::kMillisecond);

void BM_PlotZoom(benchmark::State& state) {
  const Mesh& m = mesh_of(static_cast<int>(state.range(0)));
  const auto out = std::filesystem::temp_directory_path() / "hymesh_bench_plot_zoom.png";
  PlotOptions opt;
  opt.width = 1600;
  opt.window = PlotWindow{0.45, 0.55, 0.0, 0.05};
  for (auto _ : state) write_mesh_png(out, m, opt);
  std::filesystem::remove(out);
  state.SetItemsProcessed(state.iterations() * m.num_cells());
}
BENCHMARK(BM_PlotZoom)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
