// Spatial index speed: the bounding-box trees (BoxTree, SegmentTree) built over n short random
// segments and queried once per item, and the split-tree checker's metric conformity (a BoxTree
// over the sources) on the naca0012 case with its spacings divided by 4.
//
//   build-*/tests/bench_spatial_index --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "hymesh/box_tree.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/segment_tree.hpp"
#include "hymesh/split_tree.hpp"

using namespace hymesh;

namespace {

// n segments of length about the mean spacing of n points in the unit square, seeded.
std::vector<Segment> random_segments(int n) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double len = 1.0 / std::sqrt(static_cast<double>(n));
  std::vector<Segment> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const Vec2 a{u(rng), u(rng)};
    const double t = 2.0 * M_PI * u(rng);
    out.push_back({a, a + len * Vec2{std::cos(t), std::sin(t)}});
  }
  return out;
}

void BM_SegmentTree(benchmark::State& state) {
  const std::vector<Segment> segs = random_segments(static_cast<int>(state.range(0)));
  std::size_t found = 0;
  for (auto _ : state) {
    const SegmentTree tree(segs);
    for (const Segment& s : segs)
      tree.visit_near(s, [&](Index) {
        ++found;
        return true;
      });
  }
  benchmark::DoNotOptimize(found);
}

void BM_BoxTree(benchmark::State& state) {
  const std::vector<Segment> segs = random_segments(static_cast<int>(state.range(0)));
  std::vector<Box> boxes;
  for (const Segment& s : segs) boxes.push_back(box_of(s));
  std::size_t found = 0;
  for (auto _ : state) {
    const BoxTree tree(boxes);
    for (const Box& b : boxes) tree.query(b, [&](Index) { ++found; });
  }
  benchmark::DoNotOptimize(found);
}

void BM_MetricConformityNaca0012(benchmark::State& state) {
  const auto file = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() /
                    "cases" / "naca0012" / "case.toml";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError(("no case file " + file.string()).c_str());
    return;
  }
  const Case c = read_case(file);
  const Geometry g = build_geometry(c);
  const Box root = background_root_box(g, c.mesh.root_margin);
  constexpr double f = 4.0;
  std::vector<MetricSource> sources = case_sources(c, g);
  for (MetricSource& s : sources) {
    s.m.a *= f * f;
    s.m.b *= f * f;
    s.m.c *= f * f;
  }
  SplitTreeOptions o = c.mesh.tree;
  o.min_spacing /= f;
  const SplitTree tree = build_split_tree(root, sources, o);
  for (auto _ : state) benchmark::DoNotOptimize(check_metric_conformity(tree, sources, o).size());
}

}  // namespace

BENCHMARK(BM_SegmentTree)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoxTree)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MetricConformityNaca0012)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
