#include "hymesh/cycle_solve.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "hymesh/residual.hpp"

namespace hymesh {

namespace {

// The drag's adjoint on the solution and its solve's figures, into the outcome.
void solve_drag_adjoint(const EulerProblem& problem, std::span<const Conserved> state,
                        const FlowConfig& flow, int cycle, CycleSolution& s) {
  const auto dcd = force_coefficient_gradient(problem, state, drag_direction(problem.reference),
                                              flow.reference);
  AdjointResult adj = solve_adjoint(problem, state, dcd);
  SolveOutcome& o = s.outcome;
  o.adjoint_s = adj.time_s;
  o.adjoint_drop_orders = adj.drop_orders;
  o.adjoint_converged = adj.converged;
  o.adjoint_iterations = adj.linear_iterations;
  for (const Conserved& psi : adj.psi)
    for (double v : psi)
      if (!std::isfinite(v))
        throw std::runtime_error(fmt::format("cycle {}: the drag adjoint's solve diverged ({} "
                                             "GMRES iterations)", cycle, adj.linear_iterations));
  if (!adj.converged)
    s.note = fmt::format("cycle {}: the drag adjoint reached {:.1f} orders ({} GMRES iterations); its "
                         "metric uses it as it is", cycle, adj.drop_orders, adj.linear_iterations);
  o.adjoint = std::move(adj.psi);
}

}  // namespace

CycleSolution solve_cycle(const FlowConfig& flow, const Mesh& mesh, std::vector<Conserved>& state,
                          MetricGoal goal, int cycle) {
  CycleSolution s;
  s.geometry = build_fv_geometry(mesh);
  const EulerProblem problem = make_problem(flow, s.geometry);
  SolverOptions so = flow.solver;
  if (state.empty()) {
    state.assign(s.geometry.num_cells(), to_conserved(problem.reference));
  } else {
    so.first_order_start = false;
    const std::vector<Conserved> cold(s.geometry.num_cells(), to_conserved(problem.reference));
    const double r_cold = residual_norm(s.geometry, compute_residual(problem, cold));
    const double r_start = residual_norm(s.geometry, compute_residual(problem, state));
    if (r_cold > 0.0 && r_start > 0.0) {
      s.transfer_orders = std::log10(r_cold / r_start);
      // At least one order of drop, so that a lucky start is still iterated.
      so.residual_drop_orders = std::max(1.0, so.residual_drop_orders - s.transfer_orders);
    }
  }
  s.solve = solve_steady(problem, so, state);
  if (s.solve.diverged) return s;
  SolveOutcome& o = s.outcome;
  o.cl = s.solve.forces.cl;
  o.cd = s.solve.forces.cd;
  o.cm = s.solve.forces.cm;
  o.iterations = s.solve.iterations;
  o.converged = s.solve.converged;
  o.residual_drop_orders = s.solve.drop_orders + s.transfer_orders;
  if (goal == MetricGoal::drag) solve_drag_adjoint(problem, state, flow, cycle, s);
  return s;
}

}  // namespace hymesh
