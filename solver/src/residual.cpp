#include "hymesh/residual.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/error.hpp"
#include "parallel.hpp"

namespace hymesh {

void validate_problem(const EulerProblem& problem) {
  if (problem.geometry == nullptr) throw InputError("euler problem", "no geometry");
  const FvGeometry& g = *problem.geometry;
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f) {
    const int m = g.faces.marker[f];
    const std::string name = m >= 0 && m < static_cast<int>(g.markers.size()) ? g.markers[m] : "?";
    if (m < 0 || m >= static_cast<int>(problem.boundary.size()))
      throw InputError(fmt::format("marker '{}'", name), "no boundary condition given for it");
    const BoundaryCondition& bc = problem.boundary[m];
    if (bc.kind == BcKind::dirichlet && bc.face_state.size() != static_cast<std::size_t>(g.num_faces()))
      throw InputError(fmt::format("marker '{}'", name),
                       fmt::format("dirichlet condition needs one state per face ({}), has {}",
                                   g.num_faces(), bc.face_state.size()));
    if ((bc.kind == BcKind::farfield || bc.kind == BcKind::supersonic_inflow) &&
        !(bc.state.rho > 0.0 && bc.state.p > 0.0))
      throw InputError(fmt::format("marker '{}'", name), "far-field/inflow state needs rho > 0, p > 0");
    if (bc.kind == BcKind::subsonic_inflow && !(bc.total_pressure > 0.0 && bc.total_temperature > 0.0))
      throw InputError(fmt::format("marker '{}'", name), "subsonic inflow needs total pressure and temperature > 0");
    if (bc.kind == BcKind::subsonic_outflow && !(bc.static_pressure > 0.0))
      throw InputError(fmt::format("marker '{}'", name), "subsonic outflow needs static pressure > 0");
  }
  if (!problem.cell_source.empty() && problem.cell_source.size() != 4 * static_cast<std::size_t>(g.num_cells()))
    throw InputError("euler problem", fmt::format("cell_source has {} values, needs 4 x {} cells",
                                                  problem.cell_source.size(), g.num_cells()));
}

namespace {

// Density and pressure at a face stay above this fraction of the cell's own.
constexpr double kPositivityFloor = 0.1;

// MUSCL reconstruction at a face. The density and pressure increments are clipped at
// -(1 - kPositivityFloor) times the cell's value: the face states stay positive next to a
// vacuum (behind an expansion corner), and the clip is continuous in the state, where a
// fallback to first order when a face state went negative would be a jump in the residual that
// Newton's method cannot converge through. Elsewhere the limiter keeps the increments far
// inside the clip.
inline Primitive reconstruct(const Primitive& w, const PrimitiveGradient& gr, const LimiterValues& phi,
                             Vec2 d) {
  const double floor_rho = -(1.0 - kPositivityFloor) * w.rho, floor_p = -(1.0 - kPositivityFloor) * w.p;
  return {w.rho + std::max(phi[0] * dot(gr[0], d), floor_rho), w.u + phi[1] * dot(gr[1], d),
          w.v + phi[2] * dot(gr[2], d), w.p + std::max(phi[3] * dot(gr[3], d), floor_p)};
}

// The velocity components' threshold scale (limiter.hpp): the free stream's max(|u|, c); c
// alone when subsonic.
double limiter_velocity_scale(const Primitive& ref) {
  return std::max(std::hypot(ref.u, ref.v), sound_speed(ref));
}

}  // namespace

std::shared_ptr<const LsqGradient> gradient_operator(const EulerProblem& problem) {
  std::vector<char> skip(problem.boundary.size(), 0);
  if (!problem.disc.wall_faces_in_gradient)
    for (std::size_t m = 0; m < skip.size(); ++m) skip[m] = problem.boundary[m].kind == BcKind::slip_wall;
  return std::make_shared<const LsqGradient>(build_lsq_gradient(*problem.geometry, problem.disc.stencil, skip));
}

void compute_residual(const EulerProblem& problem, std::span<const Conserved> U, std::span<Conserved> R,
                      ResidualWorkspace& ws) {
  const FvGeometry& g = *problem.geometry;
  const Index nc = g.num_cells(), nf = g.num_faces(), ni = g.faces.num_interior;
  const Discretization& disc = problem.disc;
  const bool second = disc.order >= 2;
  ws.W.resize(nc);
  ws.face_W.resize(nf);
  ws.face_flux.resize(nf);
  ws.face_speed.resize(nf);
  ws.spectral.resize(nc);
  ws.wall_pressure.resize(nf);

#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) ws.W[c] = to_primitive(U[c]);

  if (second) {
    if (!ws.lsq) ws.lsq = gradient_operator(problem);
#pragma omp parallel for schedule(static) if (nf - ni > kMinParallelLoop)
    for (Index f = ni; f < nf; ++f) {
      const BoundaryCondition& bc = problem.boundary[g.faces.marker[f]];
      ws.face_W[f] = to_primitive(boundary_face_state(bc, U[g.faces.left[f]], g.normal[f], g.face_center[f], f));
    }
    ws.grad.resize(nc);
    compute_gradients(*ws.lsq, ws.W, ws.face_W, ws.grad);
    ws.phi.resize(nc);
    if (!disc.limiter) {
      std::fill(ws.phi.begin(), ws.phi.end(), LimiterValues{1.0, 1.0, 1.0, 1.0});
    } else {
      venkatakrishnan_limiter(g, ws.W, ws.face_W, ws.grad, disc.limiter_threshold,
                              limiter_velocity_scale(problem.reference), ws.phi);
    }
  }

#pragma omp parallel for schedule(static) if (nf > kMinParallelLoop)
  for (Index f = 0; f < nf; ++f) {
    const Index l = g.faces.left[f], r = g.faces.right[f];
    const Vec2 n = g.normal[f];
    const double len = g.length[f];
    Conserved UL = U[l];
    if (second) UL = to_conserved(reconstruct(ws.W[l], ws.grad[l], ws.phi[l], g.face_center[f] - g.centroid[l]));
    Conserved F;
    double speed;
    if (r != kNoCell) {
      Conserved UR = U[r];
      if (second) UR = to_conserved(reconstruct(ws.W[r], ws.grad[r], ws.phi[r], g.face_center[f] - g.centroid[r]));
      speed = numerical_flux(disc.flux, UL, UR, n, F);
    } else {
      const BoundaryCondition& bc = problem.boundary[g.faces.marker[f]];
      if (is_wall(bc.kind)) {
        const Primitive w = to_primitive(UL);
        F = {0.0, w.p * n.x, w.p * n.y, 0.0};
        speed = std::abs(w.u * n.x + w.v * n.y) + sound_speed(w);
        ws.wall_pressure[f] = w.p;
      } else {
        const Conserved UG = boundary_ghost_state(bc, UL, n, g.face_center[f], f);
        speed = numerical_flux(disc.flux, UL, UG, n, F);
        ws.wall_pressure[f] = pressure(UL);
      }
    }
    for (int k = 0; k < 4; ++k) ws.face_flux[f][k] = F[k] * len;
    ws.face_speed[f] = speed * len;
  }

  const bool source = !problem.cell_source.empty();
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    Conserved acc{0.0, 0.0, 0.0, 0.0};
    double spec = 0.0;
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      const double s = g.cell_face_sign[k];
      for (int v = 0; v < 4; ++v) acc[v] += s * ws.face_flux[f][v];
      spec += ws.face_speed[f];
    }
    if (source)
      for (int v = 0; v < 4; ++v) acc[v] -= problem.cell_source[4 * static_cast<std::size_t>(c) + v];
    R[c] = acc;
    ws.spectral[c] = spec;
  }
}

std::vector<Conserved> compute_residual(const EulerProblem& problem, std::span<const Conserved> U) {
  validate_problem(problem);
  std::vector<Conserved> R(problem.geometry->num_cells());
  ResidualWorkspace ws;
  compute_residual(problem, U, R, ws);
  return R;
}

double residual_sum_squares(const FvGeometry& g, std::span<const Conserved> R) {
  // Serial on purpose: a fixed summation order keeps the norm (and the CFL decisions taken from
  // it) independent of the thread count.
  double s = 0.0;
  const Index nc = g.num_owned();
  for (Index c = 0; c < nc; ++c) {
    const double r = R[c][0] / g.area[c];
    s += r * r;
  }
  return s;
}

double residual_norm(const FvGeometry& g, std::span<const Conserved> R) {
  return std::sqrt(residual_sum_squares(g, R) / static_cast<double>(g.num_owned()));
}

}  // namespace hymesh
