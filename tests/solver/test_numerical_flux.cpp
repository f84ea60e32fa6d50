#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/euler_flux.hpp"
#include "hymesh/numerical_flux.hpp"

using namespace hymesh;

namespace {
const FluxScheme kSchemes[] = {FluxScheme::roe, FluxScheme::hllc, FluxScheme::rusanov};

Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

void expect_close(const Conserved& a, const Conserved& b, double tol) {
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[k], b[k], tol * (1.0 + std::abs(b[k]))) << "component " << k;
}
}  // namespace

TEST(NumericalFlux, ConsistentWithPhysicalFlux) {
  const Primitive states[] = {{1.0, 0.3, -0.2, 0.7}, {0.4, -2.5, 1.0, 0.1}, {2.0, 0.0, 0.0, 3.0}};
  for (FluxScheme s : kSchemes)
    for (const Primitive& w : states)
      for (double a : {0.0, 0.7, 2.5, -1.9}) {
        const Conserved U = to_conserved(w);
        Conserved F;
        FluxOptions opt;
        opt.scheme = s;
        const double speed = numerical_flux(opt, U, U, unit(a), F);
        expect_close(F, euler_flux(U, unit(a)), 1e-14);
        const double un = w.u * std::cos(a) + w.v * std::sin(a);
        EXPECT_NEAR(speed, std::abs(un) + sound_speed(w), 1e-12) << flux_scheme_name(s);
      }
}

TEST(NumericalFlux, ConservativeUnderSwap) {
  // F(UL, UR, n) = -F(UR, UL, -n): what one cell loses the other gains.
  const Conserved UL = to_conserved({1.0, 0.5, 0.1, 1.0}), UR = to_conserved({0.3, -0.2, 0.4, 0.2});
  for (FluxScheme s : kSchemes) {
    FluxOptions opt;
    opt.scheme = s;
    Conserved F1, F2;
    numerical_flux(opt, UL, UR, unit(0.3), F1);
    numerical_flux(opt, UR, UL, -unit(0.3), F2);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(F1[k], -F2[k], 1e-13) << flux_scheme_name(s);
  }
}

TEST(NumericalFlux, RotationInvariant) {
  const Primitive wl{1.0, 0.5, 0.1, 1.0}, wr{0.3, -0.2, 0.4, 0.2};
  const double a = 0.9;
  const auto rot = [a](Primitive w) {
    return Primitive{w.rho, std::cos(a) * w.u - std::sin(a) * w.v, std::sin(a) * w.u + std::cos(a) * w.v, w.p};
  };
  for (FluxScheme s : kSchemes) {
    FluxOptions opt;
    opt.scheme = s;
    Conserved F0, F1;
    numerical_flux(opt, to_conserved(wl), to_conserved(wr), {1.0, 0.0}, F0);
    numerical_flux(opt, to_conserved(rot(wl)), to_conserved(rot(wr)), unit(a), F1);
    EXPECT_NEAR(F1[0], F0[0], 1e-13);
    EXPECT_NEAR(F1[3], F0[3], 1e-13);
    EXPECT_NEAR(F1[1], std::cos(a) * F0[1] - std::sin(a) * F0[2], 1e-13);
    EXPECT_NEAR(F1[2], std::sin(a) * F0[1] + std::cos(a) * F0[2], 1e-13);
  }
}

TEST(NumericalFlux, RoeAndHllcResolveAStationaryContactExactly) {
  // Density jump at rest, equal pressure: the exact flux is (0, p n, 0); Roe and HLLC keep
  // contacts, Rusanov smears them (nonzero mass flux).
  const Conserved UL = to_conserved({1.0, 0.0, 0.0, 1.0}), UR = to_conserved({0.125, 0.0, 0.0, 1.0});
  const Vec2 n{1.0, 0.0};
  Conserved F;
  FluxOptions opt;
  opt.scheme = FluxScheme::roe;
  opt.entropy_fix = 0.0;
  numerical_flux(opt, UL, UR, n, F);
  expect_close(F, {0.0, 1.0, 0.0, 0.0}, 1e-14);
  opt.scheme = FluxScheme::hllc;
  numerical_flux(opt, UL, UR, n, F);
  expect_close(F, {0.0, 1.0, 0.0, 0.0}, 1e-14);
  opt.scheme = FluxScheme::rusanov;
  numerical_flux(opt, UL, UR, n, F);
  EXPECT_GT(std::abs(F[0]), 0.1);
}

TEST(NumericalFlux, StationaryShockHasTheRankineHugoniotFlux) {
  // A standing normal shock at M 2: pre- and post-shock states from the normal-shock relations.
  const double M = 2.0, g = kGamma;
  const Primitive w1{1.0, M * std::sqrt(g * 1.0 / 1.0), 0.0, 1.0};
  const double r = (g + 1) * M * M / ((g - 1) * M * M + 2);
  const double pr = 1.0 + 2.0 * g / (g + 1) * (M * M - 1);
  const Primitive w2{r, w1.u / r, 0.0, pr};
  const Conserved U1 = to_conserved(w1), U2 = to_conserved(w2);
  const Conserved F1 = euler_flux(U1, {1.0, 0.0});
  expect_close(euler_flux(U2, {1.0, 0.0}), F1, 1e-13);  // the relations themselves
  for (FluxScheme s : {FluxScheme::roe, FluxScheme::hllc}) {
    FluxOptions opt;
    opt.scheme = s;
    opt.entropy_fix = 0.0;
    Conserved F;
    numerical_flux(opt, U1, U2, {1.0, 0.0}, F);
    expect_close(F, F1, 1e-12);
  }
}

TEST(NumericalFlux, SupersonicStatesAreFullyUpwind) {
  const Conserved UL = to_conserved({1.0, 3.0, 0.2, 0.7}), UR = to_conserved({0.8, 2.9, -0.1, 0.6});
  FluxOptions opt;
  opt.scheme = FluxScheme::hllc;
  Conserved F;
  numerical_flux(opt, UL, UR, {1.0, 0.0}, F);
  expect_close(F, euler_flux(UL, {1.0, 0.0}), 1e-14);
}

TEST(NumericalFlux, SchemeNamesRoundTrip) {
  for (FluxScheme s : kSchemes) EXPECT_EQ(flux_scheme_from_name(flux_scheme_name(s)), s);
  EXPECT_FALSE(flux_scheme_from_name("jst").has_value());
}
