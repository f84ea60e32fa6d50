// Solution transfer between the graded hybrid meshes of the adaptation loop (run:
// build-*/tests/bench_solution_transfer). The meshes are NACA 0012 hybrid meshes of the uniform
// family (adapt/uniform_refinement.hpp): level 1 (~20k cells), 2 (~78k) and 4 (~300k), cells
// from 1e-5 to 10 chords in a 200-chord domain, the grading that defeats a uniform bucket grid
// (28 s for a 60k-cell transfer). Target: well under 1 s at 1e5 cells. The figures:
// tests/bench/baselines/solution_transfer.json.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "hymesh/case_file.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/solution_transfer.hpp"
#include "hymesh/uniform_refinement.hpp"

namespace {

namespace fs = std::filesystem;

const hymesh::Mesh& level_mesh(int m) {
  static std::map<int, hymesh::Mesh> cache;
  static hymesh::Mesh base;
  auto [it, inserted] = cache.try_emplace(m);
  if (inserted) {
    const fs::path case_dir = fs::path(__FILE__).parent_path() / "../../cases/naca0012";
    const hymesh::Case c = hymesh::read_case(case_dir);
    if (base.num_cells() == 0) base = hymesh::run_pipeline(c).mesh;
    hymesh::PipelineOptions po;
    po.extra_sources = hymesh::scaled_mesh_sources(base, 1.0 / m);
    it->second = hymesh::run_pipeline(hymesh::uniformly_refined_case(c, m), hymesh::Stage::full, po).mesh;
  }
  return it->second;
}

std::vector<double> smooth_field(const hymesh::Mesh& m) {
  std::vector<double> v(static_cast<std::size_t>(m.num_cells()) * 4);
  for (hymesh::Index c = 0; c < m.num_cells(); ++c) {
    const hymesh::Vec2 x = hymesh::cell_centroid(m, c);
    for (int q = 0; q < 4; ++q) v[4 * c + q] = 1.0 + 0.1 * q + 0.01 * x.x - 0.02 * x.y;
  }
  return v;
}

// The loop's transfer: limited gradients on the source, locator, reconstruction at every
// target centroid (4 components, the Euler state).
void BM_Transfer(benchmark::State& state) {
  const hymesh::Mesh& source = level_mesh(static_cast<int>(state.range(0)));
  const hymesh::Mesh& target = level_mesh(static_cast<int>(state.range(1)));
  const auto values = smooth_field(source);
  hymesh::TransferStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(hymesh::transfer_cell_field(source, values, 4, target, &stats));
  state.counters["source_cells"] = source.num_cells();
  state.counters["target_cells"] = target.num_cells();
  state.counters["nearest"] = stats.nearest;
}
BENCHMARK(BM_Transfer)->Args({1, 2})->Args({2, 4})->Unit(benchmark::kMillisecond);

// Point location alone: build the locator on the source and locate every target centroid.
void BM_Locate(benchmark::State& state) {
  const hymesh::Mesh& source = level_mesh(static_cast<int>(state.range(0)));
  const hymesh::Mesh& target = level_mesh(static_cast<int>(state.range(1)));
  std::vector<hymesh::Vec2> points(static_cast<std::size_t>(target.num_cells()));
  for (hymesh::Index c = 0; c < target.num_cells(); ++c) points[c] = hymesh::cell_centroid(target, c);
  for (auto _ : state) {
    const hymesh::CellLocator locator(source);
    hymesh::Index found = 0;
    for (const hymesh::Vec2& p : points) found += locator.locate(p) != hymesh::kNoCell;
    benchmark::DoNotOptimize(found);
  }
  state.counters["queries"] = static_cast<double>(points.size());
}
BENCHMARK(BM_Locate)->Args({1, 2})->Args({2, 4})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
