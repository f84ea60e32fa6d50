// Split-tree build speed: trees of about 10^4 to 10^6 leaves refined to the segments of a circle
// and of the naca0012 case (the geometry-driven cases) and to an anisotropic band (the
// spacing-field case), with all constraints. Reports leaves per second (per CPU second of the
// one thread: the machine may be shared), the node pool's bytes, the process's peak RSS, the
// wall time of each pass and the splits each made.
//
//   build-*/tests/bench_split_tree --benchmark_counters_tabular=true --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <filesystem>

#include "hymesh/case_file.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/split_tree.hpp"
#include "naca0012_tree_input.hpp"

using namespace hymesh;

namespace {

std::vector<MetricSource> circle(int n) {
  Geometry g;
  Loop l;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    l.points.push_back({0.5 + 0.3 * std::cos(t), 0.5 + 0.3 * std::sin(t)});
  }
  g.loops.push_back(l);
  return sources_from_geometry(g);
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void report(benchmark::State& state, const SplitTreeStats& st) {
  state.counters["leaves"] = st.leaves;
  state.counters["leaves_per_s"] = benchmark::Counter(static_cast<double>(st.leaves),
                                                      benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pool_MB"] = static_cast<double>(st.memory_bytes) / (1024.0 * 1024.0);
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.counters["metric_s"] = st.metric_seconds;
  state.counters["constraint_s"] = st.constraint_seconds;
  state.counters["metric_splits"] = st.metric_splits;
  state.counters["constraint_splits"] = st.constraint_splits;
}

void BM_CircleSegments(benchmark::State& state) {
  const auto sources = circle(static_cast<int>(state.range(0)));
  SplitTreeStats st;
  for (auto _ : state) {
    SplitTree t = build_split_tree({{0, 0}, {1, 1}}, sources, SplitTreeOptions{}, &st);
    benchmark::DoNotOptimize(t.num_leaves());
  }
  report(state, st);
}

// The naca0012 case's tree input with every spacing divided by the argument
// (naca0012_tree_input.hpp).
void BM_CaseNaca0012(benchmark::State& state) {
  const auto in = bench::naca0012_tree_input(static_cast<double>(state.range(0)));
  if (!in) {
    state.SkipWithError(("no case file " + bench::naca0012_case_file().string()).c_str());
    return;
  }
  SplitTreeStats st;
  for (auto _ : state) {
    SplitTree t = build_split_tree(in->root, in->sources, in->options, &st);
    benchmark::DoNotOptimize(t.num_leaves());
  }
  report(state, st);
}

void BM_AnisotropicBand(benchmark::State& state) {
  // Spacing h across the band y in [0.3, 0.7] and 8h along it.
  const double h = 1.0 / static_cast<double>(state.range(0));
  const std::vector<MetricSource> s{
      source_from_spacing_box({{{0.0, 0.3}, {1.0, 0.7}}, 8 * h, h, 0.0})};
  SplitTreeStats st;
  for (auto _ : state) {
    SplitTree t = build_split_tree({{0, 0}, {1, 1}}, s, SplitTreeOptions{}, &st);
    benchmark::DoNotOptimize(t.num_leaves());
  }
  report(state, st);
}

}  // namespace

BENCHMARK(BM_CircleSegments)->Arg(1000)->Arg(4000)->Arg(16000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CaseNaca0012)->Arg(1)->Arg(4)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnisotropicBand)->Arg(256)->Arg(1024)->Arg(4096)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
