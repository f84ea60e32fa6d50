#include "hymesh/euler_flux.hpp"

namespace hymesh {

Conserved euler_flux(const Conserved& U, Vec2 n) {
  const double rho = U[0];
  const double u = U[1] / rho, v = U[2] / rho;
  const double p = kGm1 * (U[3] - 0.5 * rho * (u * u + v * v));
  const double un = u * n.x + v * n.y;
  return {rho * un, U[1] * un + p * n.x, U[2] * un + p * n.y, (U[3] + p) * un};
}

Block4 euler_flux_jacobian(const Conserved& U, Vec2 n) {
  const double rho = U[0];
  const double u = U[1] / rho, v = U[2] / rho;
  const double q2 = u * u + v * v;
  const double p = kGm1 * (U[3] - 0.5 * rho * q2);
  const double H = (U[3] + p) / rho;
  const double un = u * n.x + v * n.y;
  const double phi = 0.5 * kGm1 * q2;  // d p / d rho
  Block4 A;
  A << 0.0, n.x, n.y, 0.0,
      phi * n.x - u * un, un + u * n.x - kGm1 * u * n.x, u * n.y - kGm1 * v * n.x, kGm1 * n.x,
      phi * n.y - v * un, v * n.x - kGm1 * u * n.y, un + v * n.y - kGm1 * v * n.y, kGm1 * n.y,
      (phi - H) * un, H * n.x - kGm1 * u * un, H * n.y - kGm1 * v * un, kGamma * un;
  return A;
}

}  // namespace hymesh
