#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/adapt_loop.hpp"
#include "hymesh/error.hpp"
#include "hymesh/goal_metric.hpp"
#include "hymesh/mesh_families.hpp"
#include "adapt_test_fields.hpp"

using namespace hymesh;

namespace {

// A state whose x-fluxes are linear in density (u = 1, v = 0, p = 1): F_x = (rho, rho + 1, 0,
// 1 / (gamma - 1) + rho / 2 + 1), F_y constant; so H(F_x) = (1, 1, 0, 1/2) H(rho), H(F_y) = 0.
Conserved state_of_density(double rho) { return to_conserved({rho, 1.0, 0.0, 1.0}); }

double complexity_left_of(const Mesh& m, const std::vector<Metric>& metric, double x) {
  double left = 0.0, all = 0.0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const double part = std::sqrt(determinant(metric[c])) * cell_area(m, c);
    all += part;
    if (cell_centroid(m, c).x < x) left += part;
  }
  return left / all;
}

}  // namespace

TEST(GoalMetric, AbsoluteKeepsEigenvectorsAndFlipsNegativeEigenvalues) {
  const double t = 0.4, c = std::cos(t), s = std::sin(t);
  // R diag(-2, 3) R^T with R the rotation by t.
  const Hessian h{-2.0 * c * c + 3.0 * s * s, (-2.0 - 3.0) * c * s, -2.0 * s * s + 3.0 * c * c};
  const Hessian a = absolute(h);
  EXPECT_NEAR(a.xx, 2.0 * c * c + 3.0 * s * s, 1e-14);
  EXPECT_NEAR(a.xy, (2.0 - 3.0) * c * s, 1e-14);
  EXPECT_NEAR(a.yy, 2.0 * s * s + 3.0 * c * c, 1e-14);
  const Hessian iso = absolute({-1.5, 0.0, -1.5});
  EXPECT_EQ(iso.xx, 1.5);
  EXPECT_EQ(iso.xy, 0.0);
  EXPECT_EQ(iso.yy, 1.5);
}

class GoalOnFamily : public ::testing::TestWithParam<MeshFamily> {};

// With a linear adjoint psi_k = a_k x + b_k y the goal Hessian is exactly
// (|a_0| + |a_1| + |a_3| / 2) |H(rho)|: the weights of the x-fluxes, nothing from the constant
// y-fluxes whatever b_k.
TEST_P(GoalOnFamily, LinearAdjointWeighsTheFluxHessiansExactly) {
  FamilyOptions fo;
  fo.base = 8;
  const Mesh m = family_mesh(GetParam(), 1, fo);
  auto rho = [](Vec2 p) { return 1.0 + 0.2 * p.x * p.x - 0.1 * p.x * p.y - 0.15 * p.y * p.y; };
  const double a[4] = {0.5, -2.0, 7.0, -0.6}, b[4] = {3.0, 1.0, -4.0, 2.5};
  std::vector<Conserved> state(m.num_cells()), psi(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c) {
    state[c] = state_of_density(test::cell_average_quadratic(m, c, rho));
    const Vec2 x = cell_centroid(m, c);
    for (int k = 0; k < 4; ++k) psi[c][k] = a[k] * x.x + b[k] * x.y;
  }
  const auto goal = goal_oriented_hessian(m, state, psi);
  const double w = 0.5 + 2.0 + 0.5 * 0.6;
  const Hessian exact = absolute({0.4, -0.1, -0.3});
  for (Index c = 0; c < m.num_cells(); ++c) {
    EXPECT_NEAR(goal[c].xx, w * exact.xx, 1e-6) << "cell " << c;
    EXPECT_NEAR(goal[c].xy, w * exact.xy, 1e-6) << "cell " << c;
    EXPECT_NEAR(goal[c].yy, w * exact.yy, 1e-6) << "cell " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(Families, GoalOnFamily,
                         ::testing::ValuesIn(all_mesh_families().begin(), all_mesh_families().end()),
                         [](const auto& p) { return std::string(mesh_family_name(p.param)); });

// Two equal density fronts, at x = 0.3 and x = 0.7; the adjoint varies only left of x = 0.5.
// The density metric spends the complexity on both fronts alike, the goal metric on the left one.
TEST(GoalMetric, ComplexityGoesWhereTheAdjointVaries) {
  FamilyOptions fo;
  fo.base = 16;
  const Mesh m = family_mesh(MeshFamily::quads, 2, fo);  // 64 x 64
  std::vector<Conserved> state(m.num_cells()), psi(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c) {
    const Vec2 x = cell_centroid(m, c);
    const double rho = 1.5 + 0.25 * std::tanh((x.x - 0.3) / 0.03) + 0.25 * std::tanh((x.x - 0.7) / 0.03);
    state[c] = state_of_density(rho);
    psi[c] = {std::min(x.x, 0.5), 0.0, 0.0, 0.0};
  }
  AdaptOptions o;
  o.metric.h_min = 1e-3;
  o.metric.h_max = 0.5;
  o.metric.gradation = 0.0;
  o.metric.p = 1.0;
  const auto density = solution_metric(m, state, o, 2000.0);
  const auto goal = solution_metric(m, state, o, 2000.0, nullptr, psi);
  const double by_density = complexity_left_of(m, density, 0.5);
  const double by_goal = complexity_left_of(m, goal, 0.5);
  EXPECT_NEAR(by_density, 0.5, 0.05);
  EXPECT_GT(by_goal, 0.9);
  EXPECT_NEAR(metric_complexity(m, goal), 2000.0, 0.02 * 2000.0);
}

TEST(GoalMetric, WrongSizesAndUnphysicalStatesAreRejected) {
  const Mesh m = family_mesh(MeshFamily::quads, 0);
  std::vector<Conserved> state(m.num_cells(), state_of_density(1.0)), psi(m.num_cells());
  EXPECT_THROW(goal_oriented_hessian(m, state, std::span<const Conserved>(psi).first(3)), InputError);
  state[2][0] = -1.0;
  EXPECT_THROW(goal_oriented_hessian(m, state, psi), InputError);
}
