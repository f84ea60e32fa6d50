#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/cfl_ceiling.hpp"
#include "hymesh/error.hpp"

using hymesh::CflCeiling;

namespace {

// Drives the ceiling with a residual falling `rate` orders per iteration (the CFL number always
// at the ceiling) for `n` iterations from `res`; returns the last residual.
double fall(CflCeiling& c, double res, double rate, int n) {
  for (int i = 0; i < n; ++i) {
    res *= std::pow(10.0, -rate);
    c.update(res, c.ceiling());
  }
  return res;
}

// A flat residual for the stall count: one halving.
double stall(CflCeiling& c, double res) {
  for (int i = 0; i < c.stall_iterations(); ++i) c.update(res, c.ceiling());
  return res;
}

// A ceiling of 3000 over a floor of 300 halved twice by stalls, to 750: the end game after the
// ripples that follow a freeze.
struct HalvedTwice {
  CflCeiling c{300.0, 3000.0, 10};
  double r = 1.0;
  HalvedTwice() {
    c.reset(r);
    r = stall(c, r);
    r = stall(c, r);
  }
};

}  // namespace

TEST(CflCeiling, HalvesOnAStallDownToItsFloor) {
  CflCeiling c(300.0, 3000.0, 10);
  c.reset(1.0);
  EXPECT_EQ(c.ceiling(), 3000.0);
  stall(c, 1.0);
  EXPECT_EQ(c.ceiling(), 1500.0);
  stall(c, 1.0);
  stall(c, 1.0);
  EXPECT_EQ(c.ceiling(), 375.0);
  stall(c, 1.0);
  EXPECT_EQ(c.ceiling(), 300.0);  // not below cfl_max
  c.reset(1.0);
  EXPECT_EQ(c.ceiling(), 3000.0);
}

TEST(CflCeiling, KeepsAHalvedCeilingWhereTheDropIsFast) {
  // The 8k-cell O-grid's end game: 0.12 orders per iteration at the halved ceiling.
  CflCeiling c(300.0, 3000.0, 10);
  c.reset(1.0);
  const double r = stall(c, 1.0);
  fall(c, r, 0.12, 5 * CflCeiling::kWindow);
  EXPECT_EQ(c.ceiling(), 1500.0);
  EXPECT_FALSE(c.probing());
}

TEST(CflCeiling, ProbesASlowHalvedCeilingAndKeepsADoublingThatPays) {
  HalvedTwice h;
  CflCeiling& c = h.c;
  double r = h.r;
  ASSERT_EQ(c.ceiling(), 750.0);
  r = fall(c, r, 0.002, CflCeiling::kWindow);  // one slow window: probe
  EXPECT_TRUE(c.probing());
  EXPECT_EQ(c.ceiling(), 1500.0);
  r = fall(c, r, 0.004, CflCeiling::kWindow);  // faster at 1500: kept, probe on
  EXPECT_FALSE(c.probing());
  EXPECT_EQ(c.ceiling(), 1500.0);
  r = fall(c, r, 0.004, CflCeiling::kWindow);  // still slow: the next probe
  EXPECT_TRUE(c.probing());
  EXPECT_EQ(c.ceiling(), 3000.0);
  fall(c, r, 0.008, CflCeiling::kWindow);      // never above the top
  EXPECT_EQ(c.ceiling(), 3000.0);
}

TEST(CflCeiling, RestoresADoublingThatDoesNotPayAndWaitsBeforeTheNext) {
  HalvedTwice h;
  CflCeiling& c = h.c;
  double r = h.r;
  ASSERT_EQ(c.ceiling(), 750.0);
  r = fall(c, r, 0.004, CflCeiling::kWindow);
  ASSERT_TRUE(c.probing());
  r = fall(c, r, 0.002, CflCeiling::kWindow);  // slower at 1500: back to 750
  EXPECT_FALSE(c.probing());
  EXPECT_EQ(c.ceiling(), 750.0);
  r = fall(c, r, 0.004, CflCeiling::kBackoff * CflCeiling::kWindow);
  EXPECT_FALSE(c.probing());  // waited kBackoff windows
  EXPECT_EQ(c.ceiling(), 750.0);
  fall(c, r, 0.004, CflCeiling::kWindow);
  EXPECT_TRUE(c.probing());
}

TEST(CflCeiling, AStallDuringAProbeEndsIt) {
  HalvedTwice h;
  CflCeiling& c = h.c;
  double r = fall(c, h.r, 0.002, CflCeiling::kWindow);
  ASSERT_TRUE(c.probing());
  ASSERT_EQ(c.ceiling(), 1500.0);
  stall(c, r);
  EXPECT_FALSE(c.probing());
  EXPECT_EQ(c.ceiling(), 750.0);
}

TEST(CflCeiling, RejectsAFloorAboveTheTop) {
  EXPECT_THROW(CflCeiling(3000.0, 300.0, 10), hymesh::InputError);
  EXPECT_THROW(CflCeiling(300.0, 3000.0, 0), hymesh::InputError);
  EXPECT_NO_THROW(CflCeiling(300.0, 300.0, 10));  // the end game off: the ceiling stays
}

TEST(CflCeiling, WithTheEndGameOffItNeverMoves) {
  // cfl_max_end_game <= cfl_max: the ceiling is cfl_max whatever the residual does.
  CflCeiling c(300.0, 300.0, 10);
  c.reset(1.0);
  double r = stall(c, 1.0);
  EXPECT_EQ(c.ceiling(), 300.0);
  fall(c, r, 0.001, 4 * CflCeiling::kWindow);
  EXPECT_EQ(c.ceiling(), 300.0);
  EXPECT_FALSE(c.probing());
}

namespace {

// A ceiling brought down to its floor by stalls, as the frozen phase of a solve (floor 5, top 300).
struct AtFloor {
  CflCeiling c{5.0, 300.0, 25};
  double r = 1.0;
  AtFloor() {
    c.reset(r);
    while (c.ceiling() > 5.0) r = stall(c, r);
  }
};

// Iterations of a residual falling `rate` orders per iteration until creeping_at_floor() fires
// (-1 if not within n).
int iterations_until_creep(CflCeiling& c, double res, double rate, int n) {
  for (int i = 1; i <= n; ++i) {
    res *= std::pow(10.0, -rate);
    c.update(res, c.ceiling());
    if (c.creeping_at_floor()) return i;
  }
  return -1;
}

}  // namespace

TEST(CflCeiling, ReportsAResidualCreepingAtTheFloor) {
  // The sharp NACA 0012 cycle 3: ~0.0002 orders per iteration at CFL 5 (0.0185 -> 0.0146 in 2500).
  // The probe gets its window first (doubled after 50 iterations, undone after 100: no faster),
  // then a full window at the floor.
  AtFloor f;
  const int first = iterations_until_creep(f.c, f.r, 0.0002, 400);
  EXPECT_GE(first, CflCeiling::kFloorWindow);
  EXPECT_LE(first, 2 * CflCeiling::kFloorWindow);
  EXPECT_EQ(f.c.ceiling(), 5.0);
  // Reported once per window, not on every iteration after.
  EXPECT_EQ(iterations_until_creep(f.c, f.r, 0.0002, CflCeiling::kFloorWindow - 2), -1);
}

TEST(CflCeiling, ANormalDropAtTheFloorIsNoCreep) {
  // 0.01 orders per iteration (a converging frozen solve at CFL 5) in 400 iterations: never.
  AtFloor f;
  EXPECT_EQ(iterations_until_creep(f.c, f.r, 0.01, 400), -1);
}

TEST(CflCeiling, NoCreepAboveTheFloorOrWithoutRoom) {
  // A slow residual that keeps reaching new minima never brings the ceiling down: it stays at
  // the top and is not reported (the ceiling's own rules have not run out).
  CflCeiling c(5.0, 300.0, 25);
  c.reset(1.0);
  EXPECT_EQ(iterations_until_creep(c, 1.0, 0.0002, 400), -1);
  EXPECT_EQ(c.ceiling(), 300.0);
  // A fixed CFL number (floor == top) that converges slowly is not a stale limiter.
  CflCeiling fixed(5.0, 5.0, 25);
  fixed.reset(1.0);
  EXPECT_EQ(iterations_until_creep(fixed, 1.0, 0.0002, 400), -1);
}
