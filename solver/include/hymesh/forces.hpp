#pragma once
// Aerodynamic coefficients from the wall pressures of a residual evaluation.
//
//   Cp = (p - p_inf) / q_inf,  q_inf = rho_inf |V_inf|^2 / 2
//   force per unit span = sum over wall faces of (p - p_inf) n length  (n out of the fluid
//   cell, i.e. into the body: the fluid pushes along n)
//   CL, CD: the force across and along the free-stream direction / (q_inf chord);
//   CM: nose-up positive moment about moment_center / (q_inf chord^2).
// Only slip_wall markers count (symmetry lines do not).
#include <string>
#include <vector>

#include "hymesh/residual.hpp"

namespace hymesh {

struct ForceReference {
  double chord = 1.0;
  Vec2 moment_center{0.25, 0.0};
};

struct Forces {
  double cl = 0.0, cd = 0.0, cm = 0.0;
  double cx = 0.0, cy = 0.0;  // body axes
};

// q_inf = rho |V|^2 / 2 of the free stream.
double dynamic_pressure(const Primitive& freestream);

// The free stream's direction (drag acts along it, lift along its left normal); +x at rest.
Vec2 drag_direction(const Primitive& freestream);

// From the wall faces of the owned cells (all, on a whole mesh): on one rank's part, its share,
// which the ranks add up (the coefficients are linear in the wall forces).
Forces compute_forces(const EulerProblem& problem, const ResidualWorkspace& ws, const ForceReference& ref);

struct WallPoint {
  int marker = 0;
  Index face = 0;
  Vec2 x;
  double cp = 0.0;
};
// Cp at the midpoint of every slip-wall face, in face order.
std::vector<WallPoint> wall_pressure_coefficients(const EulerProblem& problem, const ResidualWorkspace& ws);

}  // namespace hymesh
