// Spatial index speed: the bounding-box trees (BoxTree, SegmentTree) built over n short random
// segments and queried once per item, against Boost.Geometry's R-tree (quadratic and R* splits,
// bulk-loaded by its packing constructor) doing the same build and queries; and the split-tree
// checker's metric conformity (a BoxTree over the sources) on the naca0012 case with its
// spacings divided by 4. The figures: tests/bench/baselines/spatial_index.json.
//
//   build-*/tests/bench_spatial_index --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/function_output_iterator.hpp>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "hymesh/box_tree.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/segment_tree.hpp"
#include "hymesh/split_tree.hpp"
#include "naca0012_tree_input.hpp"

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

namespace bg = boost::geometry;
using BgPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using BgValue = std::pair<BgBox, Index>;

template <class Parameters>
void BM_BoostRtree(benchmark::State& state) {
  const std::vector<Segment> segs = random_segments(static_cast<int>(state.range(0)));
  std::vector<BgValue> values;
  for (const Segment& s : segs) {
    const Box b = box_of(s);
    values.emplace_back(BgBox(BgPoint(b.lo.x, b.lo.y), BgPoint(b.hi.x, b.hi.y)), static_cast<Index>(values.size()));
  }
  std::size_t found = 0;
  for (auto _ : state) {
    const bg::index::rtree<BgValue, Parameters> tree(values.begin(), values.end());
    for (const BgValue& v : values)
      tree.query(bg::index::intersects(v.first), boost::make_function_output_iterator([&](const BgValue&) { ++found; }));
  }
  benchmark::DoNotOptimize(found);
}

void BM_MetricConformityNaca0012(benchmark::State& state) {
  const auto in = bench::naca0012_tree_input(4.0);
  if (!in) {
    state.SkipWithError(("no case file " + bench::naca0012_case_file().string()).c_str());
    return;
  }
  const SplitTree tree = build_split_tree(in->root, in->sources, in->options);
  for (auto _ : state) benchmark::DoNotOptimize(check_metric_conformity(tree, in->sources, in->options).size());
}

}  // namespace

BENCHMARK(BM_SegmentTree)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoxTree)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_BoostRtree, boost::geometry::index::quadratic<16>)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_BoostRtree, boost::geometry::index::rstar<16>)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MetricConformityNaca0012)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
