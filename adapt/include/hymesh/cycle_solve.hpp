#pragma once
// The solve stage of an adaptation cycle: the steady flow from the transferred state (or the
// free stream) and, for the drag goal, the drag's adjoint on the solution.
//
// The solver stops after a residual drop relative to its first iteration, and a transferred
// state starts far below a free-stream start. A cycle therefore asks for the drop that reaches
// the same absolute residual as a cold start on the same mesh would (the flow's tolerance below
// the free-stream residual), so that every cycle is converged to the same level.
#include <string>
#include <vector>

#include "hymesh/adapt_loop.hpp"
#include "hymesh/adjoint.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh {

struct CycleSolution {
  SolveResult solve;
  FvGeometry geometry;  // what it was solved on (its markers name the wall Cp's faces)
  // How many orders below a free-stream start the transferred state began (0 for a cold start).
  double transfer_orders = 0.0;
  // What the loop records: forces, iterations, drop including the transfer's, and with
  // MetricGoal::drag the adjoint (one per cell; else empty) and how its solve went.
  SolveOutcome outcome;
  // Said to the user: a drag adjoint that did not converge is used as it is.
  std::string note;
};

// `state`: the transferred solution, or empty (the free stream); the solution on return. A
// solve that diverges returns with solve.diverged set (its outcome empty); an adjoint that
// diverges is a std::runtime_error.
CycleSolution solve_cycle(const FlowConfig& flow, const Mesh& mesh, std::vector<Conserved>& state,
                          MetricGoal goal, int cycle);

}  // namespace hymesh
