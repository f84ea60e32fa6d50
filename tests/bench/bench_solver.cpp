// Time per cell per iteration of the Euler solver around NACA 0012 at M 0.8, alpha 1.25 deg:
//
//   Explicit  one SSP-RK3 iteration: three second-order residual evaluations (Venkatakrishnan
//             limiter on) and the three stage updates, at CFL 1.
//   LinearIlu one implicit step's linear algebra: the second-order residual, the first-order
//             Jacobian with the A/dt diagonal (CFL 100), PETSc's block ILU(0) and GMRES(40) to
//             1e-2 (petsc_krylov.hpp); the update itself is left out (the state stays fixed, so
//             every repetition does the same work). The Newton-Krylov solver's own steps apply
//             the matrix-free second-order Jacobian instead of this matrix.
//   LinearMultigrid  the same step preconditioned by the agglomeration multigrid (preconditioner
//             "mg": agglomeration.hpp, V-cycles with ILU(0) smoothing), the hierarchy built
//             once per mesh (outside the timed loop, as the solver builds it once per solve).
//
// Meshes: O-grids of about 10^4, 10^5 and 10^6 triangles (quads split in two, 100 chords) and the
// hybrid mesh (quads in the layers, voxel polygons, stitched triangles) of cases/naca0012 built by
// the mesher pipeline. The state is a partly converged flow (a few implicit iterations from free
// stream), so the limiter and the linear solver do realistic work. Each argument pair is
// (cells, OpenMP threads); the thread count is set inside the benchmark, so one run covers 1 and 2.
//
//   build-*/tests/bench_solver [--benchmark_filter='LinearMultigrid/triangles:1000000'] [--benchmark_min_time=...]
//
// Counters:
//   us_per_cell    wall-clock microseconds per cell per iteration (SU2 8.1: about 1.2 us per
//                  triangle per single-grid implicit iteration on its 10,216-triangle mesh)
//   cpu_us_per_cell  the same in process CPU time (all threads): on a shared, loaded machine the
//                  better estimate of the unloaded single-thread cost
//   gmres_its      GMRES iterations per implicit step
//   us_per_cell_per_gmres_it  GMRES time per cell per Krylov iteration
//   res/jac/ilu/gmres_pct  share of the implicit iteration in each part
//   peak_mb        peak resident memory (VmHWM) during the timed loop: the mesh's finite-volume
//                  geometry and state plus everything the iteration allocates
//   setup_peak_mb  peak resident memory while the mesh was generated and warmed up (includes
//                  the generator's Mesh and a full implicit solver of the warm-up run)
//   bytes_per_cell (peak_mb - resident size before the mesh was built) per cell
// The peaks are measured by resetting the kernel's high-water mark (/proc/self/clear_refs, "5")
// before each phase; where that is refused the counters are the process peak so far.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <malloc.h>
#include <memory>
#include <omp.h>
#include <string>

#include "hymesh/case_file.hpp"
#include "hymesh/io.hpp"
#include "hymesh/jacobian.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/petsc_krylov.hpp"
#include "hymesh/steady_solver.hpp"

using namespace hymesh;

namespace {

// A /proc/self/status field in megabytes ("VmHWM", "VmRSS"), or -1.
double status_mb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
  return -1.0;
}

// Resets VmHWM to the current resident size, after giving freed heap back to the system.
void reset_peak_memory() {
  malloc_trim(0);
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
}

struct Setup {
  long key = 0;  // the benchmark's size argument (0: the hybrid mesh)
  FvGeometry geometry;
  EulerProblem problem;
  std::vector<Conserved> state;
  double base_mb = 0.0;  // resident before the mesh was built (program and libraries)
  double setup_peak_mb = 0.0;
};

Mesh ogrid_triangles(long cells) {
  // n points around, n/2 radially: n^2/2 quads, n^2 triangles.
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(cells))));
  OgridOptions o;
  o.radial_cells = n / 2;
  o.farfield_radius = 100.0;
  MeshData d;
  d.mesh = ogrid(naca0012_loop(n / 2, true), o);
  return triangulate_cells(d).mesh;
}

Mesh hybrid_case_mesh() {
  // This file sits in tests/bench/ of the source tree.
  const auto dir = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "cases" / "naca0012";
  return run_pipeline(read_case(dir)).mesh;
}

std::unique_ptr<Setup> make_setup(long key) {
  reset_peak_memory();
  auto s = std::make_unique<Setup>();
  s->key = key;
  s->base_mb = status_mb("VmRSS");
  s->geometry = build_fv_geometry(key == 0 ? hybrid_case_mesh() : ogrid_triangles(key));
  EulerProblem& p = s->problem;
  p.geometry = &s->geometry;
  p.reference = freestream_state(0.8, 1.25);
  p.boundary.resize(s->geometry.markers.size());
  for (std::size_t m = 0; m < s->geometry.markers.size(); ++m) {
    BoundaryCondition bc;
    const std::string& name = s->geometry.markers[m];
    bc.kind = name == "airfoil" || name == "wall" ? BcKind::slip_wall : BcKind::farfield;
    bc.state = p.reference;
    p.boundary[m] = bc;
  }
  s->state.assign(s->geometry.num_cells(), to_conserved(p.reference));
  SolverOptions warm;
  warm.max_iterations = 5;
  warm.first_order_start = false;  // the benchmark times second-order iterations
  solve_steady(p, warm, s->state);
  s->setup_peak_mb = status_mb("VmHWM");
  return s;
}

// One mesh alive at a time (the benchmarks run size by size), so the memory counters of the
// 10^6-cell runs are not inflated by the smaller meshes.
Setup& setup_for(long key) {
  static std::unique_ptr<Setup> current;
  if (!current || current->key != key) {
    current.reset();
    current = make_setup(key);
  }
  return *current;
}

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// U = a U0 + b (U1 - dt/A R): one SSP-RK stage combination (Shu and Osher 1988).
void rk_stage(const std::vector<double>& dt_over_area, double a, const std::vector<Conserved>& U0, double b,
              const std::vector<Conserved>& U1, const std::vector<Conserved>& R, std::vector<Conserved>& U) {
  const Index nc = static_cast<Index>(U.size());
#pragma omp parallel for schedule(static)
  for (Index c = 0; c < nc; ++c)
    for (int k = 0; k < 4; ++k) U[c][k] = a * U0[c][k] + b * (U1[c][k] - dt_over_area[c] * R[c][k]);
}

// explicit: one SSP-RK3 step; petsc: one implicit step's linear algebra at CFL 100 (first-order
// Jacobian, ILU(0) in RCM order, GMRES(40) to 1e-2) on PETSc (petsc_krylov.hpp). Against the
// hand-written block ILU(0) and GMRES it replaced: tests/bench/baselines/linear_handwritten_vs_petsc.json.
enum class Kind { explicit_rk, ilu, multigrid };

void run(benchmark::State& st, Kind scheme, long key) {
  const int threads = static_cast<int>(st.range(0));
  Setup& s = setup_for(key);
  omp_set_num_threads(threads);
  const EulerProblem& p = s.problem;
  const Index nc = s.geometry.num_cells();
  ResidualWorkspace ws;
  std::vector<Conserved> R(nc);
  JacobianWorkspace jws;
  std::vector<double> diag, rhs, dU, dt_over_area;
  std::vector<Conserved> U, U0, U1;
  // Reset before the solver's own arrays are allocated: they are part of its memory.
  reset_peak_memory();
  std::unique_ptr<KrylovSolver> ksp;
  if (scheme != Kind::explicit_rk) {
    KrylovOptions ko;
    ko.restart = 40;
    ko.max_iterations = 80;
    ko.relative_tolerance = 1e-2;
    ko.ilu_levels = 0;
    ko.preconditioner = scheme == Kind::ilu ? "ilu" : "mg";
    ko.method = scheme == Kind::ilu ? "gmres" : "fgmres";
    ksp = std::make_unique<KrylovSolver>(cell_graph_pattern(s.geometry), ko,
                                         preconditioner_levels(s.geometry, ko.preconditioner));
    diag.resize(nc);
    rhs.resize(4 * static_cast<std::size_t>(nc));
    dU.resize(rhs.size());
  } else {
    U = s.state;
    U0.resize(nc);
    U1.resize(nc);
    dt_over_area.resize(nc);
  }
  long linear = 0;
  double t_res = 0.0, t_jac = 0.0, t_ilu = 0.0, t_gmres = 0.0;
  const auto iterate = [&] {
    if (scheme == Kind::explicit_rk) {
      U0 = U;
      compute_residual(p, U, R, ws);
      for (Index c = 0; c < nc; ++c) dt_over_area[c] = 1.0 / ws.spectral[c];  // CFL 1
      rk_stage(dt_over_area, 0.0, U0, 1.0, U0, R, U);
      compute_residual(p, U, R, ws);
      U1 = U;
      rk_stage(dt_over_area, 0.75, U0, 0.25, U1, R, U);
      compute_residual(p, U, R, ws);
      U1 = U;
      rk_stage(dt_over_area, 1.0 / 3.0, U0, 2.0 / 3.0, U1, R, U);
      benchmark::DoNotOptimize(U.data());
    } else {
      const auto t0 = Clock::now();
      compute_residual(p, s.state, R, ws);
      for (Index c = 0; c < nc; ++c) {
        diag[c] = ws.spectral[c] / 100.0;  // A / dt at CFL 100
        for (int k = 0; k < 4; ++k) rhs[4 * static_cast<std::size_t>(c) + k] = -R[c][k];
      }
      const auto t1 = Clock::now();
      assemble_jacobian(p, s.state, diag, ksp->matrix(), jws);  // PETSc's own values, as the solver does
      const auto t2 = Clock::now();
      ksp->matrix_changed();
      const auto t3 = Clock::now();
      // PETSc factorises inside the solve: the "ilu" share is the coarse levels' sums.
      linear += ksp->solve({}, rhs, dU).iterations;
      const auto t4 = Clock::now();
      t_res += seconds(t0, t1);
      t_jac += seconds(t1, t2);
      t_ilu += seconds(t2, t3);
      t_gmres += seconds(t3, t4);
      benchmark::DoNotOptimize(dU.data());
    }
  };
  // One untimed iteration first: the least-squares stencil, the ILU ordering and the first
  // touch of the Krylov basis are one-time costs of a run, not of an iteration (at 10^6 cells
  // the benchmark times a single iteration, which would otherwise carry them).
  iterate();
  linear = 0;
  t_res = t_jac = t_ilu = t_gmres = 0.0;
  const auto wall0 = Clock::now();
  const std::clock_t cpu0 = std::clock();  // process CPU time: all threads
  for (auto _ : st) iterate();
  const double wall = seconds(wall0, Clock::now());
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double cells = static_cast<double>(nc);
  const double per = 1e6 / (cells * static_cast<double>(st.iterations()));
  const double peak = status_mb("VmHWM");
  st.counters["cells"] = cells;
  st.counters["threads"] = omp_get_max_threads();
  st.counters["us_per_cell"] = wall * per;
  st.counters["cpu_us_per_cell"] = cpu * per;
  st.counters["peak_mb"] = peak;
  st.counters["setup_peak_mb"] = s.setup_peak_mb;
  st.counters["bytes_per_cell"] = (peak - s.base_mb) * 1024.0 * 1024.0 / cells;
  if (scheme != Kind::explicit_rk) {
    const double total = t_res + t_jac + t_ilu + t_gmres;
    st.counters["gmres_its"] = benchmark::Counter(static_cast<double>(linear), benchmark::Counter::kAvgIterations);
    st.counters["us_per_cell_per_gmres_it"] = linear > 0 ? t_gmres * 1e6 / (cells * static_cast<double>(linear)) : 0.0;
    st.counters["res_pct"] = 100.0 * t_res / total;
    st.counters["jac_pct"] = 100.0 * t_jac / total;
    st.counters["ilu_pct"] = 100.0 * t_ilu / total;
    st.counters["gmres_pct"] = 100.0 * t_gmres / total;
  }
  omp_set_num_threads(omp_get_num_procs());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // Size by size, so one mesh is alive at a time (see setup_for). Key 0: the hybrid mesh.
  const auto add = [](const std::string& mesh, long key) {
    for (Kind scheme : {Kind::explicit_rk, Kind::ilu, Kind::multigrid}) {
      const std::string prefix = scheme == Kind::explicit_rk ? "BM_SolverExplicit/"
                                 : scheme == Kind::ilu       ? "BM_LinearIlu/"
                                                             : "BM_LinearMultigrid/";
      const std::string name = prefix + mesh;
      benchmark::RegisterBenchmark(name.c_str(), run, scheme, key)
          ->Arg(1)
          ->Arg(2)
          ->ArgName("threads")
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  };
  add("hybrid_naca0012", 0);
  for (long cells : {10000L, 100000L, 1000000L}) add("triangles:" + std::to_string(cells), cells);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
