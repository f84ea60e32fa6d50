// Carving and stitching at growing sizes: a uniform voxel background of n x n cells around a
// circle front with about as many nodes as the voxel front (run: build-*/tests/bench_stitch).
#include <benchmark/benchmark.h>

#include "../mesher/stitch_fixture.hpp"
#include "hymesh/carve.hpp"
#include "hymesh/stitch.hpp"

namespace {

struct Input {
  hymesh::Mesh background;
  std::vector<std::vector<hymesh::Vec2>> front;
};

const Input& input(int n) {
  static std::map<int, Input> cache;
  auto [it, inserted] = cache.try_emplace(n);
  if (inserted) {
    it->second.background = hymesh::test::voxel_mesh(
        hymesh::test::quadtree_leaves(-2.0, 2.0, n, [](const hymesh::test::Leaf&, int) { return false; }));
    const int nodes = static_cast<int>(2.0 * 3.14159 * 0.8 / (4.0 / n));
    it->second.front = {hymesh::test::circle_cw({0.01, -0.02}, 0.8, nodes)};
  }
  return it->second;
}

void BM_Carve(benchmark::State& state) {
  const Input& in = input(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(hymesh::carve_background(in.background, in.front));
  state.counters["cells"] = in.background.num_cells();
}

void BM_Stitch(benchmark::State& state) {
  const Input& in = input(static_cast<int>(state.range(0)));
  const auto carved = hymesh::carve_background(in.background, in.front);
  hymesh::GapBuilder gap;
  gap.add(carved.kept, carved.fronts);
  gap.add(in.front);
  const bool steiner = state.range(1) != 0;
  hymesh::StitchResult r;
  for (auto _ : state) r = gap.stitch({.steiner = steiner});
  state.counters["triangles"] = r.mesh.num_cells();
  state.counters["min_angle"] = r.min_angle_deg;
}

}  // namespace

BENCHMARK(BM_Carve)->Arg(128)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stitch)->ArgsProduct({{128, 512, 1024}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
