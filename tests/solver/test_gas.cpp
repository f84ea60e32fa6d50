#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "hymesh/gas.hpp"

using namespace hymesh;

TEST(Gas, PrimitiveAndConservedRoundTrip) {
  for (const Primitive W : {Primitive{1.0, 0.0, 0.0, 1.0 / kGamma}, Primitive{0.3, -2.5, 0.7, 12.0},
                            Primitive{1e-3, 300.0, -400.0, 1e5}}) {
    const Conserved U = to_conserved(W);
    const Primitive back = to_primitive(U);
    EXPECT_NEAR(back.rho, W.rho, 1e-15 * W.rho);
    EXPECT_NEAR(back.u, W.u, 1e-13 * (1.0 + std::fabs(W.u)));
    EXPECT_NEAR(back.v, W.v, 1e-13 * (1.0 + std::fabs(W.v)));
    EXPECT_NEAR(back.p, W.p, 1e-9 * W.p);
    EXPECT_NEAR(pressure(U), W.p, 1e-9 * W.p);
    // Total energy: internal p / (gamma - 1) plus kinetic.
    EXPECT_NEAR(U[3], W.p / (kGamma - 1.0) + 0.5 * W.rho * (W.u * W.u + W.v * W.v), 1e-12 * U[3]);
  }
}

// dp/dU against central differences of pressure().
TEST(Gas, PressureGradientMatchesDifferences) {
  const Conserved U = to_conserved({0.8, 0.4, -0.9, 1.7});
  const auto g = pressure_gradient(U);
  for (int k = 0; k < 4; ++k) {
    const double e = 1e-6;
    Conserved up = U, down = U;
    up[k] += e;
    down[k] -= e;
    EXPECT_NEAR(g[k], (pressure(up) - pressure(down)) / (2.0 * e), 1e-8) << k;
  }
}

// The cases' free stream: rho = 1, c = 1, the Mach number and angle asked for.
TEST(Gas, FreeStreamHasUnitSoundSpeedAndTheAskedMachAndAngle) {
  const Primitive W = freestream_state(0.8, 1.25);
  EXPECT_DOUBLE_EQ(W.rho, 1.0);
  EXPECT_NEAR(sound_speed(W), 1.0, 1e-15);
  EXPECT_NEAR(mach_number(W), 0.8, 1e-15);
  EXPECT_NEAR(std::atan2(W.v, W.u) * 180.0 / std::numbers::pi, 1.25, 1e-12);
  // H = c^2 / (gamma - 1) + q^2 / 2.
  EXPECT_NEAR(total_enthalpy(to_conserved(W), W.p), 1.0 / kGm1 + 0.5 * 0.64, 1e-14);
}

TEST(Gas, PhysicalStatesHavePositiveDensityAndPressure) {
  EXPECT_TRUE(is_physical(to_conserved({1.0, 0.5, 0.5, 0.7})));
  EXPECT_FALSE(is_physical(to_conserved({-1.0, 0.5, 0.5, 0.7})));
  // Kinetic energy above the total: negative pressure.
  EXPECT_FALSE(is_physical({1.0, 2.0, 0.0, 1.0}));
  EXPECT_FALSE(is_physical({1.0, std::numeric_limits<double>::quiet_NaN(), 0.0, 3.0}));
  EXPECT_FALSE(is_physical({1.0, 0.0, 0.0, std::numeric_limits<double>::infinity()}));
}
