#include "hymesh/boundary_conditions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hymesh {

std::string_view bc_kind_name(BcKind k) {
  switch (k) {
    case BcKind::slip_wall: return "slip_wall";
    case BcKind::symmetry: return "symmetry";
    case BcKind::farfield: return "farfield";
    case BcKind::supersonic_inflow: return "supersonic_inflow";
    case BcKind::supersonic_outflow: return "supersonic_outflow";
    case BcKind::subsonic_inflow: return "subsonic_inflow";
    case BcKind::subsonic_outflow: return "subsonic_outflow";
    case BcKind::dirichlet: return "dirichlet";
  }
  return "unknown";
}

std::optional<BcKind> bc_kind_from_name(std::string_view name) {
  for (int k = 0; k <= static_cast<int>(BcKind::dirichlet); ++k)
    if (bc_kind_name(static_cast<BcKind>(k)) == name) return static_cast<BcKind>(k);
  return std::nullopt;
}

bool is_wall(BcKind k) { return k == BcKind::slip_wall || k == BcKind::symmetry; }

namespace {

// Free stream seen at x, with the compressible point vortex when asked for (Usab and Murman 1983;
// Thomas and Salas 1986, eq. 6): u' = Gamma beta / (2 pi r) sin(theta) / (1 - M^2 sin^2(theta -
// alpha)), v' the cos counterpart, the velocity of the Prandtl-Glauert vortex potential
// -Gamma/(2 pi) atan(beta tan(theta - alpha)); speed of sound from constant total enthalpy,
// pressure and density isentropic. The potential is that of a subsonic stream only: at
// M >= 1 the denominator vanishes on the Mach lines, and the far field keeps the bare stream.
Primitive farfield_reference(const BoundaryCondition& bc, Vec2 x) {
  if (!bc.vortex_correction || bc.vortex_cl == 0.0) return bc.state;
  const Primitive& s = bc.state;
  const double q = std::hypot(s.u, s.v);
  const double c_inf = sound_speed(s);
  const double M = q / c_inf;
  if (!(M < 1.0)) return bc.state;
  const double beta = std::sqrt(1.0 - M * M);
  const double alpha = std::atan2(s.v, s.u);
  const Vec2 d = x - bc.vortex_center;
  const double r = std::max(norm(d), 1e-12);
  const double theta = std::atan2(d.y, d.x);
  const double gamma_c = 0.5 * q * bc.vortex_chord * bc.vortex_cl;
  const double sn = std::sin(theta - alpha);
  const double k = gamma_c * beta / (2.0 * std::numbers::pi * r * (1.0 - M * M * sn * sn));
  Primitive w;
  w.u = s.u + k * std::sin(theta);
  w.v = s.v - k * std::cos(theta);
  const double c2 = c_inf * c_inf + 0.5 * kGm1 * (q * q - w.u * w.u - w.v * w.v);
  w.p = s.p * std::pow(c2 / (c_inf * c_inf), kGamma / kGm1);
  w.rho = kGamma * w.p / c2;
  return w;
}

// Width of the far field's upwind blend, as a fraction of the speed of sound.
constexpr double kFarfieldBlend = 0.05;

Conserved farfield_ghost(const BoundaryCondition& bc, const Conserved& U, Vec2 n, Vec2 x) {
  const Primitive wi = to_primitive(U);
  const Primitive wo = farfield_reference(bc, x);
  const double ci = sound_speed(wi), co = sound_speed(wo);
  const double uni = wi.u * n.x + wi.v * n.y, uno = wo.u * n.x + wo.v * n.y;
  if (std::abs(uni) >= ci) return uni < 0.0 ? to_conserved(wo) : U;  // supersonic: all waves one way
  const double rp = uni + 2.0 * ci / kGm1;  // leaves the domain
  const double rm = uno - 2.0 * co / kGm1;  // enters it
  const double un = 0.5 * (rp + rm);
  const double c = 0.25 * kGm1 * (rp - rm);
  // Entropy and tangential velocity come from the upwind side, blended across |un| < ~0.1 c:
  // a switch at un = 0, where the flow runs along the boundary, would be a jump of the residual
  // in the interior state, and Newton's method cannot converge through a jump.
  const double w = 0.5 * (1.0 + std::tanh(un / (kFarfieldBlend * c)));
  const double entropy = w * wi.p / std::pow(wi.rho, kGamma) + (1.0 - w) * wo.p / std::pow(wo.rho, kGamma);
  const double ut = w * (-wi.u * n.y + wi.v * n.x) + (1.0 - w) * (-wo.u * n.y + wo.v * n.x);
  Primitive b;
  b.rho = std::pow(c * c / (kGamma * entropy), 1.0 / kGm1);
  b.p = b.rho * c * c / kGamma;
  b.u = un * n.x - ut * n.y;
  b.v = un * n.y + ut * n.x;
  return to_conserved(b);
}

Conserved subsonic_inflow_ghost(const BoundaryCondition& bc, const Conserved& U, Vec2 n) {
  const Primitive wi = to_primitive(U);
  const double ci = sound_speed(wi);
  const double uni = wi.u * n.x + wi.v * n.y;
  const double jp = uni + 2.0 * ci / kGm1;  // outgoing invariant
  const Vec2 d = normalized(bc.flow_direction);
  const double dn = dot(d, n);
  const double c0sq = kGamma * bc.gas_constant * bc.total_temperature;
  // Speed q along d from J+ = q dn + 2 c / (gamma - 1) and c^2 = c0^2 - (gamma - 1) q^2 / 2.
  const double g = kGm1;
  const double a = 0.25 * g * g * dn * dn + 0.5 * g;
  const double b = -0.5 * g * g * jp * dn;
  const double cc = 0.25 * g * g * jp * jp - c0sq;
  const double disc = std::max(b * b - 4.0 * a * cc, 0.0);
  const double q = std::max((-b + std::sqrt(disc)) / (2.0 * a), 0.0);
  const double csq = std::max(c0sq - 0.5 * g * q * q, 1e-12 * c0sq);
  const double T = csq / (kGamma * bc.gas_constant);
  Primitive w;
  w.p = bc.total_pressure * std::pow(T / bc.total_temperature, kGamma / kGm1);
  w.rho = w.p / (bc.gas_constant * T);
  w.u = q * d.x;
  w.v = q * d.y;
  return to_conserved(w);
}

Conserved subsonic_outflow_ghost(const BoundaryCondition& bc, const Conserved& U, Vec2 n) {
  const Primitive wi = to_primitive(U);
  const double ci = sound_speed(wi);
  const double uni = wi.u * n.x + wi.v * n.y;
  if (uni >= ci) return U;
  const double entropy = wi.p / std::pow(wi.rho, kGamma);
  Primitive w;
  w.p = bc.static_pressure;
  w.rho = std::pow(w.p / entropy, 1.0 / kGamma);
  const double cb = std::sqrt(kGamma * w.p / w.rho);
  const double un = uni + 2.0 * (ci - cb) / kGm1;
  w.u = wi.u + (un - uni) * n.x;
  w.v = wi.v + (un - uni) * n.y;
  return to_conserved(w);
}

Conserved mirror(const Conserved& U, Vec2 n) {
  const double mn = U[1] * n.x + U[2] * n.y;
  return {U[0], U[1] - 2.0 * mn * n.x, U[2] - 2.0 * mn * n.y, U[3]};
}

}  // namespace

Conserved boundary_ghost_state(const BoundaryCondition& bc, const Conserved& U, Vec2 n, Vec2 x,
                               Index face) {
  switch (bc.kind) {
    case BcKind::slip_wall:
    case BcKind::symmetry: return mirror(U, n);
    case BcKind::farfield: return farfield_ghost(bc, U, n, x);
    case BcKind::supersonic_inflow: return to_conserved(bc.state);
    case BcKind::supersonic_outflow: return U;
    case BcKind::subsonic_inflow: return subsonic_inflow_ghost(bc, U, n);
    case BcKind::subsonic_outflow: return subsonic_outflow_ghost(bc, U, n);
    case BcKind::dirichlet: return bc.face_state[face];
  }
  return U;
}

Conserved boundary_face_state(const BoundaryCondition& bc, const Conserved& U, Vec2 n, Vec2 x,
                              Index face) {
  if (is_wall(bc.kind)) {
    const double mn = U[1] * n.x + U[2] * n.y;
    // Removing the normal momentum keeps the pressure: take it out of the energy too.
    return {U[0], U[1] - mn * n.x, U[2] - mn * n.y, U[3] - 0.5 * mn * mn / U[0]};
  }
  return boundary_ghost_state(bc, U, n, x, face);
}

}  // namespace hymesh
