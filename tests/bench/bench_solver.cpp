// Time per cell per iteration of the Euler solver, explicit (one SSP-RK3 iteration = three
// second-order residual evaluations) and implicit (residual + first-order Jacobian + block ILU(0)
// + GMRES), on triangulated O-grids around NACA 0012 at M 0.8 of about 10^4, 10^5 and 10^6 cells.
// The state is a partly converged flow (a few implicit iterations from free stream), not the
// free stream, so the limiter and the linear solver do realistic work.
//
//   build-*/tests/bench_solver --benchmark_filter='Implicit/10' [--benchmark_min_time=...]
//   OMP_NUM_THREADS=1 or 2 selects the thread count (reported as a counter).
//
// Counters: us_per_cell = microseconds per cell per iteration (SU2 8.1: about 1.2 us per
// triangle per single-grid implicit iteration on its 10,216-triangle mesh).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <omp.h>

#include "hymesh/io.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/jacobian.hpp"
#include "hymesh/steady_solver.hpp"

using namespace hymesh;

namespace {

struct Setup {
  FvGeometry geometry;
  EulerProblem problem;
  std::vector<Conserved> state;
};

// An O-grid of about `cells` triangles: n points around, n/2 radially, quads split in two.
std::unique_ptr<Setup> make_setup(long cells) {
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(cells))));
  OgridOptions o;
  o.radial_cells = n / 2;
  o.farfield_radius = 100.0;
  const Mesh quads = ogrid(naca0012_loop(n / 2, true), o);
  MeshData d;
  d.mesh = quads;
  auto s = std::make_unique<Setup>();
  s->geometry = build_fv_geometry(triangulate_cells(d).mesh);
  EulerProblem& p = s->problem;
  p.geometry = &s->geometry;
  p.reference = freestream_state(0.8, 1.25);
  p.boundary.resize(s->geometry.markers.size());
  for (std::size_t m = 0; m < s->geometry.markers.size(); ++m) {
    BoundaryCondition bc;
    bc.kind = s->geometry.markers[m] == "airfoil" ? BcKind::slip_wall : BcKind::farfield;
    bc.state = p.reference;
    p.boundary[m] = bc;
  }
  s->state.assign(s->geometry.num_cells(), to_conserved(p.reference));
  SolverOptions warm;
  warm.max_iterations = 5;
  solve_steady(p, warm, s->state);
  return s;
}

Setup& setup_for(long cells) {
  static std::map<long, std::unique_ptr<Setup>> cache;
  auto& s = cache[cells];
  if (!s) s = make_setup(cells);
  return *s;
}

// One explicit iteration: three residual evaluations (the RK3 stages; the state updates are
// negligible next to them). One implicit iteration: residual, Jacobian, ILU(0), GMRES.
void run(benchmark::State& st, TimeScheme scheme) {
  Setup& s = setup_for(st.range(0));
  const EulerProblem& p = s.problem;
  const Index nc = s.geometry.num_cells();
  ResidualWorkspace ws;
  std::vector<Conserved> R(nc);
  BlockCsr J = cell_graph_pattern(s.geometry);
  BlockIlu0 ilu;
  GmresWorkspace gws;
  GmresOptions go;
  std::vector<double> diag(nc), rhs(4 * static_cast<std::size_t>(nc)), dU(rhs.size());
  int linear = 0;
  for (auto _ : st) {
    if (scheme == TimeScheme::explicit_rk) {
      for (int stage = 0; stage < 3; ++stage) compute_residual(p, s.state, R, ws);
    } else {
      compute_residual(p, s.state, R, ws);
      for (Index c = 0; c < nc; ++c) {
        diag[c] = ws.spectral[c] / 100.0;
        for (int k = 0; k < 4; ++k) rhs[4 * static_cast<std::size_t>(c) + k] = -R[c][k];
      }
      assemble_jacobian(p, s.state, diag, J);
      factorize_ilu0(J, ilu);
      linear += gmres(J, ilu, rhs, dU, go, gws).iterations;
    }
    benchmark::DoNotOptimize(R.data());
  }
  const double cells = static_cast<double>(nc);
  st.counters["cells"] = cells;
  st.counters["threads"] = omp_get_max_threads();
  st.counters["gmres_its"] = benchmark::Counter(linear, benchmark::Counter::kAvgIterations);
  st.counters["us_per_cell"] =
      benchmark::Counter(cells * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_SolverExplicit(benchmark::State& st) { run(st, TimeScheme::explicit_rk); }
void BM_SolverImplicit(benchmark::State& st) { run(st, TimeScheme::implicit_euler); }

}  // namespace

BENCHMARK(BM_SolverExplicit)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SolverImplicit)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
