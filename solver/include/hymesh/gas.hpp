#pragma once
// Calorically perfect gas (gamma = 1.4) and the two views of a 2D Euler state.
//
//   Conserved  U = (rho, rho u, rho v, rho E), E = p / ((gamma - 1) rho) + (u^2 + v^2) / 2
//   Primitive  W = (rho, u, v, p)
//
// The solver is unit-agnostic: any consistent units work (the cases use rho_inf = 1, c_inf = 1,
// p_inf = 1 / gamma; the manufactured solutions use SI values).
#include <array>
#include <cmath>

#include "hymesh/vec2.hpp"

namespace hymesh {

inline constexpr double kGamma = 1.4;
inline constexpr double kGm1 = kGamma - 1.0;

using Conserved = std::array<double, 4>;

struct Primitive {
  double rho = 0.0;
  double u = 0.0;
  double v = 0.0;
  double p = 0.0;
};

inline Primitive to_primitive(const Conserved& U) {
  const double rho = U[0];
  const double u = U[1] / rho, v = U[2] / rho;
  return {rho, u, v, kGm1 * (U[3] - 0.5 * rho * (u * u + v * v))};
}

inline Conserved to_conserved(const Primitive& W) {
  return {W.rho, W.rho * W.u, W.rho * W.v, W.p / kGm1 + 0.5 * W.rho * (W.u * W.u + W.v * W.v)};
}

inline double pressure(const Conserved& U) {
  return kGm1 * (U[3] - 0.5 * (U[1] * U[1] + U[2] * U[2]) / U[0]);
}

// dp/dU: the wall flux's Jacobian and a force coefficient's adjoint source both need it.
inline std::array<double, 4> pressure_gradient(const Conserved& U) {
  const double u = U[1] / U[0], v = U[2] / U[0];
  return {0.5 * kGm1 * (u * u + v * v), -kGm1 * u, -kGm1 * v, kGm1};
}

inline double sound_speed(const Primitive& W) { return std::sqrt(kGamma * W.p / W.rho); }
inline double mach_number(const Primitive& W) {
  return std::sqrt(W.u * W.u + W.v * W.v) / sound_speed(W);
}
// Specific total enthalpy H = (rho E + p) / rho.
inline double total_enthalpy(const Conserved& U, double p) { return (U[3] + p) / U[0]; }

// A state the solver can use: finite, positive density and pressure.
inline bool is_physical(const Conserved& U) {
  if (!std::isfinite(U[0]) || !std::isfinite(U[1]) || !std::isfinite(U[2]) || !std::isfinite(U[3]))
    return false;
  return U[0] > 0.0 && pressure(U) > 0.0;
}

// Free stream at Mach `mach`, angle of attack `alpha_deg`, in the cases' units (rho = 1, c = 1).
Primitive freestream_state(double mach, double alpha_deg);

}  // namespace hymesh
