// Viscous layers at 10^5 surface segments, and the layer pictures.
//
//   bench_viscous                      Google Benchmark: extrude_layers on
//                                      - 30P30N with every segment split in 100 (101,000 segments)
//                                      - 400 close rods of 256 segments (102,400 segments)
//   bench_viscous --pictures DIR       PNG pictures of the layers (leading and trailing edges,
//                                      30P30N slat cove, flap gap, main-element cove corner, rods,
//                                      star) into DIR, and the viscous quality table on stdout.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <iostream>

#include "../mesher/viscous_cases.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/quality.hpp"
#include "hymesh/viscous.hpp"

namespace {

const std::filesystem::path kData =
    std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "cases";

// Every segment split into `parts` equal pieces (corners and shape kept exactly).
hymesh::Geometry refined(hymesh::Geometry g, int parts) {
  for (hymesh::Loop& loop : g.loops) {
    if (loop.is_outer) continue;
    std::vector<hymesh::Vec2> pts;
    const std::size_t n = loop.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const hymesh::Vec2 a = loop.points[i], b = loop.points[(i + 1) % n];
      for (int k = 0; k < parts; ++k) pts.push_back(a + (static_cast<double>(k) / parts) * (b - a));
    }
    loop.points = std::move(pts);
    loop.segment_marker.assign(loop.points.size(),
                               loop.segment_marker.empty() ? 0 : loop.segment_marker[0]);
  }
  return g;
}

hymesh::Index segments(const hymesh::Geometry& g) {
  hymesh::Index n = 0;
  for (const auto& l : g.loops)
    if (!l.is_outer) n += static_cast<hymesh::Index>(l.points.size());
  return n;
}

void run(benchmark::State& state, const hymesh::Geometry& g) {
  hymesh::ViscousResult r;
  for (auto _ : state) {
    r = hymesh::extrude_layers(g, {});
    benchmark::DoNotOptimize(r.layers.points.data());
  }
  state.counters["segments"] = segments(g);
  state.counters["cells"] = r.layers.num_cells();
  state.counters["max_layers"] = r.stats.max_layers;
  state.counters["front_rounds"] = r.stats.front_iterations;
  state.counters["segments_per_s"] =
      benchmark::Counter(segments(g), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Viscous30P30NRefined(benchmark::State& state) {
  static const hymesh::Geometry g = refined(viscous_cases::p30p30n(kData, 1e-6), 100);
  run(state, g);
}
BENCHMARK(BM_Viscous30P30NRefined)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_Viscous400Rods(benchmark::State& state) {
  static const hymesh::Geometry g = viscous_cases::rods(20, 20, 0.1, 0.22, 256, 2e-5);
  run(state, g);
}
BENCHMARK(BM_Viscous400Rods)->Unit(benchmark::kMillisecond)->MinTime(2.0);

hymesh::PlotWindow around(hymesh::Vec2 c, double half_width) {
  return {c.x - half_width, c.x + half_width, c.y - 0.75 * half_width, c.y + 0.75 * half_width};
}

void pictures(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  struct View {
    const char* name;
    hymesh::PlotWindow window;
  };
  auto draw = [&](const std::string& label, const hymesh::Geometry& g,
                  const std::vector<View>& views) {
    const hymesh::ViscousResult r = hymesh::extrude_layers(g, {});
    const auto q = hymesh::summarize_quality(r.layers);
    const auto& v = q.region[static_cast<int>(hymesh::Region::viscous)];
    std::cout << fmt::format(
        "{}: {} cells ({} quads, {} triangles), {} points, {} negative, "
        "{} exposed segments, {} reduced by geometry, {} by fronts\n",
        label, v.cells, v.quads, v.triangles, v.points, v.negative_cells, r.exposed.size(),
        r.stats.reduced_by_geometry, r.stats.reduced_by_fronts);
    const auto& names = hymesh::quality_metric_names();
    for (int k = 0; k < hymesh::kNumQualityMetrics; ++k)
      std::cout << fmt::format("  {:16s} min {:12.6g} mean {:12.6g} max {:12.6g}\n", names[k],
                               v[k].min, v[k].mean, v[k].max);
    for (const View& view : views) {
      hymesh::PlotOptions o;
      o.window = view.window;
      o.width = 1200;
      o.title = label + ": " + view.name;
      o.line_width = 0.5;
      const auto path = dir / (label + "_" + view.name + ".png");
      hymesh::write_mesh_png(path, r.layers, o);
      std::cout << "  wrote " << path.string() << "\n";
    }
  };
  draw("naca0012", viscous_cases::naca0012(kData, 5e-5),
       {{"leading_edge", around({0.0, 0.0}, 0.03)}, {"trailing_edge", around({1.0, 0.0}, 0.01)}});
  draw("rae2822", viscous_cases::rae2822(kData, 5e-5),
       {{"leading_edge", around({0.0, 0.0}, 0.03)}, {"trailing_edge", around({1.0, 0.0}, 0.01)}});
  draw("30p30n", viscous_cases::p30p30n(kData, 2e-5),
       {{"overview", around({0.4, -0.05}, 0.7)},
        {"slat_cove", around({-0.035, -0.05}, 0.07)},
        {"slat_trailing_edge", around({0.0188, 0.005}, 0.006)},
        {"slat_cusp", around({-0.026, -0.1086}, 0.006)},
        {"main_cove_corner", around({0.70, 0.025}, 0.02)},
        {"flap_gap", around({0.875, 0.012}, 0.025)},
        {"flap_trailing_edge", around({1.1308, -0.1405}, 0.006)}});
  draw("biplane", viscous_cases::biplane(kData, 5e-5), {{"overview", around({0.5, 0.5}, 0.8)}});
  draw("rods", viscous_cases::rods(3, 4, 0.1, 0.22, 64, 1e-4),
       {{"overview", around({0.4, 0.2}, 0.6)}, {"gap", around({0.22, 0.0}, 0.08)}});
  draw("star", viscous_cases::star(6, 0.45, 24, 2e-4),
       {{"overview", around({0.0, 0.0}, 1.2)}, {"tip", around({1.0, 0.0}, 0.1)}});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--pictures") == 0) {
    try {
      pictures(argv[2]);
    } catch (const std::exception& e) {
      std::cerr << "bench_viscous: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
