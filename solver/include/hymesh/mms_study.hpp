#pragma once
// One manufactured-solution run on one mesh, and the order-of-accuracy bookkeeping across a
// sequence of meshes.
//
// run_mms_on_mesh: the exact state is imposed on every boundary face (a dirichlet condition with
// the exact state at each face midpoint, for every marker of the mesh), the cell integrals of the
// exact source enter the residual, the steady problem is solved implicitly from the exact cell
// averages until the residual is `residual_drop_orders` below that of the uniform state of the
// constants phi0 (so the stopping level is that of a cold start), and the discretization error
// (numerical cell values minus exact cell averages) is measured in L1, L2 and Linf for every
// conserved variable.
#include <string>
#include <vector>

#include "hymesh/mesh.hpp"
#include "hymesh/mms.hpp"
#include "hymesh/residual.hpp"

namespace hymesh {

struct MmsRunOptions {
  Discretization disc;                 // order, flux, limiter
  double residual_drop_orders = 10.0;  // orders of magnitude the residual must fall
  int max_iterations = 300;            // implicit iterations
  int quadrature_degree = 5;           // source integrals and exact cell averages
};

struct MmsMeshResult {
  Index cells = 0;
  Index points = 0;
  Index faces = 0;
  double h = 0.0;  // sqrt(area / cells)
  ErrorNorms error;
  double cpu_seconds = 0.0;  // CPU time of the solve alone (all threads): no mesh, geometry or
                             // source set-up
  double wall_seconds = 0.0;
  int iterations = 0;
  double residual_reference = 0.0;  // of the uniform state: what residual_drop_orders refers to
  double residual_initial = 0.0;
  double residual_final = 0.0;
  bool converged = false;
  bool diverged = false;           // the solve hit a non-physical state: no error norms
  std::string message;             // the solver's reason for stopping
  std::vector<double> cell_error;  // numerical - exact cell average, 4 per cell (for pictures)
};

// InputError for an empty mesh or invalid connectivity (from build_fv_geometry). A solve that
// diverges returns with `diverged` set and the solver's message (and no error norms).
MmsMeshResult run_mms_on_mesh(const Mesh& mesh, const ManufacturedSolution& mms,
                              const MmsRunOptions& options);

// Observed orders of one norm between successive meshes: entry i compares meshes i and i + 1.
// which: 0 L1, 1 L2, 2 Linf; variable: 0..3 (rho, rho u, rho v, rho E).
std::vector<double> observed_orders(const std::vector<MmsMeshResult>& runs, int which,
                                    int variable);

}  // namespace hymesh
