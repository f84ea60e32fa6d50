#include "hymesh/forces.hpp"

#include <cmath>

namespace hymesh {

double dynamic_pressure(const Primitive& freestream) {
  return 0.5 * freestream.rho * (freestream.u * freestream.u + freestream.v * freestream.v);
}

Vec2 drag_direction(const Primitive& s) {
  const double speed = std::hypot(s.u, s.v);
  return speed > 0.0 ? Vec2{s.u / speed, s.v / speed} : Vec2{1.0, 0.0};
}

Forces compute_forces(const EulerProblem& problem, const ResidualWorkspace& ws, const ForceReference& ref) {
  const FvGeometry& g = *problem.geometry;
  const Primitive& s = problem.reference;
  Vec2 force{};
  double moment = 0.0;  // counter-clockwise positive
  const Index owned = g.num_owned();
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f) {
    if (problem.boundary[g.faces.marker[f]].kind != BcKind::slip_wall || g.faces.left[f] >= owned) continue;
    const Vec2 df = (ws.wall_pressure[f] - s.p) * g.length[f] * g.normal[f];
    force += df;
    moment += cross(g.face_center[f] - ref.moment_center, df);
  }
  const double q = dynamic_pressure(s);
  const Vec2 drag_dir = drag_direction(s);
  const Vec2 lift_dir = perp(drag_dir);
  Forces out;
  if (!(q > 0.0)) return out;
  const double k = 1.0 / (q * ref.chord);
  out.cx = force.x * k;
  out.cy = force.y * k;
  out.cd = dot(force, drag_dir) * k;
  out.cl = dot(force, lift_dir) * k;
  // Nose (toward -x) up is clockwise in x-y axes.
  out.cm = -moment * k / ref.chord;
  return out;
}

std::vector<WallPoint> wall_pressure_coefficients(const EulerProblem& problem, const ResidualWorkspace& ws) {
  const FvGeometry& g = *problem.geometry;
  const double q = dynamic_pressure(problem.reference);
  std::vector<WallPoint> out;
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f) {
    const int m = g.faces.marker[f];
    if (problem.boundary[m].kind != BcKind::slip_wall || g.faces.left[f] >= g.num_owned()) continue;
    out.push_back({m, f, g.face_center[f], (ws.wall_pressure[f] - problem.reference.p) / q});
  }
  return out;
}

}  // namespace hymesh
