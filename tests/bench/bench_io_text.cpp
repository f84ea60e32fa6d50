// Read and write speed of the text mesh formats (SU2, Gmsh MSH 4.1): SU2's 10k-triangle NACA0012
// mesh, and a 10^6-triangle grid. Run: build/tests/bench_io_text (not part of ctest).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "hymesh/io.hpp"
#include "hymesh/mesh_families.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  static const fs::path dir = [] {
    std::random_device rd;
    fs::path d = fs::temp_directory_path() / ("hymesh_bench_io_" + std::to_string(rd()));
    fs::create_directories(d);
    return d;
  }();
  return dir / name;
}

const hymesh::MeshData& naca() {
  static const hymesh::MeshData d = hymesh::read_su2(fs::path(__FILE__).parent_path().parent_path() / "data" / "mesh_NACA0012_inv.su2");
  return d;
}

// 1000 x 500 jittered quads split into 10^6 triangles.
const hymesh::MeshData& million() {
  static const hymesh::MeshData d = [] {
    hymesh::MeshData m;
    m.mesh = hymesh::perturbed_grid(1000, 500, {{0, 0}, {2, 1}}, 0.2, 7, false, "wall");
    return hymesh::triangulate_cells(m);
  }();
  return d;
}

template <class Write, class Read>
void round_trip(benchmark::State& state, const hymesh::MeshData& d, const std::string& name, Write write,
                Read read, bool reading) {
  const fs::path p = scratch(name);
  write(p, d);
  for (auto _ : state) {
    if (reading) benchmark::DoNotOptimize(read(p));
    else write(p, d);
  }
  state.counters["cells"] = d.mesh.num_cells();
  state.counters["MB"] = static_cast<double>(fs::file_size(p)) / 1e6;
}

void BM_su2_read_naca(benchmark::State& s) { round_trip(s, naca(), "naca.su2", hymesh::write_su2, hymesh::read_su2, true); }
void BM_su2_write_naca(benchmark::State& s) { round_trip(s, naca(), "naca.su2", hymesh::write_su2, hymesh::read_su2, false); }
void BM_gmsh_read_naca(benchmark::State& s) { round_trip(s, naca(), "naca.msh", hymesh::write_gmsh, hymesh::read_gmsh, true); }
void BM_gmsh_write_naca(benchmark::State& s) { round_trip(s, naca(), "naca.msh", hymesh::write_gmsh, hymesh::read_gmsh, false); }
void BM_su2_read_1M(benchmark::State& s) { round_trip(s, million(), "m.su2", hymesh::write_su2, hymesh::read_su2, true); }
void BM_su2_write_1M(benchmark::State& s) { round_trip(s, million(), "m.su2", hymesh::write_su2, hymesh::read_su2, false); }
void BM_gmsh_read_1M(benchmark::State& s) { round_trip(s, million(), "m.msh", hymesh::write_gmsh, hymesh::read_gmsh, true); }
void BM_gmsh_write_1M(benchmark::State& s) { round_trip(s, million(), "m.msh", hymesh::write_gmsh, hymesh::read_gmsh, false); }

BENCHMARK(BM_su2_read_naca)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_su2_write_naca)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gmsh_read_naca)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_gmsh_write_naca)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_su2_read_1M)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_su2_write_1M)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_gmsh_read_1M)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_gmsh_write_1M)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  std::error_code ec;
  fs::remove_all(scratch("x").parent_path(), ec);
  return 0;
}
