#include "hymesh/numerical_flux.hpp"

#include <algorithm>
#include <cmath>

namespace hymesh {

std::string_view flux_scheme_name(FluxScheme s) {
  switch (s) {
    case FluxScheme::roe: return "roe";
    case FluxScheme::hllc: return "hllc";
    case FluxScheme::rusanov: return "rusanov";
  }
  return "unknown";
}

std::optional<FluxScheme> flux_scheme_from_name(std::string_view name) {
  for (FluxScheme s : {FluxScheme::roe, FluxScheme::hllc, FluxScheme::rusanov})
    if (flux_scheme_name(s) == name) return s;
  return std::nullopt;
}

namespace {

// Roe-averaged quantities of a face.
struct RoeAverage {
  double rho, u, v, H, c, un, ut;
};

RoeAverage roe_average(const Conserved& UL, double pL, const Conserved& UR, double pR, Vec2 n) {
  const double sL = std::sqrt(UL[0]), sR = std::sqrt(UR[0]);
  const double w = 1.0 / (sL + sR);
  RoeAverage a;
  a.rho = sL * sR;
  a.u = (UL[1] / sL + UR[1] / sR) * w;
  a.v = (UL[2] / sL + UR[2] / sR) * w;
  a.H = (sL * total_enthalpy(UL, pL) + sR * total_enthalpy(UR, pR)) * w;
  const double c2 = kGm1 * (a.H - 0.5 * (a.u * a.u + a.v * a.v));
  a.c = std::sqrt(std::max(c2, 1e-300));
  a.un = a.u * n.x + a.v * n.y;
  a.ut = -a.u * n.y + a.v * n.x;
  return a;
}

double harten(double lambda, double delta) {
  const double l = std::abs(lambda);
  return l < delta ? 0.5 * (l * l + delta * delta) / delta : l;
}

// |A~| dU: the Roe dissipation applied to a conserved jump. Written in conserved jumps through
// the Roe-average identities (dp and d(un) are exactly linear in dU at the Roe average), so the
// same routine gives the flux (dU = UR - UL) and the columns of |A~| (dU = unit vectors).
Conserved roe_dissipation(const RoeAverage& a, Vec2 n, double entropy_fix, const Conserved& dU) {
  const double q2 = a.u * a.u + a.v * a.v;
  const double drho = dU[0];
  const double dp = kGm1 * (dU[3] - a.u * dU[1] - a.v * dU[2] + 0.5 * q2 * dU[0]);
  const double dun = (dU[1] * n.x + dU[2] * n.y - a.un * dU[0]) / a.rho;
  const double dut = (-dU[1] * n.y + dU[2] * n.x - a.ut * dU[0]) / a.rho;
  const double c = a.c, c2 = c * c;
  const double delta = entropy_fix * (std::sqrt(q2) + c);
  const double l1 = harten(a.un - c, delta), l2 = harten(a.un, delta), l4 = harten(a.un + c, delta);
  const double a1 = l1 * (dp - a.rho * c * dun) / (2.0 * c2);
  const double a2 = l2 * (drho - dp / c2);
  const double a3 = l2 * a.rho * dut;
  const double a4 = l4 * (dp + a.rho * c * dun) / (2.0 * c2);
  const Vec2 t{-n.y, n.x};
  return {a1 + a2 + a4,
          a1 * (a.u - c * n.x) + a2 * a.u + a3 * t.x + a4 * (a.u + c * n.x),
          a1 * (a.v - c * n.y) + a2 * a.v + a3 * t.y + a4 * (a.v + c * n.y),
          a1 * (a.H - a.un * c) + a2 * 0.5 * q2 + a3 * a.ut + a4 * (a.H + a.un * c)};
}

}  // namespace

double roe_flux(const Conserved& UL, const Conserved& UR, Vec2 n, double entropy_fix, Conserved& F) {
  const Conserved FL = euler_flux(UL, n), FR = euler_flux(UR, n);
  const double pL = pressure(UL), pR = pressure(UR);
  const RoeAverage a = roe_average(UL, pL, UR, pR, n);
  const Conserved dU{UR[0] - UL[0], UR[1] - UL[1], UR[2] - UL[2], UR[3] - UL[3]};
  const Conserved D = roe_dissipation(a, n, entropy_fix, dU);
  for (int k = 0; k < 4; ++k) F[k] = 0.5 * (FL[k] + FR[k] - D[k]);
  const double cL = std::sqrt(kGamma * pL / UL[0]), cR = std::sqrt(kGamma * pR / UR[0]);
  const double unL = (UL[1] * n.x + UL[2] * n.y) / UL[0], unR = (UR[1] * n.x + UR[2] * n.y) / UR[0];
  return std::max({std::abs(unL) + cL, std::abs(unR) + cR, std::abs(a.un) + a.c});
}

double hllc_flux(const Conserved& UL, const Conserved& UR, Vec2 n, Conserved& F) {
  const double pL = pressure(UL), pR = pressure(UR);
  const double rL = UL[0], rR = UR[0];
  const double unL = (UL[1] * n.x + UL[2] * n.y) / rL, unR = (UR[1] * n.x + UR[2] * n.y) / rR;
  const double cL = std::sqrt(kGamma * pL / rL), cR = std::sqrt(kGamma * pR / rR);
  const RoeAverage a = roe_average(UL, pL, UR, pR, n);
  // Einfeldt's bounds: the outermost of the one-sided and Roe-averaged acoustic speeds.
  const double SL = std::min(unL - cL, a.un - a.c);
  const double SR = std::max(unR + cR, a.un + a.c);
  const double speed = std::max(std::abs(SL), std::abs(SR));
  if (SL >= 0.0) {
    F = euler_flux(UL, n);
    return speed;
  }
  if (SR <= 0.0) {
    F = euler_flux(UR, n);
    return speed;
  }
  const double mL = rL * (SL - unL), mR = rR * (SR - unR);
  // Contact speed (Toro eq. 10.37).
  const double Sm = (pR - pL + mL * unL - mR * unR) / (mL - mR);
  const bool left = Sm >= 0.0;
  const Conserved& U = left ? UL : UR;
  const double S = left ? SL : SR, un = left ? unL : unR, p = left ? pL : pR, m = left ? mL : mR;
  const double rho = U[0];
  const Conserved Fk = euler_flux(U, n);
  // Star state (Toro eq. 10.39, in 2D with the normal velocity replaced by Sm).
  const double factor = m / (S - Sm);  // rho* = rho (S - un) / (S - Sm)
  const double dvel = Sm - un;
  const Conserved Us{factor, factor * (U[1] / rho + dvel * n.x), factor * (U[2] / rho + dvel * n.y),
                     factor * (U[3] / rho + dvel * (Sm + p / m))};
  for (int k = 0; k < 4; ++k) F[k] = Fk[k] + S * (Us[k] - U[k]);
  return speed;
}

double rusanov_flux(const Conserved& UL, const Conserved& UR, Vec2 n, Conserved& F) {
  const Conserved FL = euler_flux(UL, n), FR = euler_flux(UR, n);
  const Primitive WL = to_primitive(UL), WR = to_primitive(UR);
  const double sL = std::abs(WL.u * n.x + WL.v * n.y) + sound_speed(WL);
  const double sR = std::abs(WR.u * n.x + WR.v * n.y) + sound_speed(WR);
  const double s = std::max(sL, sR);
  for (int k = 0; k < 4; ++k) F[k] = 0.5 * (FL[k] + FR[k] - s * (UR[k] - UL[k]));
  return s;
}

double numerical_flux(const FluxOptions& opt, const Conserved& UL, const Conserved& UR, Vec2 n,
                      Conserved& F) {
  switch (opt.scheme) {
    case FluxScheme::roe: return roe_flux(UL, UR, n, opt.entropy_fix, F);
    case FluxScheme::hllc: return hllc_flux(UL, UR, n, F);
    case FluxScheme::rusanov: return rusanov_flux(UL, UR, n, F);
  }
  return 0.0;
}

namespace {
// Wave speed |u.n| + c of one side and its gradient with respect to U.
double wave_speed_and_gradient(const Conserved& U, Vec2 n, Eigen::Matrix<double, 1, 4>& grad) {
  const double rho = U[0];
  const double u = U[1] / rho, v = U[2] / rho;
  const double p = kGm1 * (U[3] - 0.5 * rho * (u * u + v * v));
  const double c = std::sqrt(kGamma * p / rho);
  const double un = u * n.x + v * n.y;
  const double sgn = un >= 0.0 ? 1.0 : -1.0;
  // d(un)/dU = (-un, nx, ny, 0) / rho; dc/dU = gamma / (2 c rho) (dp/dU - p / rho e0).
  const double k = kGamma / (2.0 * c * rho);
  const Eigen::Matrix<double, 1, 4> dp{0.5 * kGm1 * (u * u + v * v), -kGm1 * u, -kGm1 * v, kGm1};
  Eigen::Matrix<double, 1, 4> dc = k * dp;
  dc[0] -= k * p / rho;
  grad = Eigen::Matrix<double, 1, 4>{-un / rho, n.x / rho, n.y / rho, 0.0} * sgn + dc;
  return std::abs(un) + c;
}
}  // namespace

void numerical_flux_jacobian(const FluxOptions& opt, const Conserved& UL, const Conserved& UR, Vec2 n,
                             Block4& dFdUL, Block4& dFdUR) {
  const Block4 AL = euler_flux_jacobian(UL, n), AR = euler_flux_jacobian(UR, n);
  if (opt.scheme == FluxScheme::rusanov) {
    Eigen::Matrix<double, 1, 4> gL, gR;
    const double sL = wave_speed_and_gradient(UL, n, gL);
    const double sR = wave_speed_and_gradient(UR, n, gR);
    const bool use_left = sL >= sR;
    const double s = use_left ? sL : sR;
    const Eigen::Vector4d dU{UR[0] - UL[0], UR[1] - UL[1], UR[2] - UL[2], UR[3] - UL[3]};
    dFdUL = 0.5 * (AL + s * Block4::Identity());
    dFdUR = 0.5 * (AR - s * Block4::Identity());
    if (use_left)
      dFdUL -= 0.5 * dU * gL;
    else
      dFdUR -= 0.5 * dU * gR;
    return;
  }
  const RoeAverage a = roe_average(UL, pressure(UL), UR, pressure(UR), n);
  Block4 D;
  for (int j = 0; j < 4; ++j) {
    Conserved e{0.0, 0.0, 0.0, 0.0};
    e[j] = 1.0;
    const Conserved col = roe_dissipation(a, n, opt.entropy_fix, e);
    for (int i = 0; i < 4; ++i) D(i, j) = col[i];
  }
  dFdUL = 0.5 * (AL + D);
  dFdUR = 0.5 * (AR - D);
}

}  // namespace hymesh
