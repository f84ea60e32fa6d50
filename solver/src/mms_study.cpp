#include "hymesh/mms_study.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "hymesh/error.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh {

MmsMeshResult run_mms_on_mesh(const Mesh& mesh, const ManufacturedSolution& mms,
                              const MmsRunOptions& options) {
  if (mesh.num_cells() == 0) throw InputError("mms", "the mesh has no cells");
  if (mms.gamma() != kGamma) {
    throw InputError("mms",
                     fmt::format("the solver's gas has gamma = {}, the manufactured solution "
                                 "gamma = {}",
                                 kGamma, mms.gamma()));
  }
  MmsMeshResult r;
  r.cells = mesh.num_cells();
  r.points = mesh.num_points();
  r.h = mesh_size(mesh);

  const FvGeometry geo = build_fv_geometry(mesh);
  r.faces = geo.num_faces();

  EulerProblem problem;
  problem.geometry = &geo;
  problem.disc = options.disc;
  const auto& rows = mms.rows();
  problem.reference = {rows[0].phi0, rows[1].phi0, rows[2].phi0, rows[3].phi0};
  BoundaryCondition exact;
  exact.kind = BcKind::dirichlet;
  exact.face_state.assign(static_cast<std::size_t>(geo.num_faces()), Conserved{});
  for (Index f = geo.faces.num_interior; f < geo.num_faces(); ++f) {
    exact.face_state[f] = mms.conserved(geo.face_center[f]);
  }
  // The exact state on every marker: the study has no other kind of boundary.
  problem.boundary.assign(geo.markers.size(), exact);
  problem.cell_source = mms_source_integrals(mesh, mms, options.quadrature_degree);

  // Start from the exact cell averages: robust on coarse irregular meshes, where a start from a
  // uniform state can pass through negative pressures. The stopping level is set relative to the
  // residual of the uniform state of the constants phi0, so "drop by N orders" means the same
  // absolute convergence as a run from a cold start, not N orders below the (small) residual of
  // the exact averages.
  const std::vector<double> exact_avg =
      mms_exact_cell_averages(mesh, mms, options.quadrature_degree);
  std::vector<Conserved> U(static_cast<std::size_t>(geo.num_cells()));
  for (std::size_t c = 0; c < U.size(); ++c) {
    for (std::size_t k = 0; k < 4; ++k) U[c][k] = exact_avg[4 * c + k];
  }
  const std::vector<Conserved> cold(U.size(), to_conserved(problem.reference));
  const double cold_residual = residual_norm(geo, compute_residual(problem, cold));
  const double warm_residual = residual_norm(geo, compute_residual(problem, U));
  r.residual_reference = cold_residual;

  SolverOptions so;
  so.scheme = TimeScheme::newton_krylov;
  so.max_iterations = options.max_iterations;
  so.first_order_start = false;  // the exact averages are the better start
  so.residual_drop_orders =
      std::max(1.0, options.residual_drop_orders - std::log10(cold_residual / warm_residual));
  const std::clock_t cpu0 = std::clock();
  const auto wall0 = std::chrono::steady_clock::now();
  const SolveResult sr = solve_steady(problem, so, U);

  r.cpu_seconds = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.iterations = sr.iterations;
  r.residual_initial = sr.initial_residual;
  r.residual_final = sr.final_residual;
  r.converged = sr.converged;
  r.message = sr.message;
  if (sr.diverged) {
    r.diverged = true;
    return r;
  }

  std::vector<double> numerical(4 * static_cast<std::size_t>(geo.num_cells()));
  for (std::size_t c = 0; c < U.size(); ++c) {
    for (std::size_t k = 0; k < 4; ++k) numerical[4 * c + k] = U[c][k];
  }
  r.error = discretization_error(mesh, numerical, exact_avg);
  r.cell_error.resize(numerical.size());
  for (std::size_t i = 0; i < numerical.size(); ++i) r.cell_error[i] = numerical[i] - exact_avg[i];
  return r;
}

std::vector<double> observed_orders(const std::vector<MmsMeshResult>& runs, int which,
                                    int variable) {
  std::vector<double> orders;
  const auto pick = [&](const MmsMeshResult& m) {
    const ErrorNorms& e = m.error;
    const State4& n = which == 0 ? e.l1 : which == 1 ? e.l2 : e.linf;
    return n[static_cast<std::size_t>(variable)];
  };
  for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
    orders.push_back(observed_order(pick(runs[i]), pick(runs[i + 1]), runs[i].h, runs[i + 1].h));
  }
  return orders;
}

}  // namespace hymesh
