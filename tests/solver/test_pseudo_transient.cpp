#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hymesh/error.hpp"
#include "hymesh/pseudo_transient.hpp"

using namespace hymesh;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

PseudoTransientOptions options() {
  PseudoTransientOptions o;
  o.cfl_initial = 10.0;
  o.target = 0.5;
  o.growth_max = 10.0;
  o.cut = 0.1;
  return o;
}
}  // namespace

TEST(PseudoTransient, TheCflNumberFollowsTheSquareRootOfTheMismatchRatio) {
  PseudoTransientController c(options());
  ASSERT_TRUE(c.update(0.5, 1.0, true));  // on target: kept
  EXPECT_DOUBLE_EQ(c.cfl(), 10.0);
  ASSERT_TRUE(c.update(2.0, 1.0, true));  // four times the target: halved
  EXPECT_DOUBLE_EQ(c.cfl(), 5.0);
  ASSERT_TRUE(c.update(0.125, 1.0, true));  // a quarter: doubled
  EXPECT_DOUBLE_EQ(c.cfl(), 10.0);
}

TEST(PseudoTransient, GrowthAndCutsAreBounded) {
  PseudoTransientController c(options());
  c.update(1e-12, 1.0, true);  // a near-exact model: at most growth_max
  EXPECT_DOUBLE_EQ(c.cfl(), 100.0);
  c.update(0.0, 1.0, true);
  EXPECT_DOUBLE_EQ(c.cfl(), 1000.0);
  c.update(1e6, 1.0, true);  // a model off by far: at least cut
  EXPECT_DOUBLE_EQ(c.cfl(), 100.0);
  c.update(kInf, 1.0, false);  // not physical: cut
  EXPECT_DOUBLE_EQ(c.cfl(), 10.0);
  PseudoTransientOptions o = options();
  o.cfl_max = 50.0;
  PseudoTransientController capped(o);
  capped.update(0.0, 1.0, true);
  EXPECT_DOUBLE_EQ(capped.cfl(), 50.0);
}

TEST(PseudoTransient, AnUnconvergedLinearSolveHoldsTheCflNumberBack) {
  PseudoTransientController c(options());
  c.update(1e-6, 4.0, true);  // an exact model, but GMRES stopped at 4x its tolerance: halved
  EXPECT_DOUBLE_EQ(c.cfl(), 5.0);
  c.update(8.0, 1.0, true);  // the model's own rule where it is stricter
  EXPECT_DOUBLE_EQ(c.cfl(), 1.25);
  c.update(1e-6, 1e6, true);  // never below cut
  EXPECT_DOUBLE_EQ(c.cfl(), 0.125);
}

TEST(PseudoTransient, WhichStepsAreTaken) {
  PseudoTransientController c(options());
  EXPECT_TRUE(c.acceptable(1.0, 50.0, 0.9));    // the model held: taken even though the residual rose
  EXPECT_TRUE(c.acceptable(1.0, 2.0, 5.0));     // the model failed, the residual rose a little
  EXPECT_FALSE(c.acceptable(1.0, 4.0, 5.0));    // the model failed and the residual rose past 3x
  EXPECT_TRUE(c.acceptable(1.0, 0.5, 50.0));    // the residual fell: taken
  EXPECT_FALSE(c.acceptable(1.0, kInf, 0.1));   // not finite
  EXPECT_FALSE(c.acceptable(1.0, 0.5, kInf));   // not physical
}

TEST(PseudoTransient, ARejectionAtTheFloorEndsTheSolve) {
  PseudoTransientOptions o = options();
  o.cfl_initial = 0.05;
  o.cfl_min = 0.01;
  PseudoTransientController c(o);
  EXPECT_TRUE(c.update(kInf, 1.0, false));
  EXPECT_DOUBLE_EQ(c.cfl(), 0.01);
  EXPECT_FALSE(c.update(kInf, 1.0, false));
  EXPECT_TRUE(c.update(0.5, 1.0, true));  // a taken step at the floor goes on
}

TEST(PseudoTransient, InconsistentOptionsAreRejected) {
  const auto bad = [](auto edit) {
    PseudoTransientOptions o = options();
    edit(o);
    EXPECT_THROW(PseudoTransientController{o}, InputError);
  };
  bad([](PseudoTransientOptions& o) { o.cfl_min = 0.0; });
  bad([](PseudoTransientOptions& o) { o.cfl_initial = 1e20; });
  bad([](PseudoTransientOptions& o) { o.target = 1.0; });
  bad([](PseudoTransientOptions& o) { o.growth_max = 1.0; });
  bad([](PseudoTransientOptions& o) { o.cut = 1.0; });
  bad([](PseudoTransientOptions& o) { o.reject_growth = 0.5; });
}
