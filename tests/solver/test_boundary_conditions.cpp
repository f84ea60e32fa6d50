// Boundary conditions: subsonic inflow (total pressure and temperature), subsonic outflow
// (static pressure) and the point-vortex correction of the characteristic far field, first as
// ghost-state identities, then through converged solutions whose answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hymesh/boundary_conditions.hpp"
#include "hymesh/error.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/steady_solver.hpp"
#include "solver_test_meshes.hpp"

using namespace hymesh;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGamRatio = kGamma / kGm1;  // cp / R

double speed_sq(const Primitive& w) { return w.u * w.u + w.v * w.v; }
double temperature(const Primitive& w, double gas_constant) { return w.p / (gas_constant * w.rho); }
double total_temperature(const Primitive& w, double gas_constant) {
  return temperature(w, gas_constant) + 0.5 * speed_sq(w) / (kGamRatio * gas_constant);
}
double total_pressure(const Primitive& w) {
  const double m2 = speed_sq(w) / (kGamma * w.p / w.rho);
  return w.p * std::pow(1.0 + 0.5 * kGm1 * m2, kGamRatio);
}
double entropy(const Primitive& w) { return w.p / std::pow(w.rho, kGamma); }
double normal_velocity(const Primitive& w, Vec2 n) { return w.u * n.x + w.v * n.y; }
// The Riemann invariant u.n + 2c/(gamma-1) carried toward +n.
double j_plus(const Primitive& w, Vec2 n) { return normal_velocity(w, n) + 2.0 * sound_speed(w) / kGm1; }

Primitive ghost(const BoundaryCondition& bc, const Primitive& inside, Vec2 n, Vec2 x = {0.0, 0.0}) {
  return to_primitive(boundary_ghost_state(bc, to_conserved(inside), n, x, 0));
}

// Uniform isentropic flow at Mach m from total conditions (R = gas_constant).
Primitive from_totals(double p0, double t0, double m, double gas_constant, Vec2 direction) {
  const double k = 1.0 + 0.5 * kGm1 * m * m;
  const double t = t0 / k, p = p0 * std::pow(k, -kGamRatio);
  const double q = m * std::sqrt(kGamma * gas_constant * t);
  const Vec2 d = normalized(direction);
  return {p / (gas_constant * t), q * d.x, q * d.y, p};
}

// Mach number of isentropic flow from p0 / p.
double mach_from_pressure_ratio(double p0_over_p) {
  return std::sqrt(2.0 / kGm1 * (std::pow(p0_over_p, 1.0 / kGamRatio) - 1.0));
}

double max_abs_residual(const EulerProblem& p, const std::vector<Conserved>& U) {
  double worst = 0.0;
  for (const auto& r : compute_residual(p, U))
    for (double v : r) worst = std::max(worst, std::abs(v));
  return worst;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Ghost-state identities

TEST(SubsonicInflow, GhostCarriesTheTotalConditionsAndTheOutgoingInvariant) {
  // SI units (R = 287) so that a condition ignoring the gas constant fails.
  BoundaryCondition bc;
  bc.kind = BcKind::subsonic_inflow;
  bc.gas_constant = 287.0;
  bc.total_pressure = 1.2e5;
  bc.total_temperature = 310.0;
  const double deg = kPi / 180.0;
  for (double n_deg : {180.0, 200.0, 250.0})
    for (double d_off : {0.0, 25.0, -40.0})
      for (double m_in : {0.1, 0.4, 0.7}) {
        const Vec2 n{std::cos(n_deg * deg), std::sin(n_deg * deg)};  // outward
        const double d_ang = (n_deg + 180.0 + d_off) * deg;          // into the domain
        bc.flow_direction = {std::cos(d_ang), std::sin(d_ang)};
        // An inside state near, but not at, the total conditions, moving inward at an angle.
        const double in_ang = (n_deg + 180.0 + 0.5 * d_off + 10.0) * deg;
        const Primitive inside = from_totals(1.1e5, 295.0, m_in, bc.gas_constant, {std::cos(in_ang), std::sin(in_ang)});
        const Primitive g = ghost(bc, inside, n);
        const std::string at = "n " + std::to_string(n_deg) + " d " + std::to_string(d_off) + " M " + std::to_string(m_in);
        EXPECT_NEAR(total_pressure(g) / bc.total_pressure, 1.0, 1e-12) << at;
        EXPECT_NEAR(total_temperature(g, bc.gas_constant) / bc.total_temperature, 1.0, 1e-12) << at;
        // Velocity along the prescribed direction (and into the domain).
        const double q = std::sqrt(speed_sq(g));
        EXPECT_NEAR(cross(bc.flow_direction, {g.u, g.v}) / q, 0.0, 1e-12) << at;
        EXPECT_GT(dot(bc.flow_direction, {g.u, g.v}), 0.0) << at;
        // The only information taken from inside: the invariant leaving through the face.
        EXPECT_NEAR(j_plus(g, n), j_plus(inside, n), 1e-9 * j_plus(inside, n)) << at;
      }
}

TEST(SubsonicInflow, GhostIgnoresWhatTheInsideCannotSend) {
  // Two inside states with the same outgoing invariant u.n + 2c/(gamma-1) but different
  // entropy and tangential velocity (information that travels into the domain, not out of it)
  // must give the same ghost state.
  BoundaryCondition bc;
  bc.kind = BcKind::subsonic_inflow;
  bc.total_pressure = 0.85;
  bc.total_temperature = 0.78;
  bc.flow_direction = {1.0, 0.0};
  const Vec2 n{-1.0, 0.0};
  const Primitive a{1.0, 0.4, 0.05, 1.0 / kGamma};
  Primitive b{1.3, 0.0, -0.2, 0.0};
  // Same J+ toward n: choose c_b, then u_b from J+, p_b from c_b and rho_b.
  const double cb = 0.9;
  b.u = -(j_plus(a, n) - 2.0 * cb / kGm1);
  b.p = b.rho * cb * cb / kGamma;
  ASSERT_NEAR(j_plus(b, n), j_plus(a, n), 1e-14);
  const Primitive ga = ghost(bc, a, n), gb = ghost(bc, b, n);
  EXPECT_NEAR(ga.rho, gb.rho, 1e-13);
  EXPECT_NEAR(ga.u, gb.u, 1e-13);
  EXPECT_NEAR(ga.v, gb.v, 1e-13);
  EXPECT_NEAR(ga.p, gb.p, 1e-13);
}

TEST(SubsonicOutflow, GhostHasTheStaticPressureAndTheInsideEntropyInvariantAndTangent) {
  BoundaryCondition bc;
  bc.kind = BcKind::subsonic_outflow;
  bc.static_pressure = 0.65;
  for (double n_deg : {0.0, 35.0, 110.0})
    for (double m_in : {0.05, 0.5, 0.9}) {
      const double a = n_deg * kPi / 180.0;
      const Vec2 n{std::cos(a), std::sin(a)};
      const double flow = a + 0.3;  // leaving the domain at an angle to the normal
      const double c = std::sqrt(kGamma * 0.7 / 1.1);
      const Primitive inside{1.1, m_in * c * std::cos(flow), m_in * c * std::sin(flow), 0.7};
      const Primitive g = ghost(bc, inside, n);
      EXPECT_NEAR(g.p, bc.static_pressure, 1e-14);
      EXPECT_NEAR(entropy(g), entropy(inside), 1e-13);
      EXPECT_NEAR(j_plus(g, n), j_plus(inside, n), 1e-13);
      EXPECT_NEAR(cross(n, {g.u, g.v}), cross(n, {inside.u, inside.v}), 1e-14);
    }
  // Supersonic through the face: nothing comes back in, the ghost is the inside state.
  const Primitive fast{1.0, 2.0, 0.1, 1.0 / kGamma};
  const Primitive g = ghost(bc, fast, {1.0, 0.0});
  EXPECT_DOUBLE_EQ(g.p, fast.p);
  EXPECT_DOUBLE_EQ(g.u, fast.u);
}

namespace {

// The compressible point vortex from its potential, independently of the code under test:
// in axes along (xi) and across (eta) the free stream, the Prandtl-Glauert equation
// beta^2 phi_xixi + phi_etaeta = 0 has the vortex solution phi = -Gamma/(2 pi) atan2(beta eta, xi)
// (clockwise circulation Gamma for positive lift; Usab and Murman 1983, Thomas and Salas 1986).
// Its velocity is taken by central differences; speed of sound from constant total enthalpy,
// pressure and density isentropic.
Primitive vortex_state(const Primitive& inf, double cl, double chord, Vec2 center, Vec2 x) {
  const double q = std::sqrt(speed_sq(inf));
  const double c_inf = sound_speed(inf);
  const double m = q / c_inf, beta = std::sqrt(1.0 - m * m);
  const double gam = 0.5 * q * chord * cl;
  const Vec2 e{inf.u / q, inf.v / q};  // along the stream
  const auto phi = [&](Vec2 y) {
    const Vec2 d = y - center;
    return -gam / (2.0 * kPi) * std::atan2(beta * cross(e, d), dot(e, d));
  };
  const double h = 1e-4 * norm(x - center);
  const auto diff = [&](Vec2 s) {
    // The branch cut of atan2 is far from x for the points used here; keep the jump out anyway.
    return std::remainder(phi(x + s) - phi(x - s), gam) / (2.0 * norm(s));
  };
  Primitive w;
  w.u = inf.u + diff({h, 0.0});
  w.v = inf.v + diff({0.0, h});
  const double c2 = c_inf * c_inf + 0.5 * kGm1 * (q * q - w.u * w.u - w.v * w.v);
  w.p = inf.p * std::pow(c2 / (c_inf * c_inf), kGamRatio);
  w.rho = kGamma * w.p / c2;
  return w;
}

}  // namespace

TEST(FarfieldVortex, ReferenceStateIsFreeStreamPlusTheCompressiblePointVortex) {
  for (double mach : {0.3, 0.7})
    for (double alpha : {0.0, 4.0, -3.0}) {
      BoundaryCondition bc;
      bc.kind = BcKind::farfield;
      bc.state = freestream_state(mach, alpha);
      bc.vortex_correction = true;
      bc.vortex_center = {0.25, 0.1};
      bc.vortex_chord = 2.0;
      bc.vortex_cl = 0.6;
      for (double theta_deg = 5.0; theta_deg < 360.0; theta_deg += 37.0) {
        const double t = theta_deg * kPi / 180.0;
        const Vec2 dir{std::cos(t), std::sin(t)};
        const Vec2 x = bc.vortex_center + 12.0 * dir;
        const Primitive expect = vortex_state(bc.state, bc.vortex_cl, bc.vortex_chord, bc.vortex_center, x);
        // With the inside already at the reference state, the characteristic ghost is that state;
        // any other reference would blend into it.
        for (Vec2 n : {dir, Vec2{-dir.y, dir.x}}) {
          const Primitive g = ghost(bc, expect, n, x);
          const double du = std::hypot(expect.u - bc.state.u, expect.v - bc.state.v);
          ASSERT_GT(du, 1e-3);
          const std::string at = "M " + std::to_string(mach) + " alpha " + std::to_string(alpha) + " theta " +
                                 std::to_string(theta_deg);
          EXPECT_NEAR(g.u, expect.u, 1e-6 * du) << at;
          EXPECT_NEAR(g.v, expect.v, 1e-6 * du) << at;
          EXPECT_NEAR(g.p, expect.p, 1e-8) << at;
          EXPECT_NEAR(g.rho, expect.rho, 1e-8) << at;
        }
      }
      // Positive lift: faster above the airfoil, slower below.
      const Vec2 above = bc.vortex_center + Vec2{0.0, 20.0}, below = bc.vortex_center - Vec2{0.0, 20.0};
      const Primitive ga = ghost(bc, vortex_state(bc.state, 0.6, 2.0, bc.vortex_center, above), {0.0, 1.0}, above);
      const Primitive gb = ghost(bc, vortex_state(bc.state, 0.6, 2.0, bc.vortex_center, below), {0.0, -1.0}, below);
      EXPECT_GT(ga.u, bc.state.u);
      EXPECT_LT(gb.u, bc.state.u);
    }
}

TEST(FarfieldVortex, OffOrWithoutLiftTheFarFieldSeesTheFreeStream) {
  BoundaryCondition bc;
  bc.kind = BcKind::farfield;
  bc.state = freestream_state(0.5, 2.0);
  const Vec2 x{3.0, 7.0}, n = normalized(x);
  const Primitive inf = bc.state;
  for (int variant = 0; variant < 2; ++variant) {
    bc.vortex_correction = variant == 0;
    bc.vortex_cl = variant == 0 ? 0.0 : 0.8;
    const Primitive g = ghost(bc, inf, n, x);
    EXPECT_NEAR(g.u, inf.u, 1e-15);
    EXPECT_NEAR(g.v, inf.v, 1e-15);
    EXPECT_NEAR(g.p, inf.p, 1e-15);
  }
}

TEST(FarfieldVortex, SupersonicStreamKeepsAFiniteBareFarField) {
  // The Prandtl-Glauert vortex has no supersonic counterpart (its denominator vanishes on the
  // Mach lines): a lifting body in an M 3 stream must not put infinities into the far field.
  BoundaryCondition bc;
  bc.kind = BcKind::farfield;
  bc.state = freestream_state(3.0, 0.0);
  bc.vortex_correction = true;
  bc.vortex_cl = 0.3;
  for (double theta_deg = 0.0; theta_deg < 360.0; theta_deg += 0.5) {
    const double t = theta_deg * kPi / 180.0;
    const Vec2 n{std::cos(t), std::sin(t)};
    const Primitive g = ghost(bc, bc.state, n, 15.0 * n);
    ASSERT_TRUE(std::isfinite(g.u) && std::isfinite(g.v) && std::isfinite(g.p) && std::isfinite(g.rho)) << theta_deg;
    EXPECT_NEAR(g.u, bc.state.u, 1e-14) << theta_deg;
    EXPECT_NEAR(g.p, bc.state.p, 1e-14) << theta_deg;
  }
}

// ---------------------------------------------------------------------------------------------
// Whole problems

namespace {

struct Channel {
  FvGeometry geometry;
  EulerProblem problem;
};

// Slip walls below and above ("wall"), subsonic inflow at the "inlet" (totals p0, t0, along +x)
// and outflow at the "outlet" (back pressure p_out); gas constant 1.
std::unique_ptr<Channel> channel(const Mesh& mesh, double p0, double t0, double p_out) {
  auto ch = std::make_unique<Channel>();
  ch->geometry = build_fv_geometry(mesh);
  EulerProblem& p = ch->problem;
  p.geometry = &ch->geometry;
  p.reference = from_totals(p0, t0, 0.5, 1.0, {1.0, 0.0});
  p.boundary.resize(ch->geometry.markers.size());
  for (std::size_t m = 0; m < ch->geometry.markers.size(); ++m) {
    BoundaryCondition bc;
    const std::string& name = ch->geometry.markers[m];
    bc.kind = name == "inlet" ? BcKind::subsonic_inflow : name == "outlet" ? BcKind::subsonic_outflow : BcKind::slip_wall;
    bc.total_pressure = p0;
    bc.total_temperature = t0;
    bc.gas_constant = 1.0;
    bc.flow_direction = {1.0, 0.0};
    bc.static_pressure = p_out;
    p.boundary[m] = bc;
  }
  return ch;
}

// [0, length] x [0, 1]; bump > 0: a smooth bump of that height on the floor over x in
// [1.5, 2.5] (the grid lines squeezed above it), else interior nodes perturbed.
Mesh channel_mesh(int nx, int ny, double length, double bump, bool triangles) {
  RectangleGrid g;
  g.hi = {length, 1.0};
  g.nx = nx;
  g.ny = ny;
  g.markers = {"wall", "outlet", "wall", "inlet"};
  Mesh m = triangles ? rectangle_triangles(g, Diagonal::alternating) : rectangle_quads(g);
  if (bump > 0.0) {
    for (Vec2& x : m.points)
      if (x.x > 1.5 && x.x < 2.5) {
        const double s = std::sin(kPi * (x.x - 1.5));
        const double b = bump * s * s;
        x.y = b + x.y * (1.0 - b);
      }
  } else {
    test::perturb_interior(m, nx, ny, 0.2);
  }
  return m;
}

// Mass flux out of the domain through the faces of `marker` (negative: in).
double mass_flux(const EulerProblem& p, const std::vector<Conserved>& U, const std::string& marker) {
  ResidualWorkspace ws;
  std::vector<Conserved> R(U.size());
  compute_residual(p, U, R, ws);
  const FvGeometry& g = *p.geometry;
  double sum = 0.0;
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f)
    if (g.markers[g.faces.marker[f]] == marker) sum += ws.face_flux[f][0];
  return sum;
}

SolverOptions implicit_options(double orders, int iterations) {
  SolverOptions so;
  so.residual_drop_orders = orders;
  so.max_iterations = iterations;
  return so;
}

}  // namespace

TEST(SubsonicInflowOutflow, FreeStreamIsPreservedOnEveryMeshType) {
  // A uniform stream at 20 degrees through the unit square: it enters through the left and
  // bottom sides (subsonic inflow at its own total conditions and direction) and leaves through
  // the right and top (subsonic outflow at its static pressure). Residual at round-off.
  const double alpha = 20.0;
  const Primitive w = freestream_state(0.5, alpha);
  const std::vector<Mesh> meshes{test::quad_mesh(), test::triangle_mesh(), test::polygon_mesh(), test::hybrid_mesh()};
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    const FvGeometry g = build_fv_geometry(meshes[k]);
    EulerProblem p;
    p.geometry = &g;
    p.reference = w;
    BoundaryCondition in;
    in.kind = BcKind::subsonic_inflow;
    in.total_pressure = total_pressure(w);
    in.total_temperature = total_temperature(w, 1.0);
    in.flow_direction = {std::cos(alpha * kPi / 180.0), std::sin(alpha * kPi / 180.0)};
    BoundaryCondition out;
    out.kind = BcKind::subsonic_outflow;
    out.static_pressure = w.p;
    p.boundary.resize(g.markers.size());
    for (std::size_t m = 0; m < g.markers.size(); ++m)
      p.boundary[m] = g.markers[m] == "left" || g.markers[m] == "bottom" ? in : out;
    const std::vector<Conserved> U(g.num_cells(), to_conserved(w));
    for (FluxScheme s : {FluxScheme::roe, FluxScheme::hllc})
      for (int order : {1, 2}) {
        p.disc.flux.scheme = s;
        p.disc.order = order;
        EXPECT_LT(max_abs_residual(p, U), 1e-13) << "mesh " << k << " " << flux_scheme_name(s) << " order " << order;
      }
    // A stream the conditions do not describe is not steady: the test can tell.
    const std::vector<Conserved> other(g.num_cells(), to_conserved(freestream_state(0.5, alpha + 5.0)));
    EXPECT_GT(max_abs_residual(p, other), 1e-4) << "mesh " << k;
  }
}

TEST(SubsonicInflowOutflow, StraightChannelReachesTheIsentropicStateOfItsConditions) {
  // Total conditions at the inlet and a back pressure at the outlet fix the state of a straight
  // channel: uniform flow at the Mach number of p0 / p_out, total temperature t0. Started from a
  // different stream (M 0.5 toward a back pressure of M 0.3), the solver must get there; the
  // uniform state is the exact discrete solution, so it is reached to the solver tolerance.
  const double p0 = 0.9, t0 = 0.75, m_exit = 0.3;
  const double p_out = p0 * std::pow(1.0 + 0.5 * kGm1 * m_exit * m_exit, -kGamRatio);
  ASSERT_NEAR(mach_from_pressure_ratio(p0 / p_out), m_exit, 1e-14);
  const Primitive exact = from_totals(p0, t0, m_exit, 1.0, {1.0, 0.0});
  for (bool triangles : {false, true})
    for (int order : {1, 2}) {
      auto ch = channel(channel_mesh(24, 6, 4.0, 0.0, triangles), p0, t0, p_out);
      ch->problem.disc.order = order;
      std::vector<Conserved> U(ch->geometry.num_cells(), to_conserved(ch->problem.reference));
      const SolveResult r = solve_steady(ch->problem, implicit_options(11.0, 300), U);
      const std::string at = std::string(triangles ? "triangles" : "quads") + " order " + std::to_string(order);
      ASSERT_TRUE(r.converged) << at << ": " << r.message;
      double worst = 0.0;
      for (const Conserved& u : U) {
        const Primitive w = to_primitive(u);
        worst = std::max({worst, std::abs(w.rho / exact.rho - 1.0), std::abs(w.u / exact.u - 1.0),
                          std::abs(w.v) / exact.u, std::abs(w.p / exact.p - 1.0)});
      }
      EXPECT_LT(worst, 1e-8) << at;
      const double in = mass_flux(ch->problem, U, "inlet"), out = mass_flux(ch->problem, U, "outlet");
      EXPECT_NEAR(-in, exact.rho * exact.u, 1e-8) << at;
      EXPECT_NEAR(out, exact.rho * exact.u, 1e-8) << at;
    }
}

TEST(SubsonicInflowOutflow, BumpChannelKeepsTotalsConservesMassAndMeetsTheBackPressure) {
  // Subsonic flow over a 5% bump: isentropic in the continuum, so total pressure and total
  // temperature stay those of the inlet, the flow downstream returns to the pressure of the
  // outlet, and the mass flux is that of the one-dimensional isentropic flow at p0 / p_out.
  const double p0 = 1.0 / kGamma * std::pow(1.0 + 0.5 * kGm1 * 0.25, kGamRatio), t0 = (1.0 / kGamma) * 1.05;
  const double m_exit = 0.45;
  const double p_out = p0 * std::pow(1.0 + 0.5 * kGm1 * m_exit * m_exit, -kGamRatio);
  const Primitive exit_state = from_totals(p0, t0, m_exit, 1.0, {1.0, 0.0});
  auto ch = channel(channel_mesh(64, 16, 4.0, 0.05, false), p0, t0, p_out);
  ch->problem.disc.limiter = false;  // smooth subsonic flow
  std::vector<Conserved> U(ch->geometry.num_cells(), to_conserved(ch->problem.reference));
  const SolveResult r = solve_steady(ch->problem, implicit_options(10.0, 300), U);
  ASSERT_TRUE(r.converged) << r.message;
  const FvGeometry& g = ch->geometry;
  // The bump disturbs the flow (else the test below would be the straight channel again).
  double v_max = 0.0, p0_worst = 0.0, t0_worst = 0.0;
  for (Index c = 0; c < g.num_cells(); ++c) {
    const Primitive w = to_primitive(U[c]);
    v_max = std::max(v_max, std::abs(w.v));
    p0_worst = std::max(p0_worst, std::abs(total_pressure(w) / p0 - 1.0));
    t0_worst = std::max(t0_worst, std::abs(total_temperature(w, 1.0) / t0 - 1.0));
  }
  EXPECT_GT(v_max, 0.02 * exit_state.u);
  // The worst cell's loss is the flux's own dissipation: 0.58 % and 0.13 % with Roe's entropy
  // fix at 0.25 (numerical_flux.hpp), under 0.5 % and 0.1 % at 0.05; a boundary condition that
  // does not hold the totals misses them by several per cent.
  EXPECT_LT(p0_worst, 7e-3);
  EXPECT_LT(t0_worst, 1.5e-3);
  // Cells along the outlet: the back pressure.
  double p_sum = 0.0, len = 0.0;
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f)
    if (g.markers[g.faces.marker[f]] == "outlet") {
      p_sum += pressure(U[g.faces.left[f]]) * g.length[f];
      len += g.length[f];
    }
  EXPECT_NEAR(p_sum / len / p_out, 1.0, 2e-3);
  const double in = mass_flux(ch->problem, U, "inlet"), out = mass_flux(ch->problem, U, "outlet");
  EXPECT_NEAR(in + out, 0.0, 1e-9 * out);  // discrete conservation at the steady state
  EXPECT_NEAR(out / (exit_state.rho * exit_state.u), 1.0, 5e-3);
}

TEST(SubsonicInflowOutflow, CaseFileKeysReachTheConditions) {
  const std::string text = R"(
[flow]
mach = 0.4
alpha_deg = 3.0
[flow.boundary.inlet]
type = "subsonic_inflow"
total_pressure = 0.9
total_temperature = 0.8
direction_deg = 10.0
[flow.boundary.outlet]
type = "subsonic_outflow"
static_pressure = 0.6
[flow.boundary.inlet2]
type = "subsonic_inflow"
[flow.boundary.outlet2]
type = "subsonic_outflow"
[flow.boundary.far]
type = "farfield"
vortex_correction = true
)";
  const FlowConfig c = parse_flow_config(text, "case.toml");
  ASSERT_EQ(c.boundaries.size(), 5u);
  const auto find = [&](const std::string& name) -> const BoundaryCondition& {
    for (const FlowBoundary& b : c.boundaries)
      if (b.marker == name) return b.bc;
    throw std::runtime_error("no " + name);
  };
  const BoundaryCondition& in = find("inlet");
  EXPECT_EQ(in.kind, BcKind::subsonic_inflow);
  EXPECT_DOUBLE_EQ(in.total_pressure, 0.9);
  EXPECT_DOUBLE_EQ(in.total_temperature, 0.8);
  EXPECT_NEAR(in.flow_direction.x, std::cos(10.0 * kPi / 180.0), 1e-15);
  EXPECT_NEAR(in.flow_direction.y, std::sin(10.0 * kPi / 180.0), 1e-15);
  EXPECT_EQ(find("outlet").kind, BcKind::subsonic_outflow);
  EXPECT_DOUBLE_EQ(find("outlet").static_pressure, 0.6);
  // Defaults: the free stream's own totals, direction and pressure, which must then leave the
  // free stream undisturbed at both conditions.
  const Primitive inf = freestream_state(0.4, 3.0);
  const BoundaryCondition& in2 = find("inlet2");
  const BoundaryCondition& out2 = find("outlet2");
  EXPECT_NEAR(in2.total_pressure, total_pressure(inf), 1e-14);
  EXPECT_NEAR(in2.total_temperature, total_temperature(inf, in2.gas_constant), 1e-14);
  EXPECT_NEAR(out2.static_pressure, inf.p, 1e-15);
  const Vec2 n_in = normalized(Vec2{-1.0, -0.2}), n_out = normalized(Vec2{1.0, 0.3});
  const Primitive gi = ghost(in2, inf, n_in), go = ghost(out2, inf, n_out);
  for (const Primitive& gw : {gi, go}) {
    EXPECT_NEAR(gw.rho, inf.rho, 1e-13);
    EXPECT_NEAR(gw.u, inf.u, 1e-13);
    EXPECT_NEAR(gw.v, inf.v, 1e-13);
    EXPECT_NEAR(gw.p, inf.p, 1e-13);
  }
  EXPECT_TRUE(find("far").vortex_correction);
  EXPECT_DOUBLE_EQ(find("far").vortex_chord, 1.0);
  EXPECT_DOUBLE_EQ(find("far").vortex_center.x, 0.25);

  const std::string bad = "[flow]\n[flow.boundary.inlet]\ntype = \"subsonic_inflow\"\ntotal_pressure = -1.0\n";
  try {
    parse_flow_config(bad, "bad.toml");
    ADD_FAILURE() << "a negative total pressure was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:4"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The point vortex on a lifting airfoil

namespace {

struct Airfoil {
  FvGeometry geometry;
  EulerProblem problem;
  SolveResult result;
  std::vector<Conserved> state;
};

constexpr double kMach = 0.5, kAlpha = 3.0;

std::unique_ptr<Airfoil> solve_airfoil(double radius, int radial_cells, bool vortex) {
  auto a = std::make_unique<Airfoil>();
  OgridOptions o;
  o.farfield_radius = radius;
  o.radial_cells = radial_cells;
  // A first height of 10 trailing-edge spacings (about the mean wall spacing of 32 points per
  // side): this test is about the far field, and 200 iterations converge these grids.
  o.wall_aspect = 10.0;
  a->geometry = build_fv_geometry(ogrid(naca0012_loop(32, true), o));
  EulerProblem& p = a->problem;
  p.geometry = &a->geometry;
  p.reference = freestream_state(kMach, kAlpha);
  p.disc.limiter = false;  // subcritical: smooth
  p.boundary.resize(a->geometry.markers.size());
  for (std::size_t m = 0; m < a->geometry.markers.size(); ++m) {
    BoundaryCondition bc;
    bc.state = p.reference;
    bc.kind = a->geometry.markers[m] == "airfoil" ? BcKind::slip_wall : BcKind::farfield;
    bc.vortex_correction = vortex;
    p.boundary[m] = bc;
  }
  a->state.assign(a->geometry.num_cells(), to_conserved(p.reference));
  a->result = solve_steady(p, implicit_options(8.0, 200), a->state);
  return a;
}

}  // namespace

TEST(FarfieldVortex, LiftDependsLessOnTheFarFieldRadiusWithTheCorrection) {
  // Without the vortex the far field forces the free stream a finite distance away, which
  // removes the circulation's induced flow there and changes the lift as 1/R; with it the error
  // falls as 1/R^2 (Thomas and Salas 1986, fig. 3). The grids keep the same near-wall cells.
  double cl[2][2];
  const double radii[2] = {10.0, 40.0};
  const int radial[2] = {24, 32};
  for (int v = 0; v < 2; ++v)
    for (int k = 0; k < 2; ++k) {
      auto a = solve_airfoil(radii[k], radial[k], v == 1);
      ASSERT_TRUE(a->result.converged) << a->result.message;
      cl[v][k] = a->result.forces.cl;
    }
  const double without = std::abs(cl[0][0] - cl[0][1]), with = std::abs(cl[1][0] - cl[1][1]);
  std::printf("CL without vortex: R10 %.5f R40 %.5f; with: R10 %.5f R40 %.5f\n", cl[0][0], cl[0][1], cl[1][0], cl[1][1]);
  EXPECT_GT(cl[1][0], 0.2);
  EXPECT_LT(with, 0.2 * without);
}

TEST(FarfieldVortex, ConvergedFarFieldCellsCarryTheVortexOfTheConvergedLift) {
  // The solver feeds the current CL to the far field; at convergence the cells along it must
  // hold the free stream plus the vortex of that CL, not the bare free stream.
  double rel[2] = {0.0, 0.0};
  for (bool vortex : {true, false}) {
    auto a = solve_airfoil(10.0, 24, vortex);
    ASSERT_TRUE(a->result.converged) << a->result.message;
    const FvGeometry& g = a->geometry;
    const Primitive& inf = a->problem.reference;
    double err = 0.0, size = 0.0;
    for (Index f = g.faces.num_interior; f < g.num_faces(); ++f) {
      if (g.markers[g.faces.marker[f]] != "farfield") continue;
      const Index c = g.faces.left[f];
      const Primitive w = to_primitive(a->state[c]);
      const Primitive e = vortex_state(inf, a->result.forces.cl, 1.0, {0.25, 0.0}, g.centroid[c]);
      err += (w.u - e.u) * (w.u - e.u) + (w.v - e.v) * (w.v - e.v);
      size += (e.u - inf.u) * (e.u - inf.u) + (e.v - inf.v) * (e.v - inf.v);
    }
    rel[vortex ? 1 : 0] = std::sqrt(err / size);
  }
  std::printf("far-field cells against the vortex, relative RMS: with %.3f, without %.3f\n", rel[1], rel[0]);
  EXPECT_LT(rel[1], 0.4);
  EXPECT_GT(rel[0], 0.6);
  EXPECT_LT(rel[1], 0.5 * rel[0]);
}
